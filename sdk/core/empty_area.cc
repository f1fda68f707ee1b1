// Placeholder source for an sdk/ folder that has no code yet.
