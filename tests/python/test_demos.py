"""`lfd demos generate` and `lfd demos stats` (docs/demos.md), run as subprocesses.

The main test generates a graded set (level 0 best) for every task `lfd envs` lists and checks
that the levels are ordered by return. Locomotion tasks have no scripted expert: their
committed PPO snapshot experts/<prefix>_<task>.lfdp must exist (a missing one fails the test).
Every task runs at its full horizon with few episodes (10 per level, 4 for locomotion): the whole
module takes about 15 s in Release on the 2-core machine, so it needs no ASan special case.
"""

import json
import math
import os
import shutil
import sys
import unittest

from _common import CLI, REPO, lfd, CliTestCase, run_cli as run

# Scripted-expert tasks are cheap (milliseconds an episode); locomotion episodes are long.
EPISODES = 10
LOCOMOTION_EPISODES = 4
DEFAULT_LEVELS = ["expert", "expert+noise=0.5", "random"]

# Per-task deviations from DEFAULT_LEVELS (a noise that clearly hurts that task's expert),
# documented in docs/demos.md. "options" would be appended to the spec ("?...").
TASK_SETTINGS = {
    "builtin:mountain_car": {"levels": ["expert", "expert+noise=0.3", "random"]},
    "builtin:point_reach": {"levels": ["expert", "expert+noise=1", "random"]},
    "builtin:pendulum": {"levels": ["expert", "expert+noise=1", "random"]},
    "bullet:cartpole": {"levels": ["expert", "expert+noise=1", "random"]},
    "mujoco:push": {"levels": ["expert", "expert+noise=0.3", "random"]},
    "mujoco:pick_and_place": {"levels": ["expert", "expert+eps=0.3", "random"]},
}




def experts_dir():
    return os.environ.get("LFD_EXPERTS_DIR") or os.path.join(REPO, "experts")


def expert_file(task):
    return task.split("?")[0].replace(":", "_").replace("/", "_") + ".lfdp"


def listed_tasks():
    """(spec, has scripted expert) of every task `lfd envs` lists."""
    proc = run("envs", "--json")
    assert proc.returncode == 0, proc.stderr
    tasks = [(t["spec"], t["scripted_expert"]) for t in json.loads(proc.stdout)]
    assert tasks, proc.stdout
    return tasks


def level_stats(path):
    """{level: dict(episodes, steps, mean, std, min, max, success)} from the episodes."""
    with lfd.Dataset.load(path) as ds:
        per = {}
        for i in range(len(ds)):
            e = ds.episode_info(i)
            per.setdefault(e.quality_level, []).append(e)
        out = {}
        for level, eps in per.items():
            rets = [e.episode_return for e in eps]
            mean = sum(rets) / len(rets)
            out[level] = {
                "episodes": len(eps),
                "steps": sum(e.steps for e in eps),
                "mean": mean,
                "std": math.sqrt(max(0.0, sum(r * r for r in rets) / len(rets) - mean * mean)),
                "min": min(rets),
                "max": max(rets),
                "success": sum(1 for e in eps if e.end_flags & lfd.END_SUCCESS) / len(eps),
            }
        return out, ds.metadata()


class DemosTest(CliTestCase):
    def generate(self, env, levels, *extra, out="d.lfdd"):
        proc = run("demos", "generate", "--env", env, "--levels", ",".join(levels), *extra,
                   "-o", self.path(out), "--force")
        self.assertOk(proc)
        return self.path(out), proc

    def test_levels_are_ordered_by_return_on_every_task(self):
        margins = []
        for task, has_scripted in listed_tasks():
            settings = TASK_SETTINGS.get(task, {})
            if not has_scripted:
                snapshot = os.path.join(experts_dir(), expert_file(task))
                self.assertTrue(os.path.exists(snapshot), "%s has no scripted expert and its "
                                "snapshot %s is missing" % (task, snapshot))
            levels = settings.get("levels", DEFAULT_LEVELS)
            options = settings.get("options", "")
            spec = task + ("?" + options if options else "")
            with self.subTest(task=spec):
                episodes = EPISODES if has_scripted else LOCOMOTION_EPISODES
                path, _ = self.generate(spec, levels, "--episodes", str(episodes), "--seed", "7")
                stats, meta = level_stats(path)
                self.assertEqual(sorted(stats), list(range(len(levels))))
                for i in range(len(levels) - 1):
                    a, b = stats[i], stats[i + 1]
                    better = a["mean"] > b["mean"] or (a["mean"] == b["mean"] and
                                                       a["success"] > b["success"])
                    self.assertTrue(better, "%s: level %d (%s: return %.2f, success %.2f) is not "
                                    "better than level %d (%s: return %.2f, success %.2f)" %
                                    (spec, i, levels[i], a["mean"], a["success"], i + 1,
                                     levels[i + 1], b["mean"], b["success"]))
                margins.append("%s: %s" % (spec, " > ".join("%.1f" % stats[i]["mean"]
                                                           for i in range(len(levels)))))
                self.assertEqual(meta["task"].split("?")[0], task)
        print("\nmean return per level:\n  " + "\n  ".join(margins), file=sys.stderr)

    def test_bad_specs_exit_2_naming_the_spec_and_the_grammar(self):
        for spec in ("bogus", "expert+noise=-1", "expert+noise=x", "expert+eps=2",
                     "expert@abc", "expert@0", "random+noise=0.1", "expert+noise=0.1+noise=0.2",
                     "expert+", "+noise=0.1", "policy.lfd"):
            proc = run("demos", "generate", "--env", "builtin:point_reach", "--levels",
                       "expert," + spec, "-o", self.path("x.lfdd"))
            self.assertEqual(proc.returncode, 2, "%s: %s" % (spec, proc.stderr))
            self.assertIn("'%s'" % spec, proc.stderr)
            self.assertIn("SOURCE[+noise=SIGMA][+eps=EPS]", proc.stderr)
            self.assertFalse(os.path.exists(self.path("x.lfdd")))
        proc = run("demos", "generate", "--env", "builtin:mountain_car", "--levels",
                   "expert+noise=1.5", "-o", self.path("x.lfdd"))
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("'expert+noise=1.5'", proc.stderr)
        self.assertIn("discrete", proc.stderr)
        proc = run("demos", "generate", "--env", "builtin:point_reach", "--levels", "expert,random",
                   "--episodes", "1,2,3", "-o", self.path("x.lfdd"))
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("--episodes", proc.stderr)

    def test_missing_expert_exits_1_naming_the_file(self):
        empty = self.path("no_experts")
        os.mkdir(empty)
        proc = run("demos", "generate", "--env", "builtin:point_reach", "--levels",
                   "expert,expert@5000", "--experts", empty, "-o", self.path("x.lfdd"))
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn(os.path.join(empty, "builtin_point_reach@5000.lfdp"), proc.stderr)
        self.assertFalse(os.path.exists(self.path("x.lfdd")))
        proc = run("demos", "generate", "--env", "builtin:point_reach", "--levels", "missing.lfdp",
                   "-o", self.path("x.lfdd"))
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn("missing.lfdp", proc.stderr)
        no_scripted = [t for t, has in listed_tasks() if not has]
        if no_scripted:
            task = no_scripted[0]
            for levels in ("expert", "scripted"):
                proc = run("demos", "generate", "--env", task, "--levels", levels, "--experts",
                           empty, "-o", self.path("x.lfdd"))
                self.assertEqual(proc.returncode, 1, proc.stderr)
                self.assertIn("scripted expert", proc.stderr)
            self.assertIn(os.path.join(empty, expert_file(task)),
                          run("demos", "generate", "--env", task, "--levels", "expert",
                              "--experts", empty, "-o", self.path("x.lfdd")).stderr)
            # random needs neither a policy nor an expert.
            path, _ = self.generate(task + "?horizon=20", ["random"], "--episodes", "2")
            self.assertEqual(level_stats(path)[0][0]["episodes"], 2)

    def test_only_successful_keeps_only_successes(self):
        path, proc = self.generate("builtin:point_reach", ["expert", "expert+noise=0.6"],
                                   "--episodes", "6,5", "--only-successful")
        stats, meta = level_stats(path)
        self.assertEqual((stats[0]["episodes"], stats[1]["episodes"]), (6, 5))
        self.assertEqual((stats[0]["success"], stats[1]["success"]), (1.0, 1.0))
        self.assertIn("only_successful=true", meta["level.1"])
        # Without the filter the noisy level has failures at this seed.
        path, _ = self.generate("builtin:point_reach", ["expert+noise=0.6"], "--episodes", "20")
        self.assertLess(level_stats(path)[0][0]["success"], 1.0)
        proc = run("demos", "generate", "--env", "builtin:point_reach", "--levels", "random",
                   "--episodes", "2", "--only-successful", "--max-attempts", "5",
                   "-o", self.path("x.lfdd"))
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn("level 0 ('random')", proc.stderr)

    def test_stats_match_the_generated_data_and_metadata_describes_each_level(self):
        levels = ["expert", "scripted+noise=0.3", "expert+eps=0.5", "random"]
        path, gen = self.generate("builtin:mountain_car", levels, "--episodes", "3,2,2,2",
                                  "--seed", "11")
        stats, meta = level_stats(path)
        self.assertEqual(meta["task"], "builtin:mountain_car")
        self.assertEqual(meta["generator"], "lfd demos generate")
        self.assertEqual(meta["seed"], "11")
        for i, spec in enumerate(levels):
            d = meta["level.%d" % i]
            self.assertTrue(d.startswith(spec + ": "), d)
            self.assertIn("only_successful=false", d)
        self.assertIn("source=scripted expert noise=0 eps=0", meta["level.0"])
        self.assertIn("source=scripted expert noise=0.3 eps=0", meta["level.1"])
        self.assertIn("noise=0 eps=0.5", meta["level.2"])
        self.assertIn("source=uniform random noise=0 eps=1", meta["level.3"])

        proc = run("demos", "stats", path, "--json")
        self.assertOk(proc)
        j = json.loads(proc.stdout)
        self.assertEqual(j["task"], "builtin:mountain_car")
        self.assertEqual([lv["level"] for lv in j["levels"]], [0, 1, 2, 3])
        self.assertEqual(j["episodes"], 9)
        for lv in j["levels"]:
            s = stats[lv["level"]]
            self.assertEqual(lv["episodes"], s["episodes"])
            self.assertEqual(lv["steps"], s["steps"])
            for key, ours in (("mean_return", "mean"), ("std_return", "std"),
                              ("min_return", "min"), ("max_return", "max"),
                              ("success_rate", "success")):
                self.assertAlmostEqual(lv[key], s[ours], places=6, msg=key)
            self.assertEqual(lv["description"], meta["level.%d" % lv["level"]])

        text = run("demos", "stats", path)
        self.assertOk(text)
        for i in range(len(levels)):
            self.assertIn("level %d = %s" % (i, meta["level.%d" % i]), text.stdout)
            self.assertIn("%.2f" % stats[i]["min"], text.stdout)
        # generate ends with the same table.
        self.assertEqual(gen.stdout.splitlines()[1:2 + len(levels)],
                         text.stdout.splitlines()[1:2 + len(levels)])

    def test_snapshot_sources_and_seeds(self):
        # A small policy for point_reach, installed as the task's expert and as an earlier one.
        demos, _ = self.generate("builtin:point_reach", ["expert"], "--episodes", "5",
                                 out="bc.lfdd")
        policy = self.path("p.lfdp")
        self.assertOk(run("train", "--algo", "bc", "--demos", demos, "--steps", "50",
                          "--eval-episodes", "1", "-o", policy))
        experts = self.path("experts")
        os.mkdir(experts)
        shutil.copy(policy, os.path.join(experts, "builtin_point_reach.lfdp"))
        shutil.copy(policy, os.path.join(experts, "builtin_point_reach@100.lfdp"))
        path, _ = self.generate("builtin:point_reach?reward=dense",
                                ["expert", "expert@100+noise=0.2", policy + "+eps=0.1",
                                 "scripted"], "--experts", experts, "--episodes", "2")
        _, meta = level_stats(path)
        self.assertIn("source=" + os.path.join(experts, "builtin_point_reach.lfdp") + " ",
                      meta["level.0"])
        self.assertIn("source=" + os.path.join(experts, "builtin_point_reach@100.lfdp") +
                      " noise=0.2", meta["level.1"])
        self.assertIn("source=" + policy + " noise=0 eps=0.1", meta["level.2"])
        self.assertIn("source=scripted expert", meta["level.3"])
        # A policy of another task is refused before anything is recorded.
        proc = run("demos", "generate", "--env", "builtin:pendulum", "--levels",
                   "expert," + policy, "-o", self.path("x.lfdd"))
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn("LFD_E_DIMENSION", proc.stderr)
        self.assertIn(policy, proc.stderr)
        self.assertFalse(os.path.exists(self.path("x.lfdd")))

        # Two levels of the same spec never share an episode; the same command repeats exactly.
        a, _ = self.generate("builtin:point_reach", ["expert+noise=0.3"] * 2, "--episodes", "3",
                             out="a.lfdd")
        b, _ = self.generate("builtin:point_reach", ["expert+noise=0.3"] * 2, "--episodes", "3",
                             out="b.lfdd")
        with lfd.Dataset.load(a) as da, lfd.Dataset.load(b) as db:
            starts = {}
            for i in range(len(da)):
                obs_a, act_a, _ = da.episode(i)
                obs_b, act_b, _ = db.episode(i)
                self.assertEqual([list(map(float, r)) for r in act_a],
                                 [list(map(float, r)) for r in act_b])
                starts.setdefault(da.episode_info(i).quality_level, set()).add(
                    tuple(float(v) for v in obs_a[0]))
            self.assertFalse(starts[0] & starts[1])


if __name__ == "__main__":
    unittest.main()
