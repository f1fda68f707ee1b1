/* A shared library needs one source of its own; the adapter code comes from its static library. */
