#!/usr/bin/env python3
"""Markdown reports of bench/vins_bench's JSON lines (read from stdin).

  vins_report.py sweep --base "k=v ..." --commit REV   (bench/run_vins_sweep.sh)
  vins_report.py table --commit REV [--curves FILE]    (bench/run_vins_bench.sh)
  vins_report.py curves --commit REV FILE.csv...       (bench/run_vins_rl_bench.sh)

Success rates are per seed (successes / episodes of that seed's run), then
mean +- standard error over the seeds. The paper's figures (Luo, Xu, Ma,
ICLR 2020, Tables 1-2) are printed beside ours for reference.
"""
import argparse
import datetime
import json
import math
import os
import re
import sys
from collections import defaultdict

TASK_NAMES = {"reach": "Reach", "push": "Push", "pick_and_place": "Pick"}
# Paper, Table 1 (VINS, BC) and Table 2 (ablations), success rate in %.
PAPER_T1 = {
    ("reach", 10): (99.3, 98.6),
    ("pick_and_place", 100): (75.7, 66.8),
    ("pick_and_place", 200): (84.0, 82.0),
    ("push", 100): (44.0, 37.3),
    ("push", 200): (55.2, 51.3),
}
T2_COLS = [("pick_and_place", 100), ("pick_and_place", 200), ("push", 100), ("push", 200)]
PAPER_T2 = {
    "vins": (75.7, 84.0, 44.0, 55.2),
    "no_bc": (28.5, 43.6, 14.3, 24.9),
    "oracle_no_bc": (51.4, 62.3, 40.7, 42.9),
    "oracle": (76.3, 87.0, 48.7, 63.8),
    "no_ns": (48.5, 71.6, 29.3, 38.7),
}
T2_NAMES = {
    "vins": "VINS",
    "no_bc": "VINS w/o BC",
    "oracle_no_bc": "VINS w/ oracle model, w/o BC",
    "oracle": "VINS w/ oracle model",
    "no_ns": "VINS w/o NS",
    "bc": "BC",
}


def task_of(row):
    m = re.match(r"(.*)_(\d+)_noise([0-9.]+)_seed(\d+)\.lfdd$", os.path.basename(row["demos"]))
    if not m:
        sys.exit("vins_report: cannot read task and size from %s" % row["demos"])
    return m.group(1), int(m.group(2)), m.group(3)


def mean_se(values):
    n = len(values)
    if n == 0:
        return None
    m = sum(values) / n
    if n == 1:
        return m, 0.0, 1
    var = sum((v - m) ** 2 for v in values) / (n - 1)
    return m, math.sqrt(var / n), n


def fmt(values, with_n=False):
    r = mean_se(values)
    if r is None:
        return "—"
    m, se, n = r
    s = "%.1f ± %.1f" % (100 * m, 100 * se)
    return s + (" (n=%d)" % n if with_n else "")


def rate(row):
    return row["successes"] / row["episodes"]


def read_rows():
    rows = [json.loads(line) for line in sys.stdin if line.strip()]
    for r in rows:
        r["task"], r["n"], r["noise"] = task_of(r)
    return rows


def header(title, script, commit, rows):
    eps = sorted({r["episodes"] for r in rows})
    out = ["# %s" % title, ""]
    out.append(
        "Written by `%s` (%s, commit %s) from `bench/vins_bench` runs; never edit by hand. "
        "Evaluation episodes per run: %s. Success rate in %%: mean ± standard error over "
        "seeds (each seed its own demonstration dataset and training run)."
        % (script, datetime.date.today().isoformat(), commit, ", ".join(map(str, eps))))
    out.append("")
    return out


def sweep(rows, base, commit):
    out = header("VINS hyperparameter sweep", "bench/run_vins_sweep.sh", commit, rows)
    out.append("Base training settings: `%s` (lr 3e-4, value 256 + layer norm, model 500,500, "
               "augmentation and normalization on). Demonstrations: 100 successful noisy "
               "scripted episodes (noise %s) per seed; evaluation episodes from seed 2000000, "
               "not the results' 1000000." % (base, ",".join(sorted({r["noise"] for r in rows}))))
    out.append("")
    best = {}
    for task in ["push", "pick_and_place"]:
        # "short" is the base's training evaluated at fewer steps.
        tr = [r for r in rows if r["task"] == task and r.get("point") in ("base", "short")]
        if not tr:
            continue
        bc = [rate(r) for r in tr if r["variant"] == "bc" and r["point"] == "base"]
        out.append("## %s 100: VINS steps × alpha (k = 64), BC %s" % (TASK_NAMES[task], fmt(bc)))
        out.append("")
        alphas = sorted({r["alpha"] for r in tr if r["variant"] == "vins"})
        steps = sorted({r["steps"] for r in tr if r["variant"] == "vins"})
        out.append("| VINS steps | " + " | ".join("alpha %g" % a for a in alphas) + " |")
        out.append("|---|" + "---|" * len(alphas))
        cells = {}
        for s in steps:
            line = []
            for a in alphas:
                v = [rate(r) for r in tr if r["variant"] == "vins" and r["steps"] == s and
                     r["alpha"] == a and r["k"] == 64 and
                     (r["point"] == "base" or s < 2500)]
                if v:
                    cells[(s, a)] = sum(v) / len(v)
                line.append(fmt(v))
            out.append("| %d | %s |" % (s, " | ".join(line)))
        out.append("")
        if cells:
            (bs, ba) = max(cells, key=lambda c: (cells[c], -c[0]))
            best[task] = (bs, ba)
            out.append("Best cell: %d steps, alpha %g (%.1f)." % (bs, ba, 100 * cells[(bs, ba)]))
            out.append("")
            ks = sorted({r["k"] for r in tr if r["variant"] == "vins"})
            out.append("k at %d steps, alpha %g: " % (bs, ba) + ", ".join(
                "k=%g %s" % (k, fmt([rate(r) for r in tr if r["variant"] == "vins" and
                                     r["steps"] == bs and r["alpha"] == ba and r["k"] == k and
                                     (r["point"] == "base" or bs < 2500)]))
                for k in ks) + ".")
            out.append("")
    pts = [r for r in rows if r["task"] == "push" and r["variant"] == "vins" and
           r["point"] != "short"]
    names = ["base"] + sorted({r["point"] for r in pts} - {"base"})
    cols = sorted({(r["steps"], r["alpha"]) for r in pts if r["point"] != "base"})
    if cols:
        out.append("## Push 100: training settings, one at a time from the base (k = 64)")
        out.append("")
        out.append("| setting | " + " | ".join("%d steps, alpha %g" % c for c in cols) + " |")
        out.append("|---|" + "---|" * len(cols))
        for name in names:
            line = [fmt([rate(r) for r in pts if r["point"] == name and r["k"] == 64 and
                         (r["steps"], r["alpha"]) == c]) for c in cols]
            out.append("| %s | %s |" % (name, " | ".join(line)))
        out.append("")
    return out


def table(rows, commit, curves):
    tuned = [r for r in rows if r.get("setting")]
    rows = [r for r in rows if not r.get("setting")]
    out = header("VINS results", "bench/run_vins_bench.sh", commit, rows)
    noise = ",".join(sorted({r["noise"] for r in rows}))
    out.append(
        "Tasks: `mujoco:reach`, `mujoco:push`, `mujoco:pick_and_place` with "
        "`end_on_success=true` (Fetch-like, sparse −1/0 reward, 50 steps). Demonstrations: "
        "successful episodes of the task's scripted controller under action noise %s, the "
        "unsuccessful ones filtered out; each seed draws its own dataset. BC is VINS's own "
        "internal BC policy (3 × 256, ReLU, MSE, early stopping on held-out episodes), so both "
        "columns share it. Evaluation episodes from seed 1000000." % noise)
    out.append("")
    groups = defaultdict(list)
    for r in rows:
        groups[(r["task"], r["n"], r["variant"])].append(r)

    def per_seed(task, n, variant):
        return [rate(r) for r in sorted(groups.get((task, n, variant), []),
                                        key=lambda r: r["seed"])]

    out.append("## Table 1: VINS against BC")
    out.append("")
    out.append("| task | VINS | BC | VINS − BC (paired) | paper VINS | paper BC |")
    out.append("|---|---|---|---|---|---|")
    for (task, n) in [("reach", 10), ("pick_and_place", 100), ("pick_and_place", 200),
                      ("push", 100), ("push", 200)]:
        v, b = per_seed(task, n, "vins"), per_seed(task, n, "bc")
        if not v and not b:
            continue
        vs = {r["seed"]: rate(r) for r in groups.get((task, n, "vins"), [])}
        bs = {r["seed"]: rate(r) for r in groups.get((task, n, "bc"), [])}
        diff = [vs[s] - bs[s] for s in sorted(vs) if s in bs]
        pv, pb = PAPER_T1[(task, n)]
        out.append("| %s %d | %s | %s | %s | %.1f | %.1f |" % (
            TASK_NAMES[task], n, fmt(v, True), fmt(b, True), fmt(diff), pv, pb))
    out.append("")
    # Against the paper's margin, row by row (computed; the reasons are in
    # the notes below).
    for (task, n) in [("reach", 10), ("pick_and_place", 100), ("pick_and_place", 200),
                      ("push", 100), ("push", 200)]:
        vs = {r["seed"]: rate(r) for r in groups.get((task, n, "vins"), [])}
        bs = {r["seed"]: rate(r) for r in groups.get((task, n, "bc"), [])}
        diff = [vs[k] - bs[k] for k in sorted(vs) if k in bs]
        if not diff:
            continue
        pv, pb = PAPER_T1[(task, n)]
        m = 100 * mean_se(diff)[0]
        bc = 100 * mean_se(list(bs.values()))[0]
        line = "- %s %d: VINS − BC %+.1f against the paper's %+.1f: %s" % (
            TASK_NAMES[task], n, m, pv - pb, "at or above it" if m >= pv - pb else "BELOW it")
        if bc > pb + 10:
            line += "; our BC is at %.1f here, the paper's at %.1f" % (bc, pb)
        out.append(line + ".")
    out.append("")
    out.append(
        "Where the margin is below the paper's, BC itself is near the top (pick: the scripted "
        "pick-and-place with noise 0.2 is easy to clone) or the data are tiny (reach: the "
        "scripted reach needs two or three steps, so 10 demonstrations are a few dozen "
        "transitions, some of them held out by BC's early stopping). Tried: the sweep "
        "([vins_sweep.md](vins_sweep.md): steps, alpha, k, mu, lambda, rho, tau, batch; input "
        "normalization); the sweep's best pick settings, run on the same datasets, are under "
        "Per-task settings below. Not tried: harder pick demonstrations, demonstrations from a "
        "learned (HER) expert as the paper used.")
    out.append("")
    out.append("## Table 2: ablations")
    out.append("")
    out.append("Ours, then the paper's figure in brackets.")
    out.append("")
    out.append("| variant | " + " | ".join("%s %d" % (TASK_NAMES[t], n) for t, n in T2_COLS) +
               " |")
    out.append("|---|" + "---|" * len(T2_COLS))
    for var in ["vins", "no_bc", "oracle_no_bc", "oracle", "no_ns", "bc"]:
        cells = []
        for j, (t, n) in enumerate(T2_COLS):
            v = per_seed(t, n, var)
            paper = PAPER_T2.get(var)
            cells.append(fmt(v) + (" [%.1f]" % paper[j] if paper else ""))
        out.append("| %s | %s |" % (T2_NAMES[var], " | ".join(cells)))
    out.append("")
    # The paper's Table 2 claim: without NS and without BC are clearly worse
    # than VINS (here: the paired per-seed difference below 0 by more than
    # two standard errors).
    for (t, n) in T2_COLS:
        ranked = sorted(((mean_se(per_seed(t, n, v))[0], v) for v in T2_NAMES
                         if per_seed(t, n, v)), reverse=True)
        if not ranked:
            continue
        verdicts = []
        vs = {r["seed"]: rate(r) for r in groups.get((t, n, "vins"), [])}
        for var in ("no_ns", "no_bc"):
            os_ = {r["seed"]: rate(r) for r in groups.get((t, n, var), [])}
            d = [os_[k] - vs[k] for k in sorted(os_) if k in vs]
            r = mean_se(d)
            if r is None:
                continue
            m, se, _ = r
            verdicts.append("%s − VINS %+.1f ± %.1f (%s)" % (
                T2_NAMES[var], 100 * m, 100 * se,
                "clearly worse" if m + 2 * se < 0 else "not clearly worse"))
        out.append("- %s %d: ranking %s; %s." % (
            TASK_NAMES[t], n, " > ".join(T2_NAMES[v] for _, v in ranked), "; ".join(verdicts)))
    out.append("")
    eps = defaultdict(set)
    for r in rows:
        eps[r["variant"]].add(r["episodes"])
    out.append("Evaluation episodes per run and variant: " + "; ".join(
        "%s %s" % (T2_NAMES.get(v, v), "/".join(map(str, sorted(e)))) for v, e in sorted(
            eps.items())) + " (the oracle variants simulate all k candidates of every action, "
        "so they ran on the first episodes of the same evaluation seeds only).")
    out.append("")
    settings = sorted({(r["steps"], r["alpha"], r["k"]) for r in rows if r["variant"] == "vins"})
    out.append("VINS acting/training settings in these runs (steps, alpha, k): " +
               ", ".join("(%d, %g, %g)" % s for s in settings) + "; without BC, alpha " +
               ", ".join(sorted({"%g" % r["alpha"] for r in rows if r["variant"] in
                                 ("no_bc", "oracle_no_bc")})) + " around 0.")
    out.append("")
    if tuned:
        out.append("## Per-task settings")
        out.append("")
        out.append("Cells run again with their task's best settings from the sweep (chosen on "
                   "the sweep's evaluation seeds), same datasets and evaluation episodes:")
        out.append("")
        out.append("| task | settings | VINS | BC | VINS − BC (paired) |")
        out.append("|---|---|---|---|---|")
        cells = sorted({(r["task"], r["n"], r["setting"]) for r in tuned})
        for (task, n, setting) in cells:
            rs = [r for r in tuned if (r["task"], r["n"], r["setting"]) == (task, n, setting)]
            vs = {r["seed"]: rate(r) for r in rs if r["variant"] == "vins"}
            bs = {r["seed"]: rate(r) for r in rs if r["variant"] == "bc"}
            diff = [vs[k] - bs[k] for k in sorted(vs) if k in bs]
            out.append("| %s %d | `%s` | %s | %s | %s |" % (
                TASK_NAMES[task], n, setting, fmt(list(vs.values()), True),
                fmt(list(bs.values()), True), fmt(diff)))
        out.append("")
    if curves and os.path.exists(curves):
        out.extend(open(curves).read().splitlines())
        out.append("")
    return out


CURVE_NAMES = {
    "vins_rl_zero": "VINS+RL, option 2 (around 0, alpha 1)",
    "vins_rl_bc": "VINS+RL, around the BC action",
    "ppo_bc": "PPO initialized from BC",
}


def curves(files, commit, table_dir):
    import csv
    runs = defaultdict(dict)  # method -> seed -> [(steps, success)]
    for f in files:
        m = re.match(r"(.*)_seed(\d+)\.csv$", os.path.basename(f))
        if not m:
            sys.exit("vins_report: cannot read method and seed from %s" % f)
        pts = []
        with open(f) as fh:
            for row in csv.DictReader(fh):
                if row.get("eval_success", "") != "":
                    pts.append((int(float(row["steps"])), float(row["eval_success"])))
        runs[m.group(1)][int(m.group(2))] = pts
    out = ["# VINS+RL against PPO initialized from BC", ""]
    out.append(
        "Written by `bench/run_vins_rl_bench.sh` (%s, commit %s) from `lfd train` learning "
        "curves; never edit by hand. Task `mujoco:push?end_on_success=true`, 100 "
        "demonstrations (noisy scripted, successful only; each seed its own dataset, as in "
        "[vins.md](vins.md)). Success rate in %% of 100 evaluation episodes (seeds from "
        "1000000) at each evaluation, mean ± standard error over seeds; the columns are the "
        "evaluations after about k × 10000 env steps (the exact step of a row depends on the "
        "learner's rollout size). The plot: [vins_rl_push.svg](vins_rl_push.svg) (mean line, "
        "min–max band)." % (datetime.date.today().isoformat(), commit))
    out.append("")
    nmax = max(len(p) for r in runs.values() for p in r.values())
    out.append("| method | seeds | " + " | ".join("~%dk" % (10 * (i + 1)) for i in range(nmax)) +
               " |")
    out.append("|---|---|" + "---|" * nmax)
    for method, seeds in runs.items():
        cells = []
        for i in range(nmax):
            cells.append(fmt([p[i][1] for p in seeds.values() if len(p) > i]))
        out.append("| %s | %d | %s |" % (CURVE_NAMES.get(method, method), len(seeds),
                                          " | ".join(cells)))
    out.append("")
    # Where the runs start: the offline policies of the same seeds and
    # datasets, from bench/run_vins_bench.sh's runs (500 episodes each).
    rows = []
    if table_dir and os.path.isdir(table_dir):
        for f in sorted(os.listdir(table_dir)):
            if f.startswith("push_100_seed") and f.endswith(".jsonl"):
                rows += [json.loads(l) for l in open(os.path.join(table_dir, f)) if l.strip()]
    seeds = sorted({s for r in runs.values() for s in r})
    rows = [r for r in rows if r["seed"] in seeds and r["variant"] in ("bc", "vins", "no_bc")]
    if rows:
        out.append("Before any interaction (the same seeds' datasets, from "
                   "`bench/run_vins_bench.sh`, %s evaluation episodes each): " % "/".join(
                       sorted({str(r["episodes"]) for r in rows})) + "; ".join(
            "%s %s" % (T2_NAMES[v], fmt([rate(r) for r in rows if r["variant"] == v]))
            for v in ("bc", "vins", "no_bc") if any(r["variant"] == v for r in rows)) +
            ". PPO from BC starts from its own BC (`bc_init_steps`), not this one, and its first "
            "evaluation comes after its first rollouts and updates.")
        out.append("")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["sweep", "table", "curves"])
    ap.add_argument("files", nargs="*")
    ap.add_argument("--base", default="")
    ap.add_argument("--commit", default="?")
    ap.add_argument("--curves", default="")
    ap.add_argument("--table-runs", default="")
    a = ap.parse_intermixed_args()
    if a.mode == "curves":
        print("\n".join(curves(a.files, a.commit, a.table_runs)))
        return
    rows = read_rows()
    if not rows:
        sys.exit("vins_report: no runs on stdin")
    lines = sweep(rows, a.base, a.commit) if a.mode == "sweep" else table(rows, a.commit, a.curves)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
