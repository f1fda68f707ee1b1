"""A tiny host simulator written in Python for the callback-env tests: a
point on a line must reach a goal. obs = [x, goal], act = [velocity] in
[-1, 1]; success within 0.05 of the goal; at most 40 steps."""

import random

import lfd

HORIZON = 40


class Reach1D:
    def __init__(self):
        self.x = 0.0
        self.goal = 0.0
        self.resets = 0

    def reset(self, seed):
        rng = random.Random(seed)
        self.x = rng.uniform(-1, 1)
        self.goal = rng.uniform(-1, 1)
        self.resets += 1
        return [self.x, self.goal]

    def step(self, act):
        a = max(-1.0, min(1.0, float(act[0])))
        self.x += 0.1 * a
        if abs(self.x - self.goal) < 0.05:
            return [self.x, self.goal], 1.0, lfd.END_SUCCESS | lfd.END_TERMINATED
        return [self.x, self.goal], -0.01, 0

    def get_state(self):
        return [self.x, self.goal]

    def set_state(self, state):
        self.x, self.goal = float(state[0]), float(state[1])
        return [self.x, self.goal]

    @staticmethod
    def expert(obs):
        return [max(-1.0, min(1.0, 5.0 * (obs[1] - obs[0])))]

    def make_env(self, **overrides):
        args = dict(reset=self.reset, step=self.step, horizon=HORIZON, action_low=[-1.0],
                    action_high=[1.0], name="python:reach1d", get_state=self.get_state,
                    set_state=self.set_state, state_dim=2)
        args.update(overrides)
        return lfd.Env.from_callbacks(2, 1, **args)


def record_expert(env, episodes, seed=0, level=0, noise=0.0):
    """Rolls out Reach1D.expert in env through lfd (reset/step) and records
    a Dataset, as a host with its own controller would."""
    rng = random.Random(seed)
    ds = lfd.Dataset(env.obs_dim, env.act_dim)
    for e in range(episodes):
        obs = env.reset(seed + e)
        ds.begin_episode(level)
        flags = 0
        while not flags:
            act = [Reach1D.expert(list(obs))[0] + rng.gauss(0, noise)]
            next_obs, reward, flags = env.step(act)
            ds.add_step(obs, act, reward)
            obs = next_obs
        ds.end_episode(obs, flags)
    return ds
