#!/usr/bin/env python3
"""The verdict of check_abidiff.py on abidiff reports: members appended to a
versioned struct pass, anything else inside an existing layout fails."""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_abidiff import only_appended_members  # noqa: E402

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


if __name__ == "__main__":
    unittest.main()
