"""Without numpy (LFD_NO_NUMPY=1 hides it) the binding takes and returns lists."""

import os
import subprocess
import sys
import unittest

from _common import HERE, REPO, scaled_timeout

SCRIPT = r"""
import sys
sys.path.insert(0, %(bindings)r)
sys.path.insert(0, %(tests)r)
import lfd
from reach1d import Reach1D, record_expert
assert not lfd.HAVE_NUMPY
env = Reach1D().make_env()
obs = env.reset(0)
assert isinstance(obs, list) and len(obs) == 2, obs
demos = record_expert(env, episodes=5)
o, a, r = demos.episode(0)
assert isinstance(o, list) and isinstance(o[0], list) and len(o[0]) == 2
assert isinstance(r, list)
learner = lfd.Learner("bc")
learner.add_demonstrations(demos)
learner.train(100)
policy = learner.export_policy()
act = policy.act((0.0, 0.5))
assert isinstance(act, list) and len(act) == 1
batch = policy.act_batch([[0.0, 0.5], [0.1, 0.2]])
assert isinstance(batch, list) and len(batch) == 2 and len(batch[1]) == 1
try:
    policy.act([1.0])
except lfd.LFDError as e:
    assert e.status_name == "LFD_E_DIMENSION", e
else:
    raise AssertionError("no LFDError")
print("ok")
"""


class NoNumpyTest(unittest.TestCase):
    def test_lists_in_and_out(self):
        env = dict(os.environ, LFD_NO_NUMPY="1")
        code = SCRIPT % {"bindings": os.path.join(REPO, "bindings", "python"), "tests": HERE}
        proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                              text=True, timeout=scaled_timeout(120))
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(proc.stdout.strip(), "ok")


if __name__ == "__main__":
    unittest.main()
