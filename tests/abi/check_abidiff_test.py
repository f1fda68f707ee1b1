#!/usr/bin/env python3
"""The verdict of check_abidiff.py on abidiff reports: members appended to a
versioned struct pass, anything else inside an existing layout fails."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_abidiff import only_appended_members  # noqa: E402

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "check_abidiff.py")
MAP = """LFD_1 { global: lfd_*; local: *; };
LFD_EXPERIMENTAL { global: lfd_trial; } LFD_1;
"""

HEAD = """  [C] 'function const lfd_api* lfd_get_api(uint32_t)' has some indirect sub-type changes:
    return type changed:
      in pointed to type 'const lfd_api':
        in unqualified underlying type 'typedef lfd_api':
          underlying type 'struct lfd_api' changed:
            type size changed from 4736 to 4800 (in bits)
"""


class VerdictTest(unittest.TestCase):
    def test_appended_member_passes(self):
        report = HEAD + """            1 data member insertion:
              'typedef lfd_status (lfd_dataset*)* dataset_new', at offset 4736 (in bits)
"""
        self.assertTrue(only_appended_members(report))

    def test_member_inserted_inside_the_old_layout_fails(self):
        report = HEAD + """            1 data member insertion:
              'typedef lfd_status (lfd_dataset*)* dataset_new', at offset 64 (in bits)
"""
        self.assertFalse(only_appended_members(report))

    def test_deleted_or_moved_member_fails(self):
        for tail in ("            1 data member deletion:\n              'uint32_t x', at offset 32 (in bits)\n",
                     "            1 data member change:\n              'uint32_t x' offset changed from 32 to 64 (in bits) (by +32 bits)\n"):
            self.assertFalse(only_appended_members(HEAD + tail), tail)

    def test_no_growth_is_not_an_appended_change(self):
        self.assertFalse(only_appended_members("  [C] 'function f' has some indirect sub-type changes:\n"
                                               "    parameter 1 of type 'int' changed to 'long'\n"))


class ExperimentalFenceTest(unittest.TestCase):
    """Two tiny libraries with lfd's version script: dropping a call under
    LFD_EXPERIMENTAL passes, dropping a frozen (LFD_1) call fails."""

    def build(self, d, name, body):
        cc = shutil.which("cc")
        self.assertIsNotNone(cc, "no C compiler (cc) to build the test libraries")
        with open(os.path.join(d, "map"), "w") as f:
            f.write(MAP)
        src = os.path.join(d, name + ".c")
        with open(src, "w") as f:
            f.write(body)
        lib = os.path.join(d, "lib%s.so" % name)
        subprocess.run([cc, "-g", "-shared", "-fPIC", src, "-Wl,--version-script=" +
                        os.path.join(d, "map"), "-Wl,--undefined-version", "-o", lib],
                       check=True, stderr=subprocess.DEVNULL)
        return lib

    def verdict(self, old, new):
        abidiff = shutil.which("abidiff")
        self.assertIsNotNone(abidiff, "abidiff not found: apt-get install abigail-tools")
        return subprocess.run([sys.executable, SCRIPT, "--baseline", old, "--lib", new,
                               "--abidiff", abidiff], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)

    def test_experimental_call_may_go(self):
        with tempfile.TemporaryDirectory() as d:
            old = self.build(d, "old", "int lfd_keep(int x) { return x; }\n"
                             "int lfd_trial(int x) { return x + 1; }\n")
            new = self.build(d, "new", "int lfd_keep(int x) { return x; }\n")
            r = self.verdict(old, new)
            self.assertEqual(r.returncode, 0, r.stdout)

    def test_frozen_call_may_not_go(self):
        with tempfile.TemporaryDirectory() as d:
            old = self.build(d, "old", "int lfd_keep(int x) { return x; }\n"
                             "int lfd_trial(int x) { return x + 1; }\n")
            new = self.build(d, "new", "int lfd_trial(int x) { return x + 1; }\n")
            r = self.verdict(old, new)
            self.assertNotEqual(r.returncode, 0, r.stdout)
            self.assertIn("function(s) removed", r.stdout)


if __name__ == "__main__":
    unittest.main()
