"""What the results-table reports share (bench/irpo_report.py, softguide_report.py):
the raw runs by (task, method), mean ± std over seeds, and its cell format."""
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
