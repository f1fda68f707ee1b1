"""lfd.gym: the Gymnasium API over lfd envs, and Gymnasium-API Python envs as lfd envs.

There is no gymnasium package here, so the API contract is written out in the
tests (what gymnasium's env checker and its vector envs promise): spaces,
seeding, reset/step signatures and types, truncation, same-step autoreset.
numpy is required (as by Gymnasium): without it these tests fail.
"""

import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

from _common import REPO, lfd, scaled_timeout

SPEC = "builtin:point_reach"  # obs 6, box act 2 in [-1, 1], horizon 50


def check_box(test, space, shape, low=None, high=None):
    """The parts of gymnasium.spaces.Box the tests rely on."""
    test.assertEqual(type(space).__name__, "Box")
    test.assertEqual(space.shape, shape)
    test.assertEqual(space.dtype, np.float32)
    test.assertEqual(space.low.shape, shape)
    test.assertEqual(space.high.shape, shape)
    test.assertEqual(space.low.dtype, np.float32)
    if low is not None:
        np.testing.assert_array_equal(space.low, np.broadcast_to(np.float32(low), shape))
    if high is not None:
        np.testing.assert_array_equal(space.high, np.broadcast_to(np.float32(high), shape))


def check_obs(test, env, obs, shape):
    test.assertIsInstance(obs, np.ndarray)
    test.assertEqual(obs.dtype, np.float32)
    test.assertEqual(obs.shape, shape)
    test.assertTrue(env.observation_space.contains(obs), obs)


def rollout(env, seed, steps, action_seed=0):
    """Observations and rewards of `steps` steps after reset(seed=seed), with
    actions from the action space seeded by action_seed (stops at the end)."""
    env.action_space.seed(action_seed)
    obs, _ = env.reset(seed=seed)
    out = [obs.tolist()]
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        out.append((obs.tolist(), reward, terminated, truncated))
        if terminated or truncated:
            break
    return out


class MinimalSpacesTest(unittest.TestCase):
    """lfd.gym's own Box / Discrete / MultiDiscrete (used without gymnasium)."""

    def test_box(self):
        box = lfd.gym.Box(-1.0, 2.0, shape=(3,), dtype=np.float32)
        check_box(self, box, (3,), -1.0, 2.0)
        self.assertTrue(box.is_bounded())
        self.assertEqual(repr(box), "Box(-1.0, 2.0, (3,), float32)")
        self.assertEqual(box.seed(5), [5])
        first = [box.sample() for _ in range(50)]
        for x in first:
            self.assertEqual((x.shape, x.dtype), ((3,), np.float32))
            self.assertTrue(box.contains(x))
            self.assertIn(x, box)
        box.seed(5)
        np.testing.assert_array_equal(np.stack(first), np.stack([box.sample() for _ in range(50)]))
        box.seed(6)
        self.assertFalse(np.array_equal(first[0], box.sample()))
        self.assertTrue(box.contains([0.0, 1.0, 2.0]))  # a list converts
        self.assertFalse(box.contains(np.array([0.0, 1.0, 2.5], np.float32)))  # above high
        self.assertFalse(box.contains(np.zeros(2, np.float32)))  # shape
        self.assertFalse(box.contains(np.zeros(3, np.float64)))  # float64 does not cast safely
        self.assertFalse(box.contains("abc"))
        self.assertEqual(box, lfd.gym.Box(-1.0, 2.0, (3,)))
        self.assertNotEqual(box, lfd.gym.Box(-1.0, 3.0, (3,)))
        self.assertNotEqual(box, lfd.gym.Discrete(3))
        # Array bounds give the shape; an unbounded side samples finite values.
        half = lfd.gym.Box(np.array([0.0, -np.inf]), np.array([np.inf, np.inf]), seed=1)
        self.assertEqual(half.shape, (2,))
        self.assertFalse(half.is_bounded())
        self.assertTrue(half.is_bounded("below") is False)
        samples = np.stack([half.sample() for _ in range(200)])
        self.assertTrue(np.all(np.isfinite(samples)))
        self.assertTrue(np.all(samples[:, 0] >= 0.0))
        self.assertTrue(np.any(samples[:, 1] < 0.0))
        with self.assertRaises(ValueError):
            lfd.gym.Box(1.0, 0.0, (2,))

    def test_discrete(self):
        space = lfd.gym.Discrete(4, seed=3)
        self.assertEqual((space.n, space.start, space.shape, space.dtype), (4, 0, (), np.int64))
        values = [space.sample() for _ in range(100)]
        self.assertEqual(set(int(v) for v in values), {0, 1, 2, 3})
        for v in values:
            self.assertIsInstance(v, np.int64)
            self.assertTrue(space.contains(v))
        space.seed(3)
        self.assertEqual(values, [space.sample() for _ in range(100)])
        self.assertTrue(space.contains(3))
        self.assertTrue(space.contains(np.int32(0)))
        self.assertFalse(space.contains(4))
        self.assertFalse(space.contains(-1))
        self.assertFalse(space.contains(1.0))
        self.assertFalse(space.contains(True))
        shifted = lfd.gym.Discrete(3, start=-1)
        self.assertEqual(repr(shifted), "Discrete(3, start=-1)")
        self.assertEqual(repr(space), "Discrete(4)")
        self.assertTrue(shifted.contains(-1) and not shifted.contains(2))
        self.assertEqual(set(int(shifted.sample()) for _ in range(60)), {-1, 0, 1})
        self.assertEqual(space, lfd.gym.Discrete(4))
        self.assertNotEqual(space, shifted)

    def test_multi_discrete(self):
        space = lfd.gym.MultiDiscrete([3, 3, 2], seed=0)
        self.assertEqual((space.shape, space.dtype), ((3,), np.int64))
        for _ in range(50):
            x = space.sample()
            self.assertTrue(space.contains(x), x)
        self.assertTrue(space.contains(np.array([2, 2, 1])))
        self.assertFalse(space.contains(np.array([2, 2, 2])))
        self.assertFalse(space.contains(np.array([0.0, 0.0, 0.0])))
        self.assertFalse(space.contains(np.array([0, 0])))
        self.assertEqual(space, lfd.gym.MultiDiscrete([3, 3, 2]))
        self.assertNotEqual(space, lfd.gym.MultiDiscrete([3, 3, 3]))


class GymEnvTest(unittest.TestCase):
    def setUp(self):
        self.env = lfd.gym.make(SPEC)
        self.addCleanup(self.env.close)

    def test_spaces(self):
        check_box(self, self.env.observation_space, (6,), -np.inf, np.inf)
        with lfd.Env(SPEC) as raw:
            low, high = raw.action_bounds()
        check_box(self, self.env.action_space, (2,), low, high)
        np.testing.assert_array_equal(self.env.action_space.low, [-1.0, -1.0])

    def test_reset_and_step_signatures(self):
        result = self.env.reset(seed=0)
        self.assertIsInstance(result, tuple)
        self.assertEqual(len(result), 2)
        obs, info = result
        check_obs(self, self.env, obs, (6,))
        self.assertIsInstance(info, dict)
        self.assertEqual(info["episode_seed"], 0)
        result = self.env.step(self.env.action_space.sample())
        self.assertIsInstance(result, tuple)
        self.assertEqual(len(result), 5)
        obs, reward, terminated, truncated, info = result
        check_obs(self, self.env, obs, (6,))
        self.assertIs(type(reward), float)
        self.assertIs(type(terminated), bool)
        self.assertIs(type(truncated), bool)
        self.assertIsInstance(info, dict)
        self.assertIs(type(info["success"]), bool)
        self.assertEqual(info["end_flags"], 0)
        # A list action and a float64 array are accepted as well.
        self.env.step([0.1, -0.1])
        self.env.step(np.array([0.1, -0.1]))

    def test_seeded_reset_is_reproducible(self):
        a = rollout(self.env, seed=7, steps=20)
        b = rollout(self.env, seed=7, steps=20)
        self.assertEqual(a, b)
        self.assertEqual(len(a), 21)
        c = rollout(self.env, seed=8, steps=20)
        self.assertNotEqual(a[0], c[0])
        # reset(seed=s) is lfd's reset(s): the same episode as lfd.Env.
        with lfd.Env(SPEC) as raw:
            np.testing.assert_array_equal(raw.reset(7), np.array(a[0], np.float32))
        # A second env built the same way gives the same episodes.
        with lfd.gym.make(SPEC) as other:
            self.assertEqual(rollout(other, seed=7, steps=20), a)

    def test_unseeded_resets_continue_the_seeded_sequence(self):
        def starts(env):
            out = [env.reset(seed=3)[0].tolist()]
            out += [env.reset()[0].tolist() for _ in range(3)]
            return out

        a = starts(self.env)
        with lfd.gym.make(SPEC) as other:
            self.assertEqual(starts(other), a)
        self.assertEqual(len(set(map(tuple, a))), 4)  # every episode differs
        # np_random is what reset(seed=s) reseeds.
        self.env.reset(seed=11)
        x = self.env.np_random.random()
        self.env.reset(seed=11)
        self.assertEqual(self.env.np_random.random(), x)
        self.assertEqual(self.env.np_random_seed, 11)
        # Without any seed, resets start from OS entropy: not the seeded ones.
        with lfd.gym.make(SPEC) as fresh:
            self.assertNotEqual(fresh.reset()[0].tolist(), a[0])

    def test_truncation_at_the_horizon(self):
        for env in (lfd.gym.make(SPEC, horizon=7), lfd.gym.make(SPEC, max_episode_steps=7)):
            with env:
                self.assertEqual(env.spec.max_episode_steps, 7)
                env.reset(seed=1)
                for t in range(1, 8):
                    obs, reward, terminated, truncated, info = env.step(np.zeros(2, np.float32))
                    self.assertFalse(terminated)
                    self.assertEqual(truncated, t == 7, t)
                self.assertEqual(info["end_flags"], lfd.END_TRUNCATED)
                self.assertFalse(info["success"])
                # Gymnasium leaves a step after the end undefined; lfd refuses it.
                with self.assertRaises(lfd.LFDError) as ctx:
                    env.step(np.zeros(2, np.float32))
                self.assertEqual(ctx.exception.status, lfd.E_STATE)
                env.reset()
                env.step(np.zeros(2, np.float32))  # a reset starts again

    def test_success_terminates(self):
        obs, _ = self.env.reset(seed=1)
        for _ in range(50):
            act = self.env.lfd_env.expert_act(obs)
            obs, reward, terminated, truncated, info = self.env.step(act)
            if terminated or truncated:
                break
        self.assertTrue(terminated)
        self.assertFalse(truncated)
        self.assertTrue(info["success"])
        self.assertTrue(info["end_flags"] & lfd.END_SUCCESS)

    def test_step_before_reset_raises(self):
        with self.assertRaises(lfd.LFDError) as ctx:
            self.env.step(np.zeros(2, np.float32))
        self.assertEqual(ctx.exception.status, lfd.E_STATE)

    def test_options_are_lfd_env_options(self):
        with lfd.gym.make("builtin:mountain_car", actions="continuous", horizon=30) as env:
            check_box(self, env.action_space, (1,))
            self.assertEqual(env.spec.id, env.lfd_env.name)
            self.assertIn("actions=continuous", env.spec.id)
            self.assertEqual(env.spec.kwargs, {"spec": "builtin:mountain_car",
                                               "actions": "continuous", "horizon": 30})
            # The spec's entry point and kwargs make the same env again.
            with lfd.gym.make(**env.spec.kwargs) as again:
                self.assertEqual(again.spec.id, env.spec.id)
            with env.spec.make(horizon=40) as longer:
                self.assertEqual(longer.spec.max_episode_steps, 40)
                self.assertIn("actions=continuous", longer.spec.id)
        # The classes take an lfd config (dict, "k=v" string or Config) too.
        for config in ("horizon=9", lfd.Config(horizon=9)):
            with lfd.gym.GymEnv(SPEC, config) as env, env.spec.make() as again:
                self.assertEqual(again.spec.max_episode_steps, 9)
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.gym.make(SPEC, no_such_option=1)
        self.assertEqual(ctx.exception.status, lfd.E_CONFIG)
        with self.assertRaises(ValueError):
            lfd.gym.make(SPEC, render_mode="human")
        with self.assertRaises(ValueError):
            self.env.reset(seed=0, options={"x": 1})
        with self.assertRaises(ValueError):
            self.env.reset(seed=-1)

    def test_gym_attributes(self):
        env = self.env
        self.assertIsNone(env.render_mode)
        self.assertIn("render_modes", env.metadata)
        self.assertIs(env.unwrapped, env)
        self.assertIsInstance(env.np_random, np.random.Generator)
        self.assertIsNone(env.render())
        self.assertEqual(env.spec.entry_point, "lfd.gym:make")
        self.assertEqual(env.spec.max_episode_steps, 50)
        self.assertEqual(env.get_wrapper_attr("render_mode"), None)
        self.assertIn(SPEC, str(env))
        env.close()
        env.close()  # again: nothing
        self.assertTrue(env.lfd_env.closed)

    def test_discrete_env(self):
        with lfd.gym.make("builtin:mountain_car") as env:
            self.assertEqual(type(env.action_space).__name__, "Discrete")
            self.assertEqual(env.action_space.n, 3)
            check_box(self, env.observation_space, (2,))
            obs, _ = env.reset(seed=0)
            check_obs(self, env, obs, (2,))
            for action in (0, np.int64(2), env.action_space.sample(), np.array(1)):
                obs, reward, terminated, truncated, info = env.step(action)
                check_obs(self, env, obs, (2,))
                self.assertIs(type(reward), float)
            with self.assertRaises(TypeError):
                env.step(1.5)
            with self.assertRaises(lfd.LFDError) as ctx:
                env.step(3)
            self.assertEqual(ctx.exception.status, lfd.E_INVALID_ARGUMENT)
            a = rollout(env, seed=4, steps=30)
            self.assertEqual(rollout(env, seed=4, steps=30), a)

    def test_mujoco_hopper(self):
        with lfd.gym.make("mujoco:hopper") as env:
            check_box(self, env.observation_space, (11,))
            check_box(self, env.action_space, (3,), -1.0, 1.0)
            a = rollout(env, seed=2, steps=10)
            for obs, reward, terminated, truncated in a[1:]:
                self.assertTrue(env.observation_space.contains(np.array(obs, np.float32)))
                self.assertIs(type(reward), float)
            self.assertEqual(rollout(env, seed=2, steps=10), a)
            self.assertNotEqual(rollout(env, seed=3, steps=10)[0], a[0])


class GymVecEnvTest(unittest.TestCase):
    def test_batched_spaces_and_shapes(self):
        with lfd.gym.make_vec(SPEC, 4) as envs:
            self.assertEqual(envs.num_envs, 4)
            check_box(self, envs.single_observation_space, (6,))
            check_box(self, envs.single_action_space, (2,), -1.0, 1.0)
            check_box(self, envs.observation_space, (4, 6))
            check_box(self, envs.action_space, (4, 2), -1.0, 1.0)
            obs, infos = envs.reset(seed=0)
            check_obs(self, envs, obs, (4, 6))
            self.assertIsInstance(infos, dict)
            obs, rewards, terminations, truncations, infos = envs.step(envs.action_space.sample())
            check_obs(self, envs, obs, (4, 6))
            self.assertEqual((rewards.shape, rewards.dtype), ((4,), np.float64))
            for flags in (terminations, truncations):
                self.assertEqual((flags.shape, flags.dtype), ((4,), np.bool_))
            self.assertEqual(infos["success"].shape, (4,))
            self.assertTrue(infos["_success"].all())
            self.assertNotIn("final_obs", infos)
            self.assertIsNone(envs.render_mode)
            self.assertIs(envs.unwrapped, envs)

    def test_matches_lfd_vec_env_and_is_reproducible(self):
        def run(seed):
            with lfd.gym.make_vec(SPEC, 3, horizon=6) as envs:
                rows = [envs.reset(seed=seed)[0].tolist()]
                for t in range(14):
                    step = envs.step(np.full((3, 2), 0.05 * t - 0.3, np.float32))
                    rows.append((step[0].tolist(), step[1].tolist(), step[3].tolist()))
                return rows

        a = run(5)
        self.assertEqual(run(5), a)
        self.assertNotEqual(run(6)[0], a[0])
        with lfd.VecEnv(SPEC + "?horizon=6", 3) as venv:
            self.assertEqual([list(map(float, r)) for r in venv.reset(5)], a[0])
            for t in range(14):
                obs, rew, flags, fin = venv.step(np.full((3, 2), 0.05 * t - 0.3, np.float32))
                self.assertEqual(np.asarray(obs).tolist(), a[t + 1][0])
                self.assertEqual(np.asarray(rew, np.float64).tolist(), a[t + 1][1])
        with self.assertRaises(TypeError):
            lfd.gym.make_vec(SPEC, 2).reset(seed=[1, 2])

    def test_same_step_autoreset(self):
        seed, n = 9, 3
        with lfd.gym.make_vec(SPEC, n, max_episode_steps=4) as envs:
            mode = envs.metadata["autoreset_mode"]
            self.assertEqual(getattr(mode, "value", mode), "SameStep")
            envs.reset(seed=seed)
            acts = np.zeros((n, 2), np.float32)
            for t in range(3):
                obs, _, terminations, truncations, infos = envs.step(acts)
                self.assertFalse(truncations.any())
                self.assertNotIn("final_obs", infos)
            obs, _, terminations, truncations, infos = envs.step(acts)
        self.assertTrue(truncations.all())
        self.assertFalse(terminations.any())
        self.assertTrue(infos["_final_obs"].all())
        self.assertTrue(infos["_final_info"].all())
        self.assertEqual(infos["final_info"]["end_flags"].tolist(), [lfd.END_TRUNCATED] * n)
        # What one env does: the ended episode's last observation in
        # final_obs, the next episode's first (seeded as lfd.VecEnv seeds
        # it) in obs.
        with lfd.Env(SPEC + "?horizon=4") as one:
            for i in range(n):
                one.reset(lfd.gym.episode_seed(seed, i, 0))
                for _ in range(4):
                    last, _, _ = one.step([0.0, 0.0])
                np.testing.assert_array_equal(infos["final_obs"][i], last)
                np.testing.assert_array_equal(obs[i], one.reset(lfd.gym.episode_seed(seed, i, 1)))
        with self.assertRaises(ValueError):
            lfd.gym.make_vec(SPEC, 2, autoreset_mode="NextStep")

    def test_discrete_vec_env(self):
        with lfd.gym.make_vec("builtin:mountain_car", 3) as envs:
            self.assertEqual(type(envs.action_space).__name__, "MultiDiscrete")
            self.assertEqual(envs.action_space.nvec.tolist(), [3, 3, 3])
            self.assertEqual(envs.single_action_space.n, 3)
            envs.reset(seed=1)
            obs, rewards, _, _, _ = envs.step(envs.action_space.sample())
            check_obs(self, envs, obs, (3, 2))
            envs.step(np.array([0, 1, 2]))
            with self.assertRaises(TypeError):
                envs.step(np.array([0.5, 1.0, 2.0]))


class Line:
    """A pure-Python Gymnasium-style env (no gymnasium import): a point on a
    line moves toward a goal. obs [x, goal] in [-2, 2]; action Box [-1, 1];
    terminated with info["success"] within 0.05 of the goal; truncated after
    `limit` steps. Counts its resets, steps and closes."""

    def __init__(self, limit=30, fail_at=None):
        self.observation_space = lfd.gym.Box(-2.0, 2.0, (2,))
        self.action_space = lfd.gym.Box(-1.0, 1.0, (1,))
        self.limit, self.fail_at = limit, fail_at
        self.seeds, self.steps, self.closed = [], 0, False
        self.rng = np.random.default_rng()

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.seeds.append(seed)
        self.x, self.goal = self.rng.uniform(-1, 1, size=2)
        self.t = 0
        return np.array([self.x, self.goal], np.float32), {}

    def step(self, action):
        self.steps += 1
        if self.fail_at is not None and self.steps >= self.fail_at:
            raise RuntimeError("the simulator exploded")
        self.x = float(np.clip(self.x + 0.1 * float(np.clip(action[0], -1, 1)), -2, 2))
        self.t += 1
        success = abs(self.x - self.goal) < 0.05
        obs = np.array([self.x, self.goal], np.float32)
        return obs, 1.0 if success else -0.01, success, self.t >= self.limit, {"success": success}

    def close(self):
        self.closed = True

    @staticmethod
    def expert(obs):
        return [float(np.clip(5.0 * (obs[1] - obs[0]), -1, 1))]


class Steps3:
    """A Discrete(3, start=-1) Gymnasium-style env: the action moves x by -1, 0 or +1."""

    def __init__(self):
        self.observation_space = lfd.gym.Box(-100.0, 100.0, (1,))
        self.action_space = lfd.gym.Discrete(3, start=-1)
        self.actions = []

    def reset(self, *, seed=None, options=None):
        self.x = 0
        return np.zeros(1, np.float32), {}

    def step(self, action):
        self.actions.append(action)
        self.x += action
        return np.array([self.x], np.float32), 0.0, False, False, {}


def record_line_expert(env, episodes, seed=0):
    """Records Line.expert through the lfd env (host loop, as reach1d does)."""
    ds = lfd.Dataset.for_env(env)
    for e in range(episodes):
        obs = env.reset(seed + e)
        ds.begin_episode(0)
        flags = 0
        while not flags:
            act = Line.expert(obs)
            next_obs, reward, flags = env.step(act)
            ds.add_step(obs, act, reward)
            obs = next_obs
        ds.end_episode(obs, flags)
    return ds


class FromGymTest(unittest.TestCase):
    def test_spaces_seeds_and_flags_map_to_lfd(self):
        line = Line()
        with lfd.Env.from_gym(line) as env:
            self.assertIsInstance(env, lfd.Env)
            self.assertEqual((env.obs_dim, env.act_dim, env.discrete), (2, 1, False))
            self.assertEqual(env.name, "python:Line")
            low, high = env.action_bounds()
            self.assertEqual((list(low), list(high)), ([-1.0], [1.0]))
            obs = env.reset(12)
            self.assertEqual(line.seeds, [12])  # lfd's episode seed reaches reset(seed=)
            _, reward, flags = env.step([0.0])
            self.assertEqual(flags, 0)
            self.assertAlmostEqual(reward, -0.01, places=6)
            while not flags:
                obs, reward, flags = env.step(Line.expert(obs))
            self.assertEqual(flags, lfd.END_TERMINATED | lfd.END_SUCCESS)
            obs = env.reset(13)
            away = [-math.copysign(1.0, float(obs[1] - obs[0]))]
            for t in range(1, 31):
                _, _, flags = env.step(away)
                if flags:
                    break
            self.assertEqual((t, flags), (30, lfd.END_TRUNCATED))
        self.assertTrue(line.closed)  # the lfd env owns the Python env

    def test_discrete_with_start(self):
        sim = Steps3()
        with lfd.Env.from_gym(sim, horizon=5, name="python:steps3") as env:
            self.assertTrue(env.discrete)
            self.assertEqual((env.n_actions, env.horizon, env.name), (3, 5, "python:steps3"))
            env.reset(0)
            env.step(0)
            obs, _, _ = env.step(2)
            self.assertEqual(sim.actions, [-1, 1])  # lfd index i -> start + i
            self.assertEqual(float(obs[0]), 0.0)
            for _ in range(2):
                env.step(1)
            _, _, flags = env.step(1)
            self.assertEqual(flags, lfd.END_TRUNCATED)  # lfd's horizon

    def test_lfd_to_gym_to_lfd_is_exact(self):
        with lfd.Env.from_gym(lfd.gym.make(SPEC)) as wrapped, lfd.Env(SPEC) as raw:
            self.assertEqual(wrapped.horizon, 50)  # from the spec's max_episode_steps
            for seed in (0, 1):
                a, b = wrapped.reset(seed), raw.reset(seed)
                np.testing.assert_array_equal(a, b)
                flags_a = flags_b = 0
                while not (flags_a or flags_b):
                    act = raw.expert_act(b)
                    a, ra, flags_a = wrapped.step(act)
                    b, rb, flags_b = raw.step(act)
                    np.testing.assert_array_equal(a, b)
                    self.assertEqual(ra, rb)
                self.assertEqual(flags_a, flags_b)
                self.assertTrue(flags_a & lfd.END_SUCCESS)

    def test_record_train_evaluate(self):
        with lfd.Env.from_gym(lambda: Line()) as env:
            demos = record_line_expert(env, episodes=30)
            self.assertEqual(demos.info().episodes, 30)
            self.assertGreater(demos.info().success_rate, 0.9)
            with lfd.Learner("bc", {"seed": 1}) as learner:
                learner.add_demonstrations(demos)
                learner.set_env(env)
                learner.train(1500)
                policy = learner.export_policy()
            result = lfd.evaluate(policy, env, episodes=10, seed=1000)
            self.assertEqual(result.episodes, 10)
            self.assertGreaterEqual(result.success_rate, 0.8)
            again = lfd.record(env, policy=policy, episodes=4, seed=50)
            self.assertEqual(again.info().episodes, 4)
            for h in (policy, demos, again):
                h.close()

    def test_factory_makes_independent_envs(self):
        made = []

        def factory():
            made.append(Line())
            return made[-1]

        with lfd.Env.from_gym(factory, num_envs=3) as venv:
            self.assertIsInstance(venv, lfd.gym.PyVecEnv)
            self.assertEqual((len(venv), venv.num_envs, len(made)), (3, 3, 3))
            self.assertEqual(len(set(map(id, made))), 3)
            for env, sim in zip(venv, made):
                self.assertIsInstance(env, lfd.Env)
                self.assertIs(env.gym_env, sim)
            obs = venv.reset(4)
            self.assertEqual(obs.shape, (3, 2))
            self.assertEqual([len(sim.seeds) for sim in made], [1, 1, 1])
            self.assertEqual(len(set(sim.seeds[0] for sim in made)), 3)  # one seed each
            # Stepping one env leaves the others where they were.
            before = [(sim.x, sim.t) for sim in made]
            venv[0].step([1.0])
            self.assertEqual([(sim.x, sim.t) for sim in made[1:]], before[1:])
            self.assertNotEqual((made[0].x, made[0].t), before[0])
            obs, rewards, flags, final = venv.step(np.zeros((3, 1), np.float32))
            self.assertEqual([sim.steps for sim in made], [2, 1, 1])
            # Each can be recorded on its own.
            ds = lfd.record(venv[2], episodes=2, seed=0, random_prob=1.0)
            self.assertEqual(len(ds), 2)
            ds.close()
        self.assertTrue(all(sim.closed for sim in made))
        with self.assertRaises(TypeError):
            lfd.Env.from_gym(Line(), num_envs=3)  # one Python env cannot be three
        with self.assertRaises(ValueError):
            lfd.Env.from_gym(Line, num_envs=0)

    def test_py_vec_env_matches_lfd_vec_env(self):
        spec = SPEC + "?horizon=5"
        with lfd.Env.from_gym(lambda: lfd.gym.make(spec), num_envs=3) as pv, \
                lfd.VecEnv(spec, 3) as venv:
            np.testing.assert_array_equal(pv.reset(21), venv.reset(21))
            for t in range(12):
                acts = np.full((3, 2), 0.1 * (t % 4) - 0.15, np.float32)
                a, b = pv.step(acts), venv.step(acts)
                for x, y in zip(a, b):
                    np.testing.assert_array_equal(np.asarray(x), np.asarray(y))
            with self.assertRaises(lfd.LFDError) as ctx:
                pv.step(np.zeros((2, 2), np.float32))
            self.assertEqual(ctx.exception.status, lfd.E_DIMENSION)

    def test_exceptions_in_the_python_env_raise(self):
        with lfd.Env.from_gym(Line(fail_at=3)) as env:
            env.reset(0)
            env.step([0.0])
            env.step([0.0])
            with self.assertRaises(lfd.LFDError) as ctx:
                env.step([0.0])
            self.assertEqual(ctx.exception.status, lfd.E_CALLBACK)
            self.assertIsInstance(ctx.exception.__cause__, RuntimeError)
            self.assertIn("the simulator exploded", str(ctx.exception))
            # Through lfd's own rollout loops too, and the env stays usable.
            with self.assertRaises(lfd.LFDError) as ctx:
                lfd.record(env, episodes=1, random_prob=1.0)
            self.assertIsInstance(ctx.exception.__cause__, RuntimeError)
            env.gym_env.fail_at = None
            env.reset(0)
            env.step([0.0])
        with lfd.Env.from_gym(lambda: Line(fail_at=1), num_envs=2) as venv:
            venv.reset(0)
            with self.assertRaises(lfd.LFDError) as ctx:
                venv.step(np.zeros((2, 1), np.float32))
            self.assertIsInstance(ctx.exception.__cause__, RuntimeError)
            with self.assertRaises(lfd.LFDError) as ctx:  # must be reset again
                venv.step(np.zeros((2, 1), np.float32))
            self.assertEqual(ctx.exception.status, lfd.E_STATE)

    def test_non_gymnasium_envs_are_refused_clearly(self):
        class OldGym(Line):  # gym < 0.26: step -> 4 values
            def step(self, action):
                return super().step(action)[:4]

        with lfd.Env.from_gym(OldGym()) as env:
            env.reset(0)
            with self.assertRaises(lfd.LFDError) as ctx:
                env.step([0.0])
            self.assertIsInstance(ctx.exception.__cause__, TypeError)
            self.assertIn("terminated, truncated", str(ctx.exception))

        class DictObs(Line):
            def __init__(self):
                super().__init__()
                self.observation_space = {"x": lfd.gym.Box(0, 1, (1,))}

        with self.assertRaises(TypeError):
            lfd.Env.from_gym(DictObs())
        with self.assertRaises(TypeError):
            lfd.Env.from_gym(42)

    def test_online_learner_copies_need_a_factory(self):
        # An env instance cannot be copied: a learner's num_envs > 1 is refused.
        with lfd.Env.from_gym(Line()) as env, lfd.Learner("ppo", {"num_envs": 2}) as learner:
            learner.set_env(env)
            with self.assertRaises(lfd.LFDError) as ctx:
                learner.train(64)
            self.assertEqual(ctx.exception.status, lfd.E_CONFIG)
            self.assertIn("clone callback", str(ctx.exception))

    def test_online_learner_copies_a_factory_env(self):
        made = []

        def factory():
            made.append(Line(limit=20))
            return made[-1]

        with lfd.Env.from_gym(factory) as env:
            with lfd.Learner("ppo", {"num_envs": 3, "steps_per_rollout": 32, "seed": 1}) as learner:
                learner.set_env(env)
                learner.train(3 * 32 * 2)
                # The env and the learner's two copies, each stepped by the learner.
                self.assertEqual(len(made), 3)
                self.assertTrue(all(m.steps > 0 for m in made), [m.steps for m in made])
                self.assertEqual(len({id(m.rng) for m in made}), 3)
            # Destroying the learner closes its copies, not the host's env.
            self.assertEqual([m.closed for m in made], [False, True, True])

    def test_an_exception_in_a_copy_raises(self):
        made = []

        def factory():
            made.append(Line(limit=20, fail_at=None if not made else 5))
            return made[-1]

        with lfd.Env.from_gym(factory) as env:
            with lfd.Learner("ppo", {"num_envs": 2, "steps_per_rollout": 32}) as learner:
                learner.set_env(env)
                with self.assertRaises(lfd.LFDError) as ctx:
                    learner.train(64)
                self.assertEqual(ctx.exception.status, lfd.E_CALLBACK)
                self.assertIsInstance(ctx.exception.__cause__, RuntimeError)


# A stand-in for the parts of gymnasium lfd.gym uses (not gymnasium itself,
# which is not installed): its space classes, Env, VectorEnv, AutoresetMode,
# batch_space and an EnvSpec whose id parser refuses "?".
STUB = {
    "gymnasium/__init__.py": """
class Env:
    metadata = {"render_modes": []}
    render_mode = None
    spec = None
from . import spaces, vector, envs
""",
    "gymnasium/spaces.py": """
import numpy as np
class Box:
    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        self.shape, self.dtype = tuple(shape), np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, dtype), shape)
        self.high = np.broadcast_to(np.asarray(high, dtype), shape)
class Discrete:
    def __init__(self, n, seed=None, start=0):
        self.n, self.start, self.shape = n, start, ()
class MultiDiscrete:
    def __init__(self, nvec, dtype=np.int64, seed=None, start=None):
        self.nvec = np.asarray(nvec)
""",
    "gymnasium/vector/__init__.py": """
import enum
class VectorEnv:
    closed = False
class AutoresetMode(enum.Enum):
    NEXT_STEP = "NextStep"
    SAME_STEP = "SameStep"
    DISABLED = "Disabled"
from . import utils
""",
    "gymnasium/vector/utils.py": """
def batch_space(space, n):
    return ("batched", space, n)
""",
    "gymnasium/envs/__init__.py": "from . import registration\n",
    "gymnasium/envs/registration.py": """
class EnvSpec:
    def __init__(self, id, entry_point=None, max_episode_steps=None, kwargs=None,
                 vector_entry_point=None):
        if "?" in id:
            raise ValueError("bad id")
        self.id, self.entry_point, self.max_episode_steps = id, entry_point, max_episode_steps
        self.kwargs, self.vector_entry_point = kwargs, vector_entry_point
""",
}

STUB_SCRIPT = r"""
import sys
sys.path.insert(0, %(stub)r)
sys.path.insert(0, %(bindings)r)
import gymnasium, lfd
assert lfd.gym.have_gymnasium()
env = lfd.gym.make("builtin:point_reach")
assert isinstance(env, gymnasium.Env) and isinstance(env, lfd.gym.GymEnv), type(env).__mro__
assert type(env.action_space) is gymnasium.spaces.Box and env.action_space.shape == (2,)
assert type(env.observation_space) is gymnasium.spaces.Box
assert type(env.spec) is gymnasium.envs.registration.EnvSpec, env.spec
assert env.spec.entry_point == "lfd.gym:make" and env.spec.max_episode_steps == 50
obs, info = env.reset(seed=0)
env.step([0.0, 0.0])
# A name gymnasium's parser refuses keeps lfd's own EnvSpec.
assert type(lfd.gym.make("builtin:point_reach", horizon=5).spec) is lfd.gym.EnvSpec
car = lfd.gym.make("builtin:mountain_car")
assert type(car.action_space) is gymnasium.spaces.Discrete and car.action_space.n == 3
venv = lfd.gym.make_vec("builtin:point_reach", 2,
                        autoreset_mode=gymnasium.vector.AutoresetMode.SAME_STEP)
assert isinstance(venv, gymnasium.vector.VectorEnv) and isinstance(venv, lfd.gym.GymVecEnv)
assert venv.metadata["autoreset_mode"] is gymnasium.vector.AutoresetMode.SAME_STEP
assert venv.action_space[0] == "batched" and venv.action_space[2] == 2
venv.reset(seed=1)
venv.step([[0.0, 0.0]] * 2)
try:
    lfd.gym.make_vec("builtin:point_reach", 2,
                     autoreset_mode=gymnasium.vector.AutoresetMode.NEXT_STEP)
except ValueError:
    pass
else:
    raise AssertionError("NEXT_STEP accepted")
print("ok")
"""

HIDDEN_SCRIPT = r"""
import sys
sys.path.insert(0, %(stub)r)
sys.path.insert(0, %(bindings)r)
import lfd
env = lfd.gym.make("builtin:point_reach")
print(lfd.gym.have_gymnasium(), type(env.action_space).__module__,
      any(c.__module__.split(".")[0] == "gymnasium" for c in type(env).__mro__))
"""


class WithGymnasiumTest(unittest.TestCase):
    """The gymnasium branch of lfd.gym, against a stand-in gymnasium."""

    def run_script(self, script, extra_env=None):
        with tempfile.TemporaryDirectory() as stub:
            for path, text in STUB.items():
                full = os.path.join(stub, path)
                os.makedirs(os.path.dirname(full), exist_ok=True)
                with open(full, "w") as f:
                    f.write(text)
            code = script % {"stub": stub,
                                  "bindings": os.path.join(REPO, "bindings", "python")}
            env = dict(os.environ, **(extra_env or {}))
            return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                                  text=True, timeout=scaled_timeout(60))

    def test_gymnasium_spaces_and_base_classes(self):
        proc = self.run_script(STUB_SCRIPT)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(proc.stdout.strip(), "ok")

    def test_lfd_no_gymnasium_hides_it(self):
        proc = self.run_script(HIDDEN_SCRIPT, {"LFD_NO_GYMNASIUM": "1"})
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(proc.stdout.split(), ["False", "lfd.gym", "False"])
        proc = self.run_script(HIDDEN_SCRIPT)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(proc.stdout.split(), ["True", "gymnasium.spaces", "True"])


class ImportTest(unittest.TestCase):
    def test_exported(self):
        self.assertIn("gym", lfd.__all__)
        for name in lfd.gym.__all__:
            obj = getattr(lfd.gym, name)
            if callable(obj):
                self.assertTrue(obj.__doc__, name)
        self.assertTrue(lfd.Env.from_gym.__doc__)
        self.assertEqual(lfd.gym.episode_seed(0, 0, 0), lfd.gym.episode_seed(0, 0, 0))
        self.assertNotEqual(lfd.gym.episode_seed(0, 0, 0), lfd.gym.episode_seed(0, 1, 0))


if __name__ == "__main__":
    unittest.main()
