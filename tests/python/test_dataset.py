"""Dataset: recording, info, levels, episode data, files and errors."""

import math
import os
import tempfile
import unittest

from _common import lfd


def fill(ds, episodes=3, steps=4, level=0, success=True):
    for e in range(episodes):
        ds.begin_episode(level)
        for t in range(steps):
            ds.add_step([e, t, 0.5], [0.1 * t, -0.1 * t], 1.0)
        ds.end_episode([e, steps, 0.5], lfd.END_SUCCESS | lfd.END_TERMINATED if success
                       else lfd.END_TRUNCATED)


class BoostTest(unittest.TestCase):
    def test_expert_rollouts_replace_worse_demonstrations(self):
        with lfd.Env("builtin:point_reach") as env:
            noisy = lfd.record(env, episodes=10, seed=0, noise=1.0)
            before = noisy.info()
            out = lfd.boost(noisy, None, env, by="length", seed=0)  # the same starts
            self.assertEqual(out["candidates"], 10)
            self.assertEqual(out["replaced"] + out["added"] + out["rejected"], 10)
            self.assertGreater(out["replaced"], 0)
            after = noisy.info()
            self.assertEqual(after.episodes, 10)
            self.assertGreater(after.mean_return, before.mean_return)
            self.assertGreaterEqual(after.success_rate, before.success_rate)
            # Boosting again with the same rollouts changes nothing.
            again = lfd.boost(noisy, None, env, by="length", seed=0)
            self.assertEqual(again["replaced"] + again["added"], 0)
            with self.assertRaises(ValueError):
                lfd.boost(noisy, None, env, by="shortest")
            with lfd.Env("builtin:pendulum") as other, self.assertRaises(lfd.LFDError) as ctx:
                lfd.boost(noisy, None, other)
            self.assertEqual(ctx.exception.status_name, "LFD_E_DIMENSION")
            self.assertEqual(noisy.info().episodes, 10)


class DatasetTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def test_record_and_info(self):
        with lfd.Dataset(3, 2) as ds:
            fill(ds, episodes=3, steps=4, level=0)
            fill(ds, episodes=2, steps=5, level=1, success=False)
            info = ds.info()
            self.assertEqual((info.obs_dim, info.act_dim, info.action_kind), (3, 2, lfd.SPACE_BOX))
            self.assertEqual(info.episodes, 5)
            self.assertEqual(info.steps, 3 * 4 + 2 * 5)
            self.assertEqual(info.num_levels, 2)
            self.assertEqual(len(ds), 5)
            self.assertAlmostEqual(info.success_rate, 3 / 5)
            levels = ds.levels()
            self.assertEqual([lv.level for lv in levels], [0, 1])
            self.assertEqual(levels[0].episodes, 3)
            self.assertAlmostEqual(levels[0].mean_return, 4.0)
            self.assertAlmostEqual(levels[1].mean_length, 5.0)
            self.assertAlmostEqual(levels[1].success_rate, 0.0)
            ep = ds.episode_info(4)
            self.assertEqual((ep.quality_level, ep.steps), (1, 5))
            self.assertEqual(ep.end_flags, lfd.END_TRUNCATED)

    def test_episode_data_round_trip(self):
        with lfd.Dataset(3, 2) as ds:
            fill(ds, episodes=2, steps=4)
            obs, act, rew = ds.episode(1)
            self.assertEqual(len(obs), 5)
            self.assertEqual(len(obs[0]), 3)
            self.assertEqual(len(act), 4)
            self.assertAlmostEqual(float(obs[2][1]), 2.0)
            self.assertAlmostEqual(float(obs[4][1]), 4.0)  # the final observation
            self.assertAlmostEqual(float(act[3][1]), -0.3, places=6)
            self.assertEqual([float(r) for r in rew], [1.0] * 4)
            if lfd.HAVE_NUMPY:
                self.assertEqual(obs.shape, (5, 3))
                self.assertEqual(act.shape, (4, 2))

    def test_numpy_inputs(self):
        if not lfd.HAVE_NUMPY:
            self.skipTest("numpy not available")
        import numpy as np
        with lfd.Dataset(3, 2) as ds:
            ds.begin_episode(0)
            ds.add_step(np.array([1, 2, 3], dtype=np.float64), np.zeros((1, 2)), np.float32(0.5))
            ds.end_episode(np.ones(3), 0)
            obs, act, rew = ds.episode(0)
            np.testing.assert_array_equal(obs[0], [1, 2, 3])

    def test_save_load_memory_and_metadata(self):
        path = os.path.join(self.tmp.name, "demos.lfdd")
        with lfd.Dataset(3, 2) as ds:
            fill(ds, episodes=3)
            ds.set_metadata("task", "unit test")
            self.assertEqual(ds.get_metadata("task"), "unit test")
            self.assertIsNone(ds.get_metadata("nope"))
            ds.save(path)
        with lfd.Dataset.load(path) as back:
            self.assertEqual(back.info().episodes, 3)
            self.assertEqual(back.get_metadata("task"), "unit test")
            self.assertAlmostEqual(float(back.episode(2)[0][1][1]), 1.0)
        with open(path, "rb") as f:
            data = f.read()
        with lfd.Dataset.load_memory(data) as mem:
            self.assertEqual(mem.info().steps, 12)

    def test_corrupt_and_missing_files(self):
        bad = os.path.join(self.tmp.name, "bad.lfdd")
        with open(bad, "wb") as f:
            f.write(b"this is not a dataset" * 10)
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.Dataset.load(bad)
        self.assertEqual(ctx.exception.status_name, "LFD_E_FORMAT")
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.Dataset.load(os.path.join(self.tmp.name, "missing.lfdd"))
        self.assertEqual(ctx.exception.status_name, "LFD_E_IO")
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.Dataset.load_memory(b"\0" * 64)
        self.assertEqual(ctx.exception.status_name, "LFD_E_FORMAT")

    def test_wrong_dims_raise_dimension(self):
        with lfd.Dataset(3, 2) as ds:
            ds.begin_episode(0)
            with self.assertRaises(lfd.LFDError) as ctx:
                ds.add_step([1, 2], [0, 0], 0.0)
            self.assertEqual(ctx.exception.status, lfd.E_DIMENSION)
            self.assertIn("3", ctx.exception.message)
            with self.assertRaises(lfd.LFDError) as ctx:
                ds.add_step([1, 2, 3], [0, 0, 0], 0.0)
            self.assertEqual(ctx.exception.status_name, "LFD_E_DIMENSION")
            ds.add_step([1, 2, 3], [0, 0], 0.0)  # the failures changed nothing
            ds.end_episode([1, 2, 3], 0)
            self.assertEqual(ds.info().steps, 1)

    def test_nan_raises_numeric(self):
        with lfd.Dataset(3, 2) as ds:
            ds.begin_episode(0)
            with self.assertRaises(lfd.LFDError) as ctx:
                ds.add_step([1, math.nan, 3], [0, 0], 0.0)
            self.assertEqual(ctx.exception.status_name, "LFD_E_NUMERIC")

    def test_state_errors(self):
        with lfd.Dataset(3, 2) as ds:
            with self.assertRaises(lfd.LFDError) as ctx:
                ds.add_step([1, 2, 3], [0, 0], 0.0)
            self.assertEqual(ctx.exception.status_name, "LFD_E_STATE")
            ds.begin_episode(0)
            with self.assertRaises(lfd.LFDError) as ctx:
                ds.begin_episode(0)
            self.assertEqual(ctx.exception.status_name, "LFD_E_STATE")
            ds.add_step([1, 2, 3], [0, 0], 0.0)
            ds.discard_episode()
            self.assertEqual(ds.info().open_episode, 0)
            self.assertEqual(len(ds), 0)

    def test_discrete_fields_append(self):
        with lfd.Dataset.create_discrete(4, 3) as ds, lfd.Dataset.create_discrete(4, 3) as more:
            self.assertTrue(ds.discrete)
            self.assertEqual((ds.act_dim, ds.n_actions), (1, 3))
            ds.set_field("goal", 2, 2)
            with self.assertRaises(lfd.LFDError) as ctx:
                ds.set_field("outside", 3, 2)
            self.assertEqual(ctx.exception.status_name, "LFD_E_DIMENSION")
            self.assertEqual(ds.info().num_fields, 1)
            more.begin_episode(2)
            more.add_step([0, 0, 0, 0], 2, 0.0)  # a discrete action may be an int
            more.add_step([0, 0, 0, 0], [1], 0.0)
            more.end_episode([0, 0, 0, 0], lfd.END_TRUNCATED)
            ds.append(more)
            ds.append(more)
            self.assertEqual(ds.info().episodes, 2)
            self.assertEqual([float(a[0]) for a in ds.episode(0)[1]], [2.0, 1.0])
            with lfd.Dataset(4, 2) as box:
                with self.assertRaises(lfd.LFDError) as ctx:
                    box.append(ds)
                self.assertEqual(ctx.exception.status_name, "LFD_E_DIMENSION")

    def test_spaces_for_env_bounds_and_env_spec(self):
        env = lfd.Env("builtin:point_reach")
        ds = lfd.Dataset.for_env(env)
        self.assertEqual(ds.env_spec, "builtin:point_reach")
        self.assertEqual([list(b) for b in ds.action_bounds()],
                         [list(b) for b in env.action_bounds()])
        self.assertEqual([f[0] for f in ds.fields()], [f[0] for f in env.fields()])
        low, high = ds.observation_bounds()
        self.assertTrue(all(math.isinf(v) for v in list(low) + list(high)))
        with lfd.Dataset(3, 2) as host:
            host.set_action_bounds([-1, -2], [1, 2])
            host.set_observation_bounds([0, 0, 0], [1, 1, math.inf])
            host.env_spec = "myengine:arm"
            fill(host)
            path = os.path.join(self.tmp.name, "spaces.lfdd")
            host.save(path)
            back = lfd.Dataset.load(path)
            self.assertEqual([list(b) for b in back.action_bounds()], [[-1.0, -2.0], [1.0, 2.0]])
            self.assertEqual(back.observation_bounds()[1][2], math.inf)
            self.assertEqual(back.env_spec, "myengine:arm")
            with self.assertRaises(lfd.LFDError) as ctx:
                host.set_action_bounds([2, 0], [1, 1])
            self.assertEqual(ctx.exception.status_name, "LFD_E_INVALID_ARGUMENT")
            host.set_action_bounds(None, None)
            self.assertEqual(list(host.action_bounds()[0]), [-math.inf, -math.inf])

    def test_create_errors(self):
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.Dataset(0, 2)
        self.assertEqual(ctx.exception.status_name, "LFD_E_INVALID_ARGUMENT")
        with self.assertRaises(lfd.LFDError):
            lfd.Dataset.create_discrete(3, 1)


if __name__ == "__main__":
    unittest.main()


class ListingTest(unittest.TestCase):
    def test_fields_metadata_and_envs(self):
        import lfd
        self.assertIn("builtin:point_reach", lfd.envs())
        env = lfd.Env("builtin:point_reach")
        ds = lfd.Dataset(6, 2)
        lfd.record(env, ds, episodes=1)
        ds.set_metadata("zzz", "last")
        self.assertEqual([f[0] for f in ds.fields()], ["position", "velocity", "goal"])
        md = ds.metadata()
        self.assertEqual(md["zzz"], "last")
        self.assertEqual(md["task"], "builtin:point_reach")
