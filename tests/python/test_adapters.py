"""Adapter tasks (mujoco:, bullet:) through the Python binding: the loader finds
liblfd_mujoco.so / liblfd_bullet.so beside liblfd, and bad actions are refused
before they reach the simulator."""

import math
import unittest

from _common import lfd


def available(prefix):
    return any(name.startswith(prefix + ":") for name in lfd.envs())


class AdapterEnvTest(unittest.TestCase):
    def check_task(self, spec, obs_dim, act_dim):
        with lfd.Env(spec) as env:
            self.assertEqual((env.obs_dim, env.act_dim), (obs_dim, act_dim))
            obs = env.reset(3)
            self.assertEqual([float(v) for v in env.reset(3)], [float(v) for v in obs])
            with self.assertRaises(lfd.LFDError) as cm:
                env.step([0.0] * (act_dim + 1))
            self.assertEqual(cm.exception.status, lfd.E_DIMENSION)
            with self.assertRaises(lfd.LFDError) as cm:
                env.step([math.nan] * act_dim)
            self.assertEqual(cm.exception.status, lfd.E_NUMERIC)
            # The refused actions changed nothing: a good step still works.
            next_obs, reward, flags = env.step([0.0] * act_dim)
            self.assertEqual(len(next_obs), obs_dim)
            self.assertTrue(math.isfinite(reward))

    def test_mujoco_tasks(self):
        self.assertTrue(available("mujoco"), "liblfd_mujoco is not built: the adapters are required")
        self.check_task("mujoco:hopper", 11, 3)
        self.check_task("mujoco:push", 31, 4)
        self.assertIn("sparse_progress", lfd.describe("mujoco:hopper"))

    def test_bullet_tasks(self):
        self.assertTrue(available("bullet"), "liblfd_bullet is not built: the adapters are required")
        self.check_task("bullet:cartpole", 4, 1)
        self.check_task("bullet:push", 17, 2)

    def test_vec_env_of_an_adapter_task(self):
        self.assertTrue(available("mujoco"), "liblfd_mujoco is not built: the adapters are required")
        def run(threads):
            with lfd.VecEnv("mujoco:hopper", 2, threads) as venv:
                rows = [list(map(float, r)) for r in venv.reset(11)]
                for _ in range(30):
                    obs, _, _, _ = venv.step([[0.3, -0.2, 0.1]] * 2)
                    rows += [list(map(float, r)) for r in obs]
                return rows
        self.assertEqual(run(1), run(2))


if __name__ == "__main__":
    unittest.main()
