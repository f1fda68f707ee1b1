"""The `lfd` command-line tool, run as a subprocess."""

import json
import os
import pty
import subprocess
import unittest

from _common import CLI, SANITIZED, CliTestCase, run_cli as run, scaled_timeout

ENV = "builtin:point_reach"




@unittest.skipIf(CLI is None or not os.path.exists(CLI), "lfd executable not built")
class CliTest(CliTestCase):
    def test_help_and_version(self):
        proc = run("--help")
        self.assertOk(proc)
        for command in ("quickstart", "demos", "train", "eval", "info", "envs", "version"):
            self.assertIn(command, proc.stdout)
        for command in (["quickstart"], ["demos"], ["demos", "record"], ["train"], ["eval"],
                        ["info"], ["envs"], ["version"]):
            sub = run(*command, "--help")
            self.assertOk(sub)
            self.assertIn("Usage", sub.stdout)
        proc = run("version")
        self.assertOk(proc)
        self.assertRegex(proc.stdout, r"^lfd 1\.\d+\.\d+ \(liblfd 1\.\d+\.\d+, ABI \d+\)")

    def test_bad_command_lines_exit_2(self):
        for args in ([], ["frobnicate"], ["train", "--bogus"], ["eval", "--episodes", "x"],
                     ["demos"], ["demos", "record", "--env", ENV],
                     ["demos", "record", "--env", ENV, "--level", "-5", "-o", "x.lfdd"],
                     ["train", "--demos", "missing.lfdd", "-o", "p.lfdp"],
                     ["info"]):
            proc = run(*args, cwd=self.dir)
            self.assertEqual(proc.returncode, 2, "%s: %s" % (args, proc.stderr))
            self.assertTrue(proc.stderr.startswith("lfd: error:"), proc.stderr)
            self.assertEqual(proc.stdout, "")

    def test_meaningless_numbers_are_usage_errors_with_readable_ranges(self):
        for args, needle in ((["train", "--algo", "bc", "--steps", "-5", "-o", "p.lfdp"],
                              "'-5' is not a whole number >= 0"),
                             (["eval", "--policy", "p", "--env", ENV, "--episodes", "0"],
                              "'0' is not a whole number >= 1"),
                             (["demos", "record", "--env", ENV, "--noise", "-1", "-o", "x.lfdd"],
                              "'-1' is not a number >= 0")):
            proc = run(*args, cwd=self.dir)
            self.assertEqual(proc.returncode, 2, "%s: %s" % (args, proc.stderr))
            self.assertIn(needle, proc.stderr)
            self.assertLess(len(proc.stderr.splitlines()[0]), 120, proc.stderr)

    def test_steps_is_the_whole_budget_over_the_learners_default(self):
        # ppo's own `steps` (1,000,000) ends its learning-rate decay; --steps replaces it.
        policy = self.path("ppo.lfdp")
        self.assertOk(run("train", "--algo", "ppo", "--env", ENV, "--steps", "2048",
                          "--config", "steps_per_rollout=512", "-o", policy))
        meta = json.loads(run("info", "--json", policy).stdout)["metadata"]
        self.assertIn(";steps=2048;", ";" + meta["config"] + ";")
        self.assertEqual(meta["train_steps"], "2048")
        bad = run("train", "--algo", "ppo", "--env", ENV, "--steps", "2048", "--config",
                  "steps=4096", "-o", self.path("x.lfdp"))
        self.assertEqual(bad.returncode, 2, bad.stderr)
        self.assertIn("disagree", bad.stderr)

    def test_quickstart_prints_the_table(self):
        # Under the sanitizers (about 30x slower) the same code path runs on a small budget
        # and the table's shape is checked; the outcome of the default run is the release
        # build's to check.
        small = ["--episodes", "2", "--eval-episodes", "3", "--steps", "100"] if SANITIZED else []
        proc = run("quickstart", *small, timeout=60)
        self.assertOk(proc)
        for row in ("demonstrator level 0", "demonstrator level 1", "demonstrator level 2",
                    "learned: bc", "level 0 only", "learned: w-bc", "learned: sprinql"):
            self.assertIn(row, proc.stdout)
        if not SANITIZED:
            # SPRINQL reaches the flag from these demonstrations; BC on all of them does not.
            line = {key: next(l for l in proc.stdout.splitlines() if key in l)
                    for key in ("learned: sprinql", "all levels alike")}
            self.assertIn("100.0%", line["learned: sprinql"])
            self.assertIn(" 0.0%", line["all levels alike"])
        self.assertIn("success", proc.stdout)
        self.assertIn("\u00b1", proc.stdout)
        self.assertIn("Saved nothing", proc.stdout)
        self.assertEqual(proc.stderr, "")  # no progress line in a pipe

    def test_quickstart_out_dir(self):
        out = self.path("qs")
        proc = run("quickstart", "--episodes", "2", "--eval-episodes", "5", "--steps", "200",
                   "--out", out)
        self.assertOk(proc)
        self.assertTrue(os.path.exists(os.path.join(out, "demos.lfdd")))
        self.assertTrue(os.path.exists(os.path.join(out, "policy.lfdp")))
        again = run("quickstart", "--episodes", "2", "--eval-episodes", "5", "--steps", "200",
                    "--out", out)
        self.assertEqual(again.returncode, 1)
        self.assertIn("--force", again.stderr)

    def test_record_info_train_eval_round_trip(self):
        good, bad = self.path("good.lfdd"), self.path("bad.lfdd")
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "20", "--noise", "0.1",
                          "--level", "0", "--seed", "1", "-o", good))
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "10", "--noise", "0.6",
                          "--level", "1", "--seed", "500", "-o", bad))
        refused = run("demos", "record", "--env", ENV, "--episodes", "2", "-o", good)
        self.assertEqual(refused.returncode, 1)
        self.assertIn("LFD_E_IO", refused.stderr)
        self.assertIn("--force", refused.stderr)

        info = run("info", good)
        self.assertOk(info)
        self.assertIn("lfd dataset", info.stdout)
        self.assertIn("20 (", info.stdout)
        summary = json.loads(run("info", "--json", good).stdout)
        self.assertEqual(summary["kind"], "dataset")
        self.assertEqual(summary["episodes"], 20)
        self.assertEqual([lv["level"] for lv in summary["levels"]], [0])
        self.assertEqual(summary["metadata"].get("task"), ENV)

        policy, ckpt = self.path("bc.lfdp"), self.path("bc.lfdc")
        train = run("train", "--algo", "bc", "--demos", good, "--demos", bad, "--steps", "1000",
                    "--env", ENV, "--eval-episodes", "5", "-o", policy, "--checkpoint", ckpt)
        self.assertOk(train)
        self.assertIn("30 episodes", train.stdout)
        self.assertTrue(os.path.exists(policy) and os.path.exists(ckpt))

        self.assertEqual(json.loads(run("info", "--json", ckpt).stdout)["kind"], "checkpoint")
        resumed = run("train", "--resume", ckpt, "--steps", "50", "-o", self.path("more.lfdp"))
        self.assertOk(resumed)
        self.assertIn("resumed bc", resumed.stdout)

        pinfo = json.loads(run("info", "--json", policy).stdout)
        self.assertEqual(pinfo["kind"], "policy")
        self.assertEqual(pinfo["algorithm"], "bc")
        self.assertGreater(pinfo["num_parameters"], 0)
        self.assertIn("lfd policy", run("info", policy).stdout)

        ev = run("eval", "--policy", policy, "--env", ENV, "--episodes", "10", "--seed", "7")
        self.assertOk(ev)
        for word in ("return", "success", "length", "\u00b1"):
            self.assertIn(word, ev.stdout)
        result = json.loads(run("eval", "--policy", policy, "--env", ENV, "--episodes", "10",
                                "--seed", "7", "--json").stdout)
        self.assertEqual(result["episodes"], 10)
        self.assertGreaterEqual(result["success_rate"], 0.0)
        self.assertLessEqual(result["success_rate"], 1.0)

    def test_demos_boost_with_a_trained_policy(self):
        demos, policy, out = self.path("noisy.lfdd"), self.path("bc.lfdp"), self.path("b.lfdd")
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "10", "--noise", "1.0",
                          "-o", demos))
        self.assertOk(run("train", "--algo", "bc", "--demos", demos, "--steps", "500",
                          "--eval-episodes", "0", "-o", policy))
        boosted = run("demos", "boost", demos, "--policy", policy, "--env", ENV, "--by",
                      "return", "--scope", "global", "--episodes", "5", "-o", out)
        self.assertOk(boosted)
        self.assertIn("5 rollouts", boosted.stdout)
        self.assertEqual(json.loads(run("info", "--json", out).stdout)["episodes"], 10)
        bad = run("demos", "boost", demos, "--policy", policy, "--env", ENV, "--by", "shortest",
                  "-o", out, "--force")
        self.assertEqual(bad.returncode, 2)
        self.assertIn("--by", bad.stderr)

    def test_corrupt_file_is_format_error(self):
        junk = self.path("junk.lfdd")
        with open(junk, "wb") as f:
            f.write(os.urandom(300))
        proc = run("info", junk)
        self.assertEqual(proc.returncode, 1)
        self.assertTrue(proc.stderr.startswith("lfd: error: LFD_E_FORMAT: "), proc.stderr)
        # A real file cut in half is refused too, whichever kind it is.
        demos = self.path("d.lfdd")
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "3", "-o", demos))
        with open(demos, "rb") as f:
            data = f.read()
        with open(demos, "wb") as f:
            f.write(data[: len(data) // 2])
        proc = run("info", demos)
        self.assertEqual(proc.returncode, 1)
        self.assertIn("LFD_E_FORMAT", proc.stderr)

    def test_missing_file_and_unknown_env_exit_1(self):
        proc = run("info", self.path("nope.lfdd"))
        self.assertEqual(proc.returncode, 1)
        self.assertIn("LFD_E_IO", proc.stderr)
        proc = run("demos", "record", "--env", "builtin:no_such_task", "-o", self.path("x.lfdd"))
        self.assertEqual(proc.returncode, 1)
        self.assertIn("LFD_E_NOT_FOUND", proc.stderr)
        self.assertFalse(os.path.exists(self.path("x.lfdd")))

    def test_bad_config_key_is_config_error(self):
        demos = self.path("d.lfdd")
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "3", "-o", demos))
        proc = run("train", "--demos", demos, "--config", "no_such_key=1", "-o",
                   self.path("p.lfdp"))
        self.assertEqual(proc.returncode, 1)
        self.assertIn("LFD_E_CONFIG", proc.stderr)
        self.assertEqual(run("train", "--demos", demos, "--config", "novalue", "-o",
                             self.path("p.lfdp")).returncode, 2)

    def test_envs_lists_point_reach(self):
        proc = run("envs")
        self.assertOk(proc)
        self.assertIn("builtin:point_reach", proc.stdout)
        width = max(len(line) for line in proc.stdout.splitlines())
        self.assertLessEqual(width, 100, proc.stdout)
        rows = {line.split()[0]: line.split() for line in proc.stdout.splitlines()[1:]}
        self.assertEqual(rows["mujoco:hopper"][-1], "snapshot")  # experts/mujoco_hopper.lfdp
        self.assertEqual(rows["builtin:point_reach"][-1], "scripted")
        long_form = run("envs", "-v")
        self.assertOk(long_form)
        self.assertIn("reward=sparse|dense", long_form.stdout)
        self.assertIn("options (key=default):", long_form.stdout)
        listed = json.loads(run("envs", "--json").stdout)
        by_spec = {e["spec"]: e for e in listed}
        self.assertEqual(set(by_spec), set(rows))
        hopper = by_spec["mujoco:hopper"]
        self.assertEqual((hopper["obs_dim"], hopper["action"]["kind"], hopper["action"]["dim"]),
                         (11, "box", 3))
        self.assertEqual(hopper["expert"], "snapshot")
        self.assertTrue(hopper["expert_file"].endswith("mujoco_hopper.lfdp"))
        car = by_spec["builtin:mountain_car"]
        self.assertEqual((car["action"]["kind"], car["action"]["n"]), ("discrete", 3))
        self.assertIn("goal", [f["name"] for f in by_spec["builtin:point_reach"]["fields"]])

    def test_progress_only_on_a_terminal(self):
        demos = self.path("d.lfdd")
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "10", "-o", demos))
        # Long enough for lfd to report progress (about every 100 ms).
        args = ["train", "--demos", demos, "--steps", "300", "--config", "patience=1000000",
                "-o", self.path("p.lfdp")]
        piped = run(*args)
        self.assertOk(piped)
        self.assertEqual(piped.stderr, "")
        master, slave = pty.openpty()
        try:
            proc = subprocess.run([CLI] + args + ["--force"], stdout=subprocess.PIPE,
                                  stderr=slave, timeout=scaled_timeout(60))
        finally:
            os.close(slave)
        err = b""
        while True:
            try:
                chunk = os.read(master, 65536)
            except OSError:  # EIO once the terminal's other end is closed
                break
            if not chunk:
                break
            err += chunk
        os.close(master)
        self.assertEqual(proc.returncode, 0)
        self.assertIn(b"train bc", err)
        self.assertIn(b"/300 steps", err)
        self.assertIn(b"elapsed", err)
        self.assertIn(b"\r", err)


if __name__ == "__main__":
    unittest.main()
