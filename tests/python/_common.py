"""Shared set-up of the Python tests: finds the package and the binaries.

Environment (set by tests/python/CMakeLists.txt under ctest):
  LFD_LIBRARY  path of liblfd.so.1 (else the binding's own search)
  LFD_CLI      path of the lfd executable (else the newest build/*/bin/lfd)
  LFD_TEST_TIMEOUT_SCALE  multiplies every subprocess timeout (the asan preset sets it:
               a sanitized build runs several times slower)
  LFD_TEST_SANITIZED  1 in a sanitized build (smaller budgets where a test says so)
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "bindings", "python"))

import lfd  # noqa: E402

def _find_cli():
    if os.environ.get("LFD_CLI"):
        return os.environ["LFD_CLI"]
    import glob
    built = glob.glob(os.path.join(REPO, "build", "*", "bin", "lfd"))
    built.sort(key=os.path.getmtime, reverse=True)
    return built[0] if built else None


CLI = _find_cli()


import subprocess  # noqa: E402
import tempfile  # noqa: E402
import unittest  # noqa: E402


# A sanitized build (the asan preset): slow, so some tests use smaller budgets.
SANITIZED = os.environ.get("LFD_TEST_SANITIZED") == "1"


def scaled_timeout(seconds):
    """A subprocess timeout in seconds, scaled for slow (sanitized) builds."""
    return seconds * float(os.environ.get("LFD_TEST_TIMEOUT_SCALE", "1"))


def run_cli(*args, cwd=None, env=None, timeout=120):
    """Runs the lfd executable; returns the CompletedProcess (text output)."""
    return subprocess.run([CLI] + list(args), cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=scaled_timeout(timeout))


class CliTestCase(unittest.TestCase):
    """A test case with a temporary folder and an exit-status assertion."""

    def setUp(self):
        # A missing tool fails the test (it is a dependency, not an option).
        self.assertTrue(CLI is not None and os.path.exists(CLI),
                        "the lfd executable is not built (build the release preset, or set "
                        "LFD_CLI)")
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.dir = self.tmp.name

    def path(self, name):
        return os.path.join(self.dir, name)

    def assertOk(self, proc):
        self.assertEqual(proc.returncode, 0,
                         "stdout:\n%s\nstderr:\n%s" % (proc.stdout, proc.stderr))
