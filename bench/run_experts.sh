#!/usr/bin/env bash
# Every task's demonstrator evaluated: the committed PPO snapshots in experts/
# (and their earlier snapshots, @STEPS) and the scripted experts, each rolled
# out without noise through `lfd demos generate` and summarized by
# `lfd demos stats --json`; docs/results/experts.md from them (never edit that
# file by hand: re-run this).      bench/run_experts.sh [BUILD_DIR] (default build/bench)
#   EPISODES=20 (default): evaluation episodes per demonstrator.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
EPISODES="${EPISODES:-20}"
OUT="$ROOT/docs/results/experts.md"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target lfd lfd_cli lfd_mujoco lfd_bullet >/dev/null
LFD="$BUILD/bin/lfd"
export LFD_EXPERTS_DIR="$ROOT/experts"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

tasks=$("$LFD" envs | awk 'NR > 1 {print $1}')
: >"$TMP/rows.jsonl"
for task in $tasks; do
  stem="${task/:/_}"
  levels=()
  if [ -f "$ROOT/experts/$stem.lfdp" ]; then
    for n in $(ls "$ROOT/experts/$stem"@*.lfdp 2>/dev/null | sed 's/.*@//; s/\.lfdp$//' | sort -n); do
      levels+=("expert@$n")
    done
    levels+=("expert")
  else
    levels+=("scripted")
  fi
  for level in "${levels[@]}"; do
    if ! "$LFD" demos generate --env "$task" --levels "$level" --episodes "$EPISODES" \
        --seed 1000000 -o "$TMP/d.lfdd" --force >"$TMP/log" 2>&1; then
      echo "run_experts: $task $level failed:" >&2
      cat "$TMP/log" >&2
      exit 1
    fi
    "$LFD" demos stats --json "$TMP/d.lfdd" >"$TMP/stats.json"
    /usr/bin/python3 - "$task" "$level" "$TMP/stats.json" "$ROOT/experts/$stem.lfdp" >>"$TMP/rows.jsonl" <<'PY'
import json, sys, os
task, level, path, snap = sys.argv[1:5]
s = json.load(open(path))
lv = s["levels"][0]
print(json.dumps({"task": task, "level": level, "stats": lv, "snapshot": os.path.exists(snap)}))
PY
  done
done

/usr/bin/python3 - "$TMP/rows.jsonl" "$OUT" "$EPISODES" "$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)" <<'PY'
import json, sys, datetime
rows = [json.loads(l) for l in open(sys.argv[1])]
out, episodes, commit = sys.argv[2], sys.argv[3], sys.argv[4]
# RL Zoo PPO at 1M steps on the Gym v3 tasks (issue 4's reference figures).
zoo_value = {"mujoco:hopper": 2400, "mujoco:walker2d": 3500, "mujoco:halfcheetah": 5800,
             "mujoco:ant": 1300}
zoo = {k: "≈ %d" % v for k, v in zoo_value.items()}
def f(x):
    return "-" if x is None else "%.1f" % x
lines = ["# Experts: every task's demonstrator", "",
         "Written by `bench/run_experts.sh` (%s, commit %s). Each demonstrator is rolled out "
         "without noise for %s episodes (reset seeds from 1000000) by `lfd demos generate` and "
         "summarized by `lfd demos stats`. PPO snapshots were trained by `lfd expert train` with "
         "the task's preset (docs/experts.md); `expert@N` is the snapshot kept near N env steps "
         "of the same run. Tasks with a scripted controller use it (docs/envs/)." %
         (datetime.date.today().isoformat(), commit, episodes), "",
         "| task | demonstrator | return (mean ± std) | min | max | success | RL Zoo PPO, 1M steps |",
         "|---|---|---|---|---|---|---|"]
for r in rows:
    s = r["stats"]
    who = {"scripted": "scripted controller", "expert": "PPO snapshot (final)"}.get(
        r["level"], "PPO snapshot " + r["level"].replace("expert", ""))
    lines.append("| `%s` | %s | %s ± %s | %s | %s | %.0f%% | %s |" % (
        r["task"], who, f(s.get("mean_return")), f(s.get("std_return")), f(s.get("min_return")),
        f(s.get("max_return")), 100.0 * (s.get("success_rate") or 0.0),
        zoo.get(r["task"], "-") if r["level"] == "expert" else ""))
verdicts = []
for r in rows:
    if r["level"] == "expert" and r["task"] in zoo_value:
        m = r["stats"].get("mean_return")
        verdicts.append("`%s` %s (%.0f against ≈ %d)" % (
            r["task"], "at or above" if m is not None and m >= zoo_value[r["task"]] else "BELOW",
            m if m is not None else float("nan"), zoo_value[r["task"]]))
if verdicts:
    lines += ["", "Final snapshots against RL Zoo's PPO at 1M steps (issue 4's target, on Gym v3 "
              "models; ours follow Gymnasium v4's): " + "; ".join(verdicts) + "."]
open(out, "w").write("\n".join(lines) + "\n")
print("wrote", out)
PY
