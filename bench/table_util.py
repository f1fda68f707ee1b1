"""What the results-table reports share (bench/irpo_report.py, softguide_report.py):
the raw runs by (task, method), mean ± std over seeds, and its cell format."""
import csv
import glob
import json
import os
import statistics


def load_runs(raw):
    """Every RAW/<task>/<method>_s<seed>.json, grouped by (task, method)."""
    runs = {}
    for path in glob.glob(os.path.join(raw, "*", "*_s*.json")):
        r = json.load(open(path))
        runs.setdefault((r["task"], r["method"]), []).append(r)
    return runs


def stats(xs):
    """(mean, std, n) of xs (std 0 for one value), None for none."""
    if not xs:
        return None
    return (statistics.mean(xs), statistics.stdev(xs) if len(xs) > 1 else 0.0, len(xs))


def fmt(s, digits=1):
    """A table cell: mean ± std (n), or a dash."""
    if s is None:
        return "—"
    return "%.*f ± %.*f (%d)" % (digits, s[0], digits, s[1], s[2])


def eval_curves(raw, task, method, runs):
    """The evaluation rows (eval_return set) of each run's learning curve,
    RAW/<task>/<method>_s<seed>.csv; runs without a curve file are left out."""
    out = []
    for r in runs:
        path = os.path.join(raw, task, "%s_s%d.csv" % (method, r["seed"]))
        if os.path.exists(path):
            with open(path) as f:
                out.append([row for row in csv.DictReader(f) if row.get("eval_return")])
    return out


def mean_eval_at(curves, step):
    """Mean over curves of the last evaluated return at or before `step`
    (curves with none there are left out); None when no curve has one."""
    vals = []
    for rows in curves:
        before = [row for row in rows if int(row["steps"]) <= step]
        if before:
            vals.append(float(before[-1]["eval_return"]))
    return statistics.mean(vals) if vals else None
