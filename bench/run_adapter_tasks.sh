#!/usr/bin/env bash
# Returns of simple policies and of the scripted experts on every MuJoCo and
# Bullet task, and docs/results/adapter_tasks.md from them (never edit that
# file by hand: re-run this).    bench/run_adapter_tasks.sh [BUILD_DIR] (default build/bench)
#   EPISODES=50 (default): random/zero episodes per task; experts get twice as many.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
EPISODES="${EPISODES:-50}"
OUT="$ROOT/docs/results/adapter_tasks.md"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target lfd lfd_mujoco lfd_bullet bench_capi_task_stats >/dev/null
TMP="$(mktemp)"
trap 'rm -f "$TMP"' EXIT
"$BUILD/bench/capi_task_stats" --episodes "$EPISODES" mujoco bullet >"$TMP"
{
  echo "# Adapter tasks: returns of simple policies and scripted experts"
  echo
  echo "Written by \`bench/run_adapter_tasks.sh\` ($(date -u +%Y-%m-%d), commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown))"
  echo "through the C ABI (\`bench/capi_task_stats.cc\`), every task with its default options (dense"
  echo "reward for locomotion, sparse −1/0 for the goal tasks). Random actions are uniform within the"
  echo "action bounds. These are the reference points for the learners' tables: a learned policy"
  echo "should be far above random, and the experts bound what demonstrations can show."
  echo
  cat "$TMP"
} >"$OUT"
echo "wrote $OUT"
