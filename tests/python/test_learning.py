"""Learner, Policy, evaluate and record end to end, through Python only."""

import os
import tempfile
import unittest

from _common import lfd
from reach1d import Reach1D, record_expert

TRAIN_STEPS = 2000


class CloneCallbackEnvTest(unittest.TestCase):
    """A simulator written in Python, recorded and cloned with bc."""

    @classmethod
    def setUpClass(cls):
        cls.sim = Reach1D()
        cls.env = cls.sim.make_env()
        cls.demos = record_expert(cls.env, episodes=40, seed=0)
        cls.learner = lfd.Learner("bc")
        cls.learner.add_demonstrations(cls.demos)
        cls.learner.set_env(cls.env)
        cls.reports = []
        cls.learner.train(TRAIN_STEPS, progress=cls.reports.append)
        cls.policy = cls.learner.export_policy()

    @classmethod
    def tearDownClass(cls):
        for h in (cls.policy, cls.learner, cls.demos, cls.env):
            h.close()

    def test_demonstrations_are_good(self):
        info = self.demos.info()
        self.assertEqual(info.episodes, 40)
        self.assertGreater(info.success_rate, 0.95)

    def test_progress_reports_are_well_formed(self):
        for p in self.reports:  # maybe none: reports come about every 100 ms
            self.assertIsInstance(p, lfd.Progress)
            self.assertEqual(p.phase, "train")
            self.assertLessEqual(p.done, TRAIN_STEPS)

    def test_clone_solves_the_task(self):
        result = lfd.evaluate(self.policy, self.env, episodes=20, seed=1000)
        self.assertEqual(result.episodes, 20)
        self.assertGreaterEqual(result.success_rate, 0.8)
        seen = []
        again = lfd.evaluate(self.policy, self.env, episodes=20, seed=1000, progress=seen.append)
        self.assertEqual(again.mean_return, result.mean_return)  # deterministic
        # Reports come about every 100 ms, so a short call may make none.
        for p in seen:
            self.assertEqual(p.phase, "eval")
            self.assertLessEqual(p.done, 20)

    def test_act_and_act_batch_agree(self):
        obs = [[0.0, 0.5], [0.3, -0.2], [-0.9, 0.9]]
        batch = self.policy.act_batch(obs)
        self.assertEqual(len(batch), 3)
        for row, o in zip(batch, obs):
            single = self.policy.act(o)
            self.assertEqual(len(single), 1)
            self.assertAlmostEqual(float(single[0]), float(row[0]), places=6)
        # Moves toward the goal, as the expert does.
        self.assertGreater(float(self.policy.act([0.0, 0.8])[0]), 0.0)
        self.assertLess(float(self.policy.act([0.0, -0.8])[0]), 0.0)

    def test_wrong_dims_raise_dimension(self):
        with self.assertRaises(lfd.LFDError) as ctx:
            self.policy.act([0.0, 0.5, 1.0])
        self.assertEqual(ctx.exception.status, lfd.E_DIMENSION)
        with self.assertRaises(lfd.LFDError) as ctx:
            self.policy.act_batch([0.0, 0.5, 1.0])
        self.assertEqual(ctx.exception.status_name, "LFD_E_DIMENSION")
        with lfd.Env("builtin:point_reach") as other:
            if other.obs_dim != self.policy.obs_dim:
                with self.assertRaises(lfd.LFDError) as ctx:
                    lfd.evaluate(self.policy, other, episodes=1)
                self.assertEqual(ctx.exception.status_name, "LFD_E_DIMENSION")

    def test_policy_files_and_memory(self):
        info = self.policy.info()
        self.assertEqual(info.algorithm, "bc")
        self.assertEqual((info.obs_dim, info.act_dim), (2, 1))
        self.assertGreater(info.num_parameters, 0)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "p.lfdp")
            self.policy.save(path)
            with lfd.Policy.load(path) as back:
                self.assertEqual(list(map(float, back.act([0.1, 0.4]))),
                                 list(map(float, self.policy.act([0.1, 0.4]))))
            with open(path, "rb") as f:
                data = f.read()
            bad = os.path.join(tmp, "bad.lfdp")
            with open(bad, "wb") as f:
                f.write(data[: len(data) // 2])
            with self.assertRaises(lfd.LFDError) as ctx:
                lfd.Policy.load(bad)
            self.assertEqual(ctx.exception.status_name, "LFD_E_FORMAT")
        image = self.policy.save_memory()
        self.assertIsInstance(image, bytes)
        with lfd.Policy.load_memory(image) as mem:
            self.assertEqual(mem.info().num_parameters, info.num_parameters)


class LearnerTest(unittest.TestCase):
    def setUp(self):
        self.env = Reach1D().make_env()
        self.demos = record_expert(self.env, episodes=10, seed=0)

    def tearDown(self):
        self.demos.close()
        self.env.close()

    def test_registry(self):
        self.assertIn("bc", lfd.learners())
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.Learner("no_such_algorithm")
        self.assertEqual(ctx.exception.status_name, "LFD_E_NOT_FOUND")
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.Learner("bc", {"no_such_key": 1})
        self.assertEqual(ctx.exception.status_name, "LFD_E_CONFIG")

    def test_train_without_demonstrations_raises_state(self):
        with lfd.Learner("bc") as learner:
            with self.assertRaises(lfd.LFDError) as ctx:
                learner.train(10)
            self.assertEqual(ctx.exception.status_name, "LFD_E_STATE")
            with self.assertRaises(lfd.LFDError) as ctx:
                learner.export_policy()
            self.assertEqual(ctx.exception.status_name, "LFD_E_STATE")

    def test_progress_can_cancel(self):
        # No early stopping, so training runs long enough to be reported on.
        seen = []

        def cancel(p):
            seen.append(p)
            return True

        with lfd.Learner("bc", {"patience": 1000000}) as learner:
            learner.add_demonstrations(self.demos)
            with self.assertRaises(lfd.LFDError) as ctx:
                learner.train(10000000, progress=cancel)
            self.assertEqual(ctx.exception.status, lfd.E_CANCELLED)
            self.assertEqual(len(seen), 1)
            self.assertEqual(seen[0].phase, "train")
            self.assertGreater(seen[0].done, 0)
            with learner.export_policy() as policy:  # still consistent and usable
                self.assertEqual(len(policy.act([0.0, 0.5])), 1)

    def test_progress_names_its_numbers_and_can_pause_at_a_resume_point(self):
        seen = []

        def pause(p):
            seen.append(p)
            return lfd.PROGRESS_PAUSE

        with lfd.Learner("bc", {"patience": 1000000, "hidden": "16", "steps": 10000000}) as learner:
            learner.add_demonstrations(self.demos)
            with self.assertRaises(lfd.LFDError) as ctx:
                learner.train(10000000, progress=pause)
            self.assertEqual(ctx.exception.status, lfd.E_CANCELLED)
            self.assertIn("paused at a resume point", ctx.exception.message)
            self.assertGreaterEqual(len(seen), 2, "a report, then the one at the pause")
            self.assertEqual(seen[-1].stage, "")
            self.assertEqual(seen[-1].loss_name, "loss")
            self.assertEqual(seen[-1].value_name, "best validation loss")
            # Paused at an epoch's end: the checkpoint trains on like the learner.
            with tempfile.TemporaryDirectory() as tmp:
                path = os.path.join(tmp, "paused.lfdc")
                learner.save_checkpoint(path)
                with lfd.Learner.load_checkpoint(path) as resumed:
                    learner.train(500)
                    resumed.train(500)
                    with learner.export_policy() as a, resumed.export_policy() as b:
                        self.assertEqual(a.save_memory(), b.save_memory())

    def test_exception_in_progress_propagates(self):
        class Stop(Exception):
            pass

        def progress(p):
            raise Stop()

        with lfd.Learner("bc", {"patience": 1000000}) as learner:
            learner.add_demonstrations(self.demos)
            with self.assertRaises(Stop):
                learner.train(10000000, progress=progress)

    def test_iterate_and_checkpoint(self):
        with lfd.Learner("bc") as learner, tempfile.TemporaryDirectory() as tmp:
            learner.add_demonstrations(self.demos)
            report = learner.iterate()
            self.assertIsInstance(report, lfd.TrainReport)
            self.assertGreaterEqual(report.iteration, 1)
            self.assertGreater(report.steps, 0)
            path = os.path.join(tmp, "c.lfdc")
            learner.save_checkpoint(path)
            with lfd.Learner.load_checkpoint(path) as resumed:
                with resumed.export_policy() as a, learner.export_policy() as b:
                    self.assertEqual(a.save_memory(), b.save_memory())
                resumed.train(200)

    def test_mismatched_demonstrations_raise_dimension(self):
        with lfd.Learner("bc") as learner, lfd.Dataset(5, 1) as other:
            other.begin_episode(0)
            other.add_step([0] * 5, [0], 0.0)
            other.end_episode([0] * 5, 0)
            learner.add_demonstrations(self.demos)
            with self.assertRaises(lfd.LFDError) as ctx:
                learner.add_demonstrations(other)
            self.assertEqual(ctx.exception.status_name, "LFD_E_DIMENSION")


class RecordTest(unittest.TestCase):
    def test_record_builtin_expert_at_two_levels(self):
        with lfd.Env("builtin:point_reach") as env:
            ds = lfd.record(env, episodes=5, seed=0, quality_level=0, noise=0.1)
            lfd.record(env, ds, episodes=5, seed=100, quality_level=1, noise=0.6)
            self.assertEqual([lv.level for lv in ds.levels()], [0, 1])
            self.assertEqual(ds.info().episodes, 10)
            seen = []
            lfd.record(env, ds, episodes=2, seed=200, quality_level=2, progress=seen.append)
            self.assertEqual(ds.levels()[-1].level, 2)
            for p in seen:
                self.assertEqual(p.phase, "record")
            ds.close()

    def test_discrete_mountain_car_clone(self):
        with lfd.Env("builtin:mountain_car") as env:
            self.assertTrue(env.discrete)
            ds = lfd.record(env, episodes=3, noise=0.1)
            self.assertTrue(ds.discrete)
            with lfd.Learner("bc") as learner:
                learner.add_demonstrations(ds)
                learner.train(100)
                with learner.export_policy() as policy:
                    self.assertEqual(policy.info().act_kind, lfd.ACT_ARGMAX)
                    act = policy.act(env.reset(0))
                    self.assertIn(float(act[0]), (0.0, 1.0, 2.0))
                    result = lfd.evaluate(policy, env, episodes=2)
                    self.assertEqual(result.episodes, 2)
            ds.close()

    def test_record_without_expert_raises_unsupported(self):
        with Reach1D().make_env() as env:
            with self.assertRaises(lfd.LFDError) as ctx:
                lfd.record(env, episodes=1)
            self.assertEqual(ctx.exception.status_name, "LFD_E_UNSUPPORTED")

    def test_random_prob_one_needs_no_expert_and_is_worse(self):
        with lfd.Env("builtin:point_reach?reward=dense") as env:
            good = lfd.record(env, episodes=10, seed=0)
            rand = lfd.record(env, episodes=10, seed=0, random_prob=1.0)
            self.assertLess(rand.levels()[0].mean_return, good.levels()[0].mean_return)
            good.close()
            rand.close()
        with Reach1D().make_env() as env:  # no expert: fine at random_prob=1
            ds = lfd.record(env, episodes=2, random_prob=1.0)
            self.assertEqual(ds.info().episodes, 2)
            ds.close()

    def test_record_a_policy_in_a_callback_env(self):
        env = Reach1D().make_env()
        demos = record_expert(env, episodes=10)
        with lfd.Learner("bc") as learner:
            learner.add_demonstrations(demos)
            learner.train(300)
            with learner.export_policy() as policy:
                ds = lfd.record(env, episodes=3, policy=policy, quality_level=1, noise=0.2)
                self.assertEqual(ds.info().episodes, 3)
                self.assertEqual(ds.levels()[0].level, 1)
                ds.close()
        demos.close()
        env.close()

    def test_callback_exception_during_record(self):
        calls = []

        def flaky_step(act):
            calls.append(act)
            raise ValueError("bad step")

        env = Reach1D().make_env(step=flaky_step)
        demos = record_expert(Reach1D().make_env(), episodes=5)
        with lfd.Learner("bc") as learner:
            learner.add_demonstrations(demos)
            learner.train(100)
            with learner.export_policy() as policy:
                with self.assertRaises(lfd.LFDError) as ctx:
                    lfd.evaluate(policy, env, episodes=1)
                self.assertEqual(ctx.exception.status_name, "LFD_E_CALLBACK")
                self.assertIsInstance(ctx.exception.__cause__, ValueError)
        env.close()


if __name__ == "__main__":
    unittest.main()
