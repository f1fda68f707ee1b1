#!/usr/bin/env python3
"""Annotates one raw run of a results table (bench/run_*_bench.sh) and moves it into place.

  annotate_run.py RUN.tmp OUT.json LOAD0 COMMIT CLEAN key=value...

Reads the run's JSON line from RUN.tmp (capi_offline_bench's output), adds
each key=value (integers stay integers), the commit, whether the tree was
clean, the load average before and after the run and the CPU model, writes
OUT.json.part and renames it to OUT.json, so that a result file exists only
for a finished run; prints "return R success S, T s" for the driver's log.
"""
import json
import os
import sys


def main():
    tmp, out, load0, commit, clean = sys.argv[1:6]
    r = json.loads(open(tmp).read())
    for kv in sys.argv[6:]:
        k, v = kv.split("=", 1)
        r[k] = int(v) if v.lstrip("-").isdigit() else v
    cpu = open("/proc/cpuinfo").read().split("model name")[1].split("\n")[0].split(":", 1)[1]
    r.update(commit=commit, tree_clean=clean == "true", cpu=cpu.strip(),
             load=[float(load0), float(open("/proc/loadavg").read().split()[0])])
    with open(out + ".part", "w") as f:
        f.write(json.dumps(r) + "\n")
    os.replace(out + ".part", out)
    print("return %.1f success %.2f, %.0f s" % (r["return"], r["success"], r["wall_s"]))


if __name__ == "__main__":
    main()
