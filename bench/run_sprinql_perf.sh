#!/usr/bin/env bash
# The SPRINQL update (critic + actor + targets) at the paper's sizes in lfd
# (bench/sprinql_update_bench.cc) and in PyTorch (bench/torch_sprinql_peer.py,
# one thread, OpenBLAS), interleaved, with and without the CQL term (the
# difference is the time CQL takes). Writes docs/results/sprinql_perf.md; never
# edit that file by hand.
#   bench/run_sprinql_perf.sh [BUILD_DIR]     (default build/bench); ROUNDS=3
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
ROUNDS="${ROUNDS:-3}"
OUT="$ROOT/docs/results/sprinql_perf.md"
PY=/usr/bin/python3
log() { echo "run_sprinql_perf: $*" >&2; }
# shellcheck source=bench/torch_env.sh
source "$ROOT/bench/torch_env.sh"
torch_env_check "$PY" log || exit 1
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" --target bench_sprinql_update_bench -j"$(nproc)" >/dev/null
RAW="$(mktemp)"
trap 'rm -f "$RAW"' EXIT
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq 1 "$ROUNDS"); do
  for cql in 25 0; do
    log "round $r/$ROUNDS, cql $cql: lfd"
    "$BUILD/bench/sprinql_update_bench" --cql "$cql" --seconds 3 --reps 2 >>"$RAW"
    log "round $r/$ROUNDS, cql $cql: torch"
    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$PY" "$ROOT/bench/torch_sprinql_peer.py" \
      --cql "$cql" --seconds 3 --reps 2 >>"$RAW"
  done
done
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"
"$PY" - "$RAW" "$OUT" "$(git -C "$ROOT" rev-parse --short HEAD)" "$LOAD_BEFORE" "$LOAD_AFTER" <<'PY'
import datetime, json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
out, commit, lb, la = sys.argv[2:6]
cpu = open("/proc/cpuinfo").read().split("model name")[1].split("\n")[0].split(":", 1)[1].strip()
def best(impl, cql, key):
    return max(r[key] for r in rows if r["impl"] == impl and r["cql_samples"] == cql)
L = ["# The SPRINQL update: lfd against PyTorch", "",
     "Written by `bench/run_sprinql_perf.sh` (%s, commit %s, %s; load average before %s, after %s)."
     % (datetime.date.today().isoformat(), commit, cpu, lb, la), "",
     "One update = the critic step (v0, the weighted chi^2 term, the reward regularizer, CQL with "
     "25 uniform and 25 policy actions per state) on 3 levels x 256 transitions, the actor step "
     "and the Polyak targets; actor and two Q-networks 256,256 ReLU; observations 11, actions 3 "
     "(Hopper's). lfd: `sdk/learners/sprinql` through `bench/sprinql_update_bench.cc` (kernels: "
     "%s). PyTorch %s, one thread, OpenBLAS: `bench/torch_sprinql_peer.py`. Best of %d runs of "
     ">= 3 s each, interleaved; 'wall' counts elapsed time, 'CPU' this thread's CPU time." % (
         next(r["isa"] for r in rows if r["impl"] == "lfd"),
         next(r["torch"] for r in rows if r["impl"] == "torch"),
         sum(1 for r in rows if r["impl"] == "lfd" and r["cql_samples"] == 25)), "",
     "| case | lfd updates/s (wall / CPU) | PyTorch updates/s (wall / CPU) | ratio wall | ratio CPU | target |",
     "|---|---|---|---|---|---|"]
for cql, name in ((25, "full update (CQL 25 + 25)"), (0, "without the CQL term")):
    lw, lc = best("lfd", cql, "updates_per_s"), best("lfd", cql, "updates_per_cpu_s")
    tw, tc = best("torch", cql, "updates_per_s"), best("torch", cql, "updates_per_cpu_s")
    target = ("%s (>= 3x)" % ("met" if lw / tw >= 3 else "MISSED")) if cql == 25 else ""
    L.append("| %s | %.1f / %.1f | %.1f / %.1f | %.2fx | %.2fx | %s |" % (name, lw, lc, tw, tc,
                                                                       lw / tw, lc / tc, target))
L += ["", "Where the time goes (ms per update, from the two cases):", "",
      "| | lfd | PyTorch |", "|---|---|---|"]
for impl in ("lfd", "torch"):
    pass
full = {i: 1000.0 / best(i, 25, "updates_per_s") for i in ("lfd", "torch")}
base = {i: 1000.0 / best(i, 0, "updates_per_s") for i in ("lfd", "torch")}
L.append("| the CQL term (25 + 25 actions per state: 38,400 extra Q evaluations per head) | %.1f | %.1f |"
         % (full["lfd"] - base["lfd"], full["torch"] - base["torch"]))
L.append("| everything else (critic on data and V actions, actor, targets) | %.1f | %.1f |"
         % (base["lfd"], base["torch"]))
L += ["", "Raw results (JSON lines):", "", "```"] + [json.dumps(r) for r in rows] + ["```", ""]
open(out, "w").write("\n".join(L))
print("wrote", out)
PY
