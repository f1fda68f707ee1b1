"""The `lfd` command-line tool, run as a subprocess."""

import csv
import json
import os
import pty
import shlex
import signal
import subprocess
import time
import unittest

from _common import CLI, SANITIZED, CliTestCase, run_cli as run, scaled_timeout

ENV = "builtin:point_reach"


def configs(*items):
    """--config K=V for each item (the flag takes one pair)."""
    return [arg for item in items for arg in ("--config", item)]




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

    def test_ctrl_c_saves_a_checkpoint_that_resumes_bit_for_bit(self):
        args = ["train", "--algo", "ppo", "--env", ENV, "--steps", "16384", "--eval-episodes",
                "0"] + configs("steps_per_rollout=512", "num_envs=2", "hidden=128,128", "seed=3")
        straight = self.path("straight.lfdp")
        self.assertOk(run(*args, "-o", straight))
        # --checkpoint-every's first save is the sign that training runs: then Ctrl-C.
        policy, ckpt = self.path("p.lfdp"), self.path("p.lfdc")
        proc = subprocess.Popen([CLI] + args + ["-o", policy, "--checkpoint", ckpt,
                                                "--checkpoint-every", "1024"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        first = proc.stdout.readline()
        self.assertIn("saved checkpoint", first)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=scaled_timeout(120))
        out = first + out
        self.assertEqual(proc.returncode, 130, out + err)
        self.assertIn("interrupted after", out)
        self.assertIn("stopping at the next resume point", err)
        self.assertTrue(os.path.exists(policy) and os.path.exists(ckpt))
        hint = [line for line in out.splitlines() if line.startswith("resume with: lfd ")]
        self.assertEqual(len(hint), 1, out)
        # The printed command, run as printed, ends where the whole run ended.
        resumed = run(*shlex.split(hint[0][len("resume with: lfd "):]))
        self.assertOk(resumed)
        with open(policy, "rb") as a, open(straight, "rb") as b:
            self.assertEqual(a.read(), b.read(), "the resumed run's policy differs")

    def test_checkpoint_every_needs_a_checkpoint_and_eval_ctrl_c_exits_130(self):
        bad = run("train", "--algo", "ppo", "--env", ENV, "--checkpoint-every", "100",
                  "-o", self.path("x.lfdp"))
        self.assertEqual(bad.returncode, 2, bad.stderr)
        self.assertIn("--checkpoint-every needs --checkpoint", bad.stderr)
        demos, policy = self.path("d.lfdd"), self.path("p.lfdp")
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "5", "-o", demos))
        self.assertOk(run("train", "--demos", demos, "--steps", "50", "-o", policy))
        proc = subprocess.Popen([CLI, "eval", "--policy", policy, "--env", ENV, "--episodes",
                                 "100000000"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
        time.sleep(1.0)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=scaled_timeout(60))
        self.assertEqual(proc.returncode, 130, err)
        self.assertIn("interrupted", err)

    def test_bc_and_vins_write_learning_curves(self):
        demos = self.path("d.lfdd")
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "20", "--noise", "0.2",
                          "-o", demos))
        bc_curve, vins_curve = self.path("bc.csv"), self.path("vins.csv")
        self.assertOk(run("train", "--algo", "bc", "--demos", demos, "--env", ENV, "--steps",
                          "400", "--eval-episodes", "0", "-o", self.path("bc.lfdp"),
                          *configs("batch_size=32", "hidden=16", "curve_file=" + bc_curve,
                                   "eval_every=100", "eval_episodes=3")))
        with open(bc_curve) as f:
            rows = list(csv.DictReader(f))
        self.assertIn("best_validation_loss", rows[0])
        steps = [int(r["steps"]) for r in rows]
        self.assertEqual(steps, sorted(steps))
        self.assertEqual(steps[-1], 400)
        self.assertTrue(all(r["train_loss"] != "" for r in rows))
        self.assertTrue(any(r["eval_return"] != "" for r in rows), "evaluations every 100 steps")
        self.assertOk(run("train", "--algo", "vins", "--demos", demos, "--env", ENV, "--steps",
                          "2000", "--eval-episodes", "0", "-o", self.path("vins.lfdp"),
                          *configs("bc_steps=200", "bc_hidden=16", "value_hidden=16",
                                   "model_hidden=16", "k=8", "batch_size=32",
                                   "curve_file=" + vins_curve, "eval_every=500",
                                   "eval_episodes=2")))
        with open(vins_curve) as f:
            rows = list(csv.DictReader(f))
        stages = [r["stage"] for r in rows]
        self.assertIn("1", stages)
        self.assertEqual(stages[-1], "2")
        self.assertEqual(stages, sorted(stages), "stage 1 (bc) rows, then stage 2")
        self.assertTrue(all(r["model_loss"] != "" for r in rows if r["stage"] == "2"))
        self.assertEqual(int(rows[-1]["steps"]), 2200)

    def test_info_shows_layer_widths_and_training_data(self):
        demos, policy = self.path("d.lfdd"), self.path("p.lfdp")
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "6", "--level", "1",
                          "-o", demos))
        self.assertOk(run("train", "--demos", demos, "--steps", "20", "--config", "hidden=24,8",
                          "-o", policy))
        info = json.loads(run("info", "--json", policy).stdout)
        net = info["networks"][0]
        self.assertEqual(net["name"], "pi")
        self.assertEqual(net["widths"][1:], [24, 8, 2])
        self.assertEqual(net["activations"], ["relu", "relu", "identity"])
        self.assertEqual(sum(n["parameters"] for n in info["networks"]), info["num_parameters"])
        self.assertIn("6 episodes", info["metadata"]["train_data"])
        self.assertIn("1: 6", info["metadata"]["train_data"])
        text = run("info", policy).stdout
        self.assertIn("-> 24 -> 8 -> 2", text)
        self.assertIn("trained on   6 episodes", text)


if __name__ == "__main__":
    unittest.main()
