"""A VINS snapshot acts through the policy calls alone, in a process that never creates a
learner (the shooting procedure is registered when a policy is loaded)."""

import os
import subprocess
import sys
import tempfile
import unittest

from _common import HERE, lfd, scaled_timeout

CONFIG = {"value_hidden": "16", "model_hidden": "32,32", "steps": "200", "bc_steps": "200",
          "k": "8", "seed": "3"}

LOAD_AND_ACT = """
import sys
sys.path.insert(0, sys.argv[1])
from _common import lfd
with lfd.Policy.load(sys.argv[2]) as p:
    print(" ".join("%.9g" % float(x) for x in p.act([float(v) for v in sys.argv[3:]])))
"""


class VinsPolicyTest(unittest.TestCase):
    def test_saved_vins_policy_acts_in_a_fresh_process_as_in_this_one(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "vins.lfdp")
            with lfd.Env("builtin:point_reach") as env:
                demos = lfd.record(env, episodes=5, seed=0, noise=0.2)
                obs = [float(v) for v in env.reset(11)]
            with lfd.Learner("vins", CONFIG) as learner:
                learner.add_demonstrations(demos)
                learner.train(0)
                with learner.export_policy() as policy:
                    policy.save(path)
                    here = " ".join("%.9g" % float(x) for x in policy.act(obs))
            demos.close()
            proc = subprocess.run([sys.executable, "-c", LOAD_AND_ACT, HERE, path] +
                                  ["%.9g" % v for v in obs],
                                  capture_output=True, text=True, timeout=scaled_timeout(120),
                                  env=dict(os.environ))
            self.assertEqual(proc.returncode, 0, proc.stderr)
            self.assertEqual(proc.stdout.strip(), here)


if __name__ == "__main__":
    unittest.main()
