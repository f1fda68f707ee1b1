"""The ctypes structs of the binding match lfd.h field for field.

Compiles a tiny C program against include/lfd/lfd.h that prints sizeof and
every offsetof, and compares with ctypes. Skipped without a C compiler.
"""

import ctypes
import os
import shutil
import subprocess
import tempfile
import unittest

from _common import REPO, lfd

N = lfd._native

STRUCTS = {
    "struct lfd_dataset_info": N.DatasetInfoStruct,
    "lfd_level_info": N.LevelInfoStruct,
    "lfd_episode_info": N.EpisodeInfoStruct,
    "struct lfd_env_info": N.EnvInfoStruct,
    "lfd_env_callbacks": N.EnvCallbacksStruct,
    "lfd_progress": N.ProgressStruct,
    "lfd_record_options": N.RecordOptionsStruct,
    "lfd_train_report": N.TrainReportStruct,
    "struct lfd_policy_info": N.PolicyInfoStruct,
    "lfd_eval_result": N.EvalResultStruct,
}


def c_program():
    lines = ["#include <stddef.h>", "#include <stdio.h>", '#include "lfd/lfd.h"',
             "int main(void) {"]
    for cname, cls in STRUCTS.items():
        lines.append('  printf("%s size %%zu\\n", sizeof(%s));' % (cname, cname))
        for field, _ in cls._fields_:
            lines.append('  printf("%s %s %%zu\\n", offsetof(%s, %s));' %
                         (cname, field, cname, field))
    lines.append("  return 0;\n}")
    return "\n".join(lines) + "\n"


class LayoutTest(unittest.TestCase):
    def test_structs_match_header(self):
        cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
        if cc is None:
            self.skipTest("no C compiler")
        with tempfile.TemporaryDirectory() as tmp:
            src = os.path.join(tmp, "layout.c")
            exe = os.path.join(tmp, "layout")
            with open(src, "w") as f:
                f.write(c_program())
            subprocess.run([cc, "-std=c99", "-I", os.path.join(REPO, "include"), src, "-o", exe],
                           check=True)
            out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout
        expected = {}
        for line in out.splitlines():
            key, value = line.rsplit(" ", 1)
            expected[key] = int(value)
        for cname, cls in STRUCTS.items():
            self.assertEqual(expected["%s size" % cname], ctypes.sizeof(cls), cname)
            for field, _ in cls._fields_:
                self.assertEqual(expected["%s %s" % (cname, field)],
                                 getattr(cls, field).offset, "%s.%s" % (cname, field))

    def test_init_sets_struct_size(self):
        for cls in STRUCTS.values():
            if issubclass(cls, N._Sized):
                self.assertEqual(cls().struct_size, ctypes.sizeof(cls))

    def test_every_header_function_has_a_prototype(self):
        with open(os.path.join(REPO, "include", "lfd", "lfd.h")) as f:
            header = f.read()
        import re
        declared = set(re.findall(r"LFD_API[^;]*?\b(lfd_[a-z0-9_]+)\s*\(", header))
        declared.discard("lfd_get_api")  # the dlopen entry point; ctypes links by name
        self.assertEqual(declared - set(N.PROTOTYPES), set())
        self.assertEqual(set(N.PROTOTYPES) - declared, set())


if __name__ == "__main__":
    unittest.main()
