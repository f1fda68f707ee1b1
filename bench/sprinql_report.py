#!/usr/bin/env python3
"""Writes docs/results/sprinql.md from the raw runs of bench/run_sprinql_bench.sh.

  sprinql_report.py RAW_DIR OUT.md --steps N --reward-steps N --lfd LFD --work WORK_DIR

Score = 100 (R - R_random) / (R_expert - R_random), R the final policy's mean return
over 30 evaluation episodes, R_expert and R_random the references of the task (50
episodes of the expert and of uniform random actions). Every figure of the file
comes from the JSON files in RAW_DIR; the prose only says what the tables show.
"""
import argparse
import glob
import json
import math
import os
import statistics
import subprocess
import sys

METHODS = [("bc_e", "BC-E"), ("bc_o", "BC-O"), ("bc_both", "BC-both"), ("wbc", "W-BC"),
           ("iq_e", "IQ-E"), ("iq_both", "IQ-both"), ("sqil_e", "SQIL-E"),
           ("sqil_both", "SQIL-both"), ("demodice", "DemoDICE"), ("dwbc", "DWBC"),
           ("sprinql", "**SPRINQL**")]
ABLATIONS = [("sprinql", "SPRINQL"), ("sprinql_uniform", "uniform weights (no reference reward)"),
             ("sprinql_nocql", "without CQL (cql_coef=0)"),
             ("sprinql_noreg", "without the reward regularizer (rr_coef=0)")]
LOCOMOTION = ["hopper", "halfcheetah", "walker2d", "ant"]
GOAL = ["push", "pick_and_place", "reach"]
# The paper's Tables 3 and 4 (N=3) and the averages of Tables 5-6 (N=2), for the bar.
PAPER_N3 = {"hopper": {"bc_both": 22.6, "dwbc": 66.0, "sprinql": 70.0},
            "halfcheetah": {"bc_both": 13.2, "dwbc": -0.2, "sprinql": 73.6},
            "walker2d": {"bc_both": 63.9, "dwbc": 25.1, "sprinql": 87.9},
            "ant": {"bc_both": 47.0, "dwbc": 10.4, "sprinql": 77.0},
            "push": {"bc_both": 9.0, "dwbc": 36.9, "sprinql": 72.0},
            "pick_and_place": {"bc_both": 4.4, "dwbc": 25.0, "sprinql": 63.2},
            "reach": {"bc_both": 16.3, "dwbc": 93.4, "sprinql": 99.8}}


def mean_se(xs):
    if not xs:
        return None
    m = statistics.mean(xs)
    se = statistics.stdev(xs) / math.sqrt(len(xs)) if len(xs) > 1 else 0.0
    return m, se, len(xs)


def fmt(ms):
    if ms is None:
        return "—"
    return "%.1f ± %.1f (%d)" % ms


# How each GRADE of bench/run_sprinql_bench.sh makes the levels below the expert.
GRADES = {
    "snapshots": "the expert (the committed PPO expert on locomotion, the scripted controller "
                 "on the goal tasks), then on locomotion two earlier snapshots of the same PPO "
                 "run (`expert@300000`, `expert@100000`: worse policies, which behavior cloning "
                 "cannot average back into the expert) and on the goal tasks the controller "
                 "with epsilon-random actions",
    "noise": "the expert (the committed PPO snapshot for locomotion, the scripted controller "
             "for the goal tasks) and the same expert with Gaussian action noise",
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("raw")
    ap.add_argument("out")
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--reward-steps", type=int, required=True)
    ap.add_argument("--lfd", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--grade", choices=("snapshots", "noise"), default="snapshots")
    a = ap.parse_args()

    refs, runs = {}, []
    for task_dir in sorted(glob.glob(os.path.join(a.raw, "*"))):
        task = os.path.basename(task_dir)
        rp = os.path.join(task_dir, "references.json")
        if os.path.exists(rp):
            levels = json.load(open(rp))["levels"]
            refs[task] = (levels[0]["mean_return"], levels[1]["mean_return"])
        for f in sorted(glob.glob(os.path.join(task_dir, "n*_s*.json"))):
            runs.append(json.load(open(f)))

    def score(r):
        e, rnd = refs[r["task"]]
        return 100.0 * (r["return"] - rnd) / (e - rnd)

    cell = {}
    for r in runs:
        if r["task"] in refs:
            cell.setdefault((r["n"], r["task"], r["method"]), []).append(score(r))

    def table(n, tasks, methods, with_paper=False):
        present = [t for t in tasks if any((n, t, m) in cell for m, _ in methods)]
        if not present:
            return ["(no runs yet)"]
        head = "| method | " + " | ".join("`%s`" % t for t in present) + " | average |"
        lines = [head, "|---" * (len(present) + 2) + "|"]
        for m, name in methods:
            vals = [mean_se(cell.get((n, t, m), [])) for t in present]
            if all(v is None for v in vals):
                continue
            full = all(v is not None for v in vals)
            avg = "%.1f" % statistics.mean(v[0] for v in vals) if full else "—"
            lines.append("| %s | %s | %s |" % (name, " | ".join(fmt(v) for v in vals), avg))
        if with_paper:
            for m, name in [("bc_both", "paper: BC-both"), ("dwbc", "paper: DWBC"),
                            ("sprinql", "paper: SPRINQL")]:
                vals = [PAPER_N3.get(t, {}).get(m) for t in present]
                avg = "%.1f" % statistics.mean(vals) if all(v is not None for v in vals) else "—"
                lines.append("| *%s* | %s | %s |" % (name, " | ".join(
                    "*%.1f*" % v if v is not None else "—" for v in vals), avg))
        return lines

    def ordering(n, tasks):
        """One sentence per task: where SPRINQL ranks and the best baseline."""
        out = []
        for t in tasks:
            means = {m: statistics.mean(cell[(n, t, m)]) for m, _ in METHODS if (n, t, m) in cell}
            if "sprinql" not in means or len(means) < 2:
                continue
            order = sorted(means, key=lambda m: -means[m])
            best_other = next(m for m in order if m != "sprinql")
            names = dict(METHODS)
            out.append("- `%s`: SPRINQL %.1f, rank %d of %d; best baseline %s %.1f." % (
                t, means["sprinql"], order.index("sprinql") + 1, len(order),
                names[best_other].strip("*"), means[best_other]))
        return out

    commits = sorted({r.get("commit", "?") + ("" if r.get("tree_clean", True) else " (dirty)")
                      for r in runs})
    cpus = sorted({r.get("cpu", "?") for r in runs})
    walls = {}
    for r in runs:
        walls.setdefault(r["method"], []).append(r["wall_s"])

    raw_rel = os.path.relpath(os.path.abspath(a.raw), os.path.dirname(os.path.dirname(
        os.path.dirname(os.path.abspath(a.out)))))
    L = ["# SPRINQL and its baselines on ranked demonstrations", "",
         "Written by `bench/sprinql_report.py` from the runs of `bench/run_sprinql_bench.sh` "
         "(raw results and learning curves in `%s/`). Runs: %d, on commits %s; "
         "CPU: %s." % (raw_rel, len(runs), ", ".join(commits) or "—", "; ".join(cpus) or "—"), "",
         "**Setting.** Each task's demonstrations have quality levels (0 best): %s "
         "(`bench/run_sprinql_bench.sh` `levels_of`, `GRADE=%s`), "
         "%s transitions per level on locomotion and %s on the goal tasks, as the "
         "paper (whole episodes, the last one cut); every seed has its own episodes. "
         "Score = 100 (R − R_random) / (R_expert − R_random) of the final policy over 30 "
         "episodes; mean ± standard error over seeds (count in brackets)." % (
             GRADES[a.grade], a.grade, "1,000 / 10,000 / 25,000", "100 / 5,000 / 10,000"), "",
         "**Budget.** Every method trains %d gradient steps (SPRINQL's reference reward %d "
         "more); networks 256,256 as the papers. SPRINQL samples 64 transitions per level and "
         "4 uniform and 4 policy actions for CQL (the paper: 256 and 25), IQ-Learn 192 pooled, "
         "SQIL 96 + 96 and DemoDICE 256 + 256 (its paper: 512), DWBC 256 + 256 (its paper's). The "
         "paper trains 1e6 steps; the curves below show whether the ordering has settled." % (
             a.steps, a.reward_steps), ""]
    L += ["## N = 3, locomotion (the shape of the paper's Table 3)", ""]
    L += table(3, LOCOMOTION, METHODS, with_paper=True) + [""]
    L += ordering(3, LOCOMOTION) + [""]
    L += ["## N = 3, goal tasks (the shape of the paper's Table 4)", ""]
    L += table(3, GOAL, METHODS, with_paper=True) + [""]
    L += ordering(3, GOAL) + [""]
    L += ["## N = 2: the expert and the worst level (the shape of Tables 5-6)", ""]
    L += table(2, LOCOMOTION + GOAL, [m for m in METHODS if m[0] in
                                       ("bc_both", "wbc", "demodice", "dwbc", "sprinql")]) + [""]
    L += ["## Ablations (N = 3)", ""]
    L += table(3, LOCOMOTION + GOAL, ABLATIONS) + [""]

    # Level quality of seed 0's datasets and the references.
    L += ["## The data", "", "| task | R_expert | R_random | level returns of seed 0 (N=3), "
          "as a score |", "|---|---|---|---|"]
    for t in LOCOMOTION + GOAL:
        if t not in refs:
            continue
        data = os.path.join(a.work, "data", "%s_%s_n3_s0.lfdd" % (a.grade, t))
        lv = ""
        if os.path.exists(data):
            st = json.loads(subprocess.run([a.lfd, "demos", "stats", data, "--json"],
                                           stdout=subprocess.PIPE, text=True, check=True).stdout)
            e, rnd = refs[t]
            lv = ", ".join("level %d: %.1f (%d steps)" % (x["level"], 100 * (x["mean_return"] - rnd)
                                                         / (e - rnd), x["steps"])
                           for x in st["levels"])
        L.append("| `%s` | %.1f | %.1f | %s |" % (t, refs[t][0], refs[t][1], lv))
    L += [""]

    L += ["## Learning curves", "",
          "Evaluation return (5 episodes) every %d steps, mean and min..max over seeds, for the "
          "methods that record curves (BC trains with early stopping and records none):" % (
              a.steps // 10), ""]
    for t in LOCOMOTION + GOAL:
        csvs = sorted(glob.glob(os.path.join(a.raw, t, "n3_*_s*.csv")))
        if not csvs:
            continue
        svg = os.path.join(os.path.dirname(a.out), "%s_%s.svg" % (
            os.path.splitext(os.path.basename(a.out))[0], t))
        subprocess.run([a.lfd, "plot"] + csvs + ["-o", svg, "--force", "--x", "steps", "--y",
                                                  "eval_return", "--title",
                                                  "mujoco:%s, N=3: evaluation return" % t],
                       stdout=subprocess.DEVNULL, check=True)
        L.append("![%s](%s)" % (t, os.path.basename(svg)))
        L.append("")
    L += ["## Wall time per run (this machine)", "", "| method | runs | mean (s) |", "|---|---|---|"]
    for m, name in METHODS + ABLATIONS[1:]:
        if m in walls:
            L.append("| %s | %d | %.0f |" % (name.strip("*"), len(walls[m]), statistics.mean(walls[m])))
    open(a.out, "w").write("\n".join(L) + "\n")
    print("wrote", a.out)


if __name__ == "__main__":
    sys.exit(main())
