"""Versions, errors, Config and handle life cycle."""

import gc
import unittest

from _common import lfd


class VersionTest(unittest.TestCase):
    def test_version_matches_binding(self):
        self.assertEqual(lfd.version() // 1000000, 1)
        self.assertRegex(lfd.version_string(), r"^1\.\d+\.\d+$")
        self.assertGreaterEqual(lfd.abi_version(), 1)

    def test_binding_reports_the_header_and_library_versions(self):
        import os
        import re
        header = open(os.path.join(os.path.dirname(__file__), "..", "..", "include", "lfd",
                                   "lfd.h")).read()
        want = ".".join(re.search(r"#define LFD_VERSION_%s (\d+)" % k, header).group(1)
                        for k in ("MAJOR", "MINOR", "PATCH"))
        self.assertEqual(lfd.__version__, want)
        # The library built from this tree is the one loaded here.
        self.assertEqual(lfd.version_string(), want)
        abi = int(re.search(r"#define LFD_ABI_VERSION (\d+)", header).group(1))
        self.assertEqual(lfd.abi_version(), abi)
        self.assertTrue(lfd.library_path())

    def test_status_names(self):
        self.assertEqual(lfd.status_name(lfd.E_FORMAT), "LFD_E_FORMAT")
        self.assertEqual(lfd.status_name(lfd.OK), "LFD_OK")
        self.assertEqual(lfd.status_name(9999), "LFD_E_UNKNOWN")


class ConfigTest(unittest.TestCase):
    def test_set_get_parse(self):
        with lfd.Config({"epochs": 3}, lr=0.5, layer_norm=True) as cfg:
            self.assertEqual(cfg.get("epochs"), "3")
            self.assertEqual(cfg["lr"], "0.5")
            self.assertEqual(cfg["layer_norm"], "true")
            cfg.parse("a=1;b=two")
            self.assertEqual(cfg["b"], "two")
            cfg["a"] = "x" * 1000  # longer than the first read buffer
            self.assertEqual(cfg["a"], "x" * 1000)
            self.assertIsNone(cfg.get("missing"))
            self.assertEqual(cfg.get("missing", "d"), "d")
            with self.assertRaises(KeyError):
                cfg["missing"]

    def test_from_string(self):
        with lfd.Config("k=v;k2=v2") as cfg:
            self.assertEqual(cfg["k2"], "v2")

    def test_bad_key_raises(self):
        with lfd.Config() as cfg:
            with self.assertRaises(lfd.LFDError) as ctx:
                cfg.set("Bad Key!", "1")
            self.assertEqual(ctx.exception.status, lfd.E_INVALID_ARGUMENT)
            self.assertEqual(ctx.exception.status_name, "LFD_E_INVALID_ARGUMENT")
            self.assertTrue(ctx.exception.message)
            self.assertIn("LFD_E_INVALID_ARGUMENT", str(ctx.exception))

    def test_bad_parse_changes_nothing(self):
        with lfd.Config(a="1") as cfg:
            with self.assertRaises(lfd.LFDError):
                cfg.parse("a=2;novalue")
            self.assertEqual(cfg["a"], "1")


class LogTest(unittest.TestCase):
    def test_set_and_remove_log_callback(self):
        lines = []
        lfd.set_log_callback(lambda level, message: lines.append((level, message)),
                             lfd.LOG_DEBUG)
        with lfd.Config(a=1):
            pass
        for level, message in lines:
            self.assertIn(level, range(4))
            self.assertIsInstance(message, str)
        lfd.set_log_callback(None)
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.set_log_callback(print, 7)
        self.assertEqual(ctx.exception.status_name, "LFD_E_INVALID_ARGUMENT")


class HandleTest(unittest.TestCase):
    def test_closed_handle_raises_invalid_handle(self):
        cfg = lfd.Config()
        cfg.close()
        cfg.close()  # a second close is a no-op
        self.assertTrue(cfg.closed)
        with self.assertRaises(lfd.LFDError) as ctx:
            cfg.set("a", "1")
        self.assertEqual(ctx.exception.status_name, "LFD_E_INVALID_HANDLE")

    def test_garbage_collection_destroys(self):
        for _ in range(100):
            lfd.Config(a=1)
        gc.collect()

    def test_context_manager_closes(self):
        with lfd.Dataset(3, 1) as ds:
            pass
        self.assertTrue(ds.closed)
        with self.assertRaises(lfd.LFDError) as ctx:
            ds.info()
        self.assertEqual(ctx.exception.status, lfd.E_INVALID_HANDLE)


if __name__ == "__main__":
    unittest.main()
