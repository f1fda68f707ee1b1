"""Env: built-in tasks and Python callback envs."""

import unittest

from _common import lfd
from reach1d import HORIZON, Reach1D


class BuiltinEnvTest(unittest.TestCase):
    def test_point_reach(self):
        with lfd.Env("builtin:point_reach") as env:
            info = env.info()
            self.assertEqual(info.action_kind, lfd.SPACE_BOX)
            self.assertTrue(info.has_expert)
            self.assertIn("point_reach", env.name)
            obs = env.reset(7)
            self.assertEqual(len(obs), env.obs_dim)
            self.assertEqual([float(v) for v in env.reset(7)], [float(v) for v in obs])
            low, high = env.action_bounds()
            self.assertEqual(len(low), env.act_dim)
            self.assertTrue(all(lo < hi for lo, hi in zip(low, high)))
            names = [name for name, _, _ in env.fields()]
            self.assertIn("goal", names)
            act = env.expert_act(obs)
            self.assertEqual(len(act), env.act_dim)
            next_obs, reward, flags = env.step(act)
            self.assertEqual(len(next_obs), env.obs_dim)
            self.assertIsInstance(reward, float)

    def test_describe_lists_options(self):
        text = lfd.describe("builtin:mountain_car")
        self.assertIn("actions=discrete (discrete|continuous)", text)
        with self.assertRaises(lfd.LFDError) as cm:
            lfd.describe("builtin:nope")
        self.assertEqual(cm.exception.status, lfd.E_NOT_FOUND)

    def test_config_keys(self):
        with lfd.Config({"b": 1, "a": 2}) as cfg:
            self.assertEqual(cfg.keys(), ["a", "b"])

    def test_vec_env_matches_across_thread_counts(self):
        def run(threads):
            with lfd.VecEnv("builtin:pendulum", 3, threads) as venv:
                self.assertEqual(venv.num_envs, 3)
                rows = [list(map(float, r)) for r in venv.reset(5)]
                for t in range(5):
                    obs, rew, flags, fin = venv.step([[0.1 * t]] * 3)
                    rows += [list(map(float, r)) for r in obs]
                return rows
        self.assertEqual(run(1), run(2))
        with lfd.VecEnv("builtin:pendulum", 2) as venv:
            venv.reset(1)
            with self.assertRaises(lfd.LFDError) as cm:
                venv.step([[0.0]])
            self.assertEqual(cm.exception.status, lfd.E_DIMENSION)

    def test_wrong_action_size_raises_dimension(self):
        with lfd.Env("builtin:point_reach") as env:
            env.reset(0)
            with self.assertRaises(lfd.LFDError) as ctx:
                env.step([0.0] * (env.act_dim + 1))
            self.assertEqual(ctx.exception.status_name, "LFD_E_DIMENSION")

    def test_unknown_spec_raises_not_found(self):
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.Env("builtin:no_such_task")
        self.assertEqual(ctx.exception.status_name, "LFD_E_NOT_FOUND")

    def test_step_before_reset_raises_state(self):
        with lfd.Env("builtin:point_reach") as env:
            with self.assertRaises(lfd.LFDError) as ctx:
                env.step([0.0] * env.act_dim)
            self.assertEqual(ctx.exception.status_name, "LFD_E_STATE")


class CallbackEnvTest(unittest.TestCase):
    def test_reset_step_through_lfd(self):
        sim = Reach1D()
        with sim.make_env() as env:
            self.assertEqual((env.obs_dim, env.act_dim, env.horizon), (2, 1, HORIZON))
            self.assertEqual(env.name, "python:reach1d")
            obs = env.reset(3)
            self.assertEqual(sim.resets, 1)
            self.assertAlmostEqual(float(obs[0]), sim.x, places=6)
            obs2, reward, flags = env.step([1.0])
            self.assertAlmostEqual(float(obs2[0]), float(obs[0]) + 0.1, places=5)
            self.assertAlmostEqual(reward, -0.01, places=6)
            self.assertEqual(flags, 0)

    def test_state_callbacks(self):
        sim = Reach1D()
        with sim.make_env() as env:
            env.reset(1)
            state = env.get_state()
            self.assertEqual(len(state), 2)
            env.step([1.0])
            obs = env.set_state(state)
            self.assertAlmostEqual(float(obs[0]), float(state[0]), places=6)

    def test_horizon_truncates(self):
        sim = Reach1D()
        far = dict(reset=lambda seed: sim.set_state([0.0, 100.0]))  # the goal is out of reach
        with sim.make_env(**far) as env:
            env.reset(0)
            flags = 0
            steps = 0
            while not flags:
                _, _, flags = env.step([0.0])
                steps += 1
            self.assertEqual(steps, HORIZON)
            self.assertTrue(flags & lfd.END_TRUNCATED)

    def test_exception_in_callback_raises_callback_error(self):
        def broken_step(act):
            raise RuntimeError("simulator exploded")

        sim = Reach1D()
        with sim.make_env(step=broken_step) as env:
            env.reset(0)
            with self.assertRaises(lfd.LFDError) as ctx:
                env.step([0.0])
            self.assertEqual(ctx.exception.status, lfd.E_CALLBACK)
            self.assertIn("simulator exploded", str(ctx.exception))
            self.assertIsInstance(ctx.exception.__cause__, RuntimeError)

    def test_wrong_size_from_callback_raises_callback_error(self):
        sim = Reach1D()
        with sim.make_env(reset=lambda seed: [1.0, 2.0, 3.0]) as env:
            with self.assertRaises(lfd.LFDError) as ctx:
                env.reset(0)
            self.assertEqual(ctx.exception.status_name, "LFD_E_CALLBACK")
            self.assertEqual(ctx.exception.__cause__.status_name, "LFD_E_DIMENSION")

    def test_discrete_callback_env(self):
        seen = []

        def step(act):
            seen.append(list(act))
            return [float(act[0])], 0.0, lfd.END_TERMINATED if act[0] == 2 else 0

        with lfd.Env.from_callbacks(1, 1, lambda seed: [0.0], step, n_actions=3) as env:
            self.assertTrue(env.discrete)
            self.assertEqual(env.n_actions, 3)
            env.reset(0)
            self.assertEqual(env.step(1)[2], 0)  # an int action is accepted
            obs, _, flags = env.step([2])
            self.assertEqual(flags, lfd.END_TERMINATED)
            self.assertEqual(seen, [[1.0], [2.0]])
            env.reset(0)
            with self.assertRaises(lfd.LFDError) as ctx:
                env.step(3)
            self.assertEqual(ctx.exception.status_name, "LFD_E_INVALID_ARGUMENT")
            with self.assertRaises(lfd.LFDError) as ctx:
                env.action_bounds()
            self.assertEqual(ctx.exception.status_name, "LFD_E_UNSUPPORTED")

    def test_bad_callback_table_is_refused(self):
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.Env.from_callbacks(2, 2, lambda seed: [0, 0], lambda a: ([0, 0], 0, 0),
                                   n_actions=3)  # discrete needs act_dim 1
        self.assertEqual(ctx.exception.status_name, "LFD_E_INVALID_ARGUMENT")
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.Env.from_callbacks(2, 1, lambda seed: [0, 0], lambda a: ([0, 0], 0, 0),
                                   action_low=[0, 1])
        self.assertEqual(ctx.exception.status_name, "LFD_E_DIMENSION")

    def test_env_survives_losing_python_references(self):
        import gc
        env = Reach1D().make_env()
        gc.collect()  # the ctypes callbacks must still be alive
        env.reset(0)
        env.step([0.5])
        env.close()


if __name__ == "__main__":
    unittest.main()
