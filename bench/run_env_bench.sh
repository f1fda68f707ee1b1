#!/usr/bin/env bash
# Simulator adapter speed on this machine, side by side in one run, and
# docs/results/envs.md from it. Never edit that file by hand: re-run this.
#
#   bench/run_env_bench.sh [BUILD_DIR]      (default: build/bench)
#   SECONDS_PER_CASE=3 (default)            timing window of each measurement
#
# - lfd_env_step on mujoco:hopper and mujoco:ant against a raw C loop of
#   mj_step on the same model with the same frame skip (bench/mujoco_step_bench.cc),
#   and MuJoCo's own mujoco-testspeed (Debian package libmujoco-samples) on
#   the same model files;
# - the same for bullet:cartpole / bullet:push against raw stepSimulation
#   (bench/bullet_step_bench.cc);
# - vector env scaling from 1 to 2 threads (bench/capi_vec_env_bench.cc).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
SECS="${SECONDS_PER_CASE:-3}"
OUT="$ROOT/docs/results/envs.md"
log() { echo "run_env_bench: $*" >&2; }

log "building in $BUILD (Release)"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target lfd lfd_mujoco lfd_bullet bench_mujoco_step_bench \
  bench_bullet_step_bench bench_capi_vec_env_bench >/dev/null
B="$BUILD/bench"
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"

TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

log "mujoco: lfd_env_step vs raw mj_step"
# (its own mujoco-testspeed hints are replaced by the measured section below)
"$B/mujoco_step_bench" "$SECS" hopper ant | sed '/^mujoco-testspeed (Debian/,$d' >"$TMP/mujoco.md"

TESTSPEED="$(command -v mujoco-testspeed || true)"
if [[ -n $TESTSPEED ]]; then
  log "mujoco: mujoco-testspeed"
  {
    echo "| model file | mj_step/s (mujoco-testspeed, 1 thread, 20000 steps, no control noise) |"
    echo "|---|---|"
    for model in hopper ant; do
      file="$ROOT/adapters/mujoco/models/$model.xml"
      [[ -f $file ]] || continue
      # testspeed prints "Simulation time ... Steps per second: N"; keep N.
      rate="$(cd "$(dirname "$file")" && "$TESTSPEED" "$(basename "$file")" 20000 1 0 2>&1 |
        sed -n 's/.*[Ss]teps per second *: *\([0-9.e+]*\).*/\1/p' | head -1)"
      echo "| \`adapters/mujoco/models/$model.xml\` | ${rate:-n/a} |"
    done
  } >"$TMP/testspeed.md"
else
  echo "mujoco-testspeed not installed (apt-get install libmujoco-samples): skipped." >"$TMP/testspeed.md"
fi

log "bullet: lfd_env_step vs raw stepSimulation"
"$B/bullet_step_bench" --rounds 21 >"$TMP/bullet.md"

# What two cores give two independent single-threaded simulations on this
# machine: one mujoco-testspeed process alone, then two at once.
ceiling() {
  local file=$1 solo a b
  rate_of() { sed -n 's/.*[Ss]teps per second *: *\([0-9.e+]*\).*/\1/p' "$1" | head -1; }
  (cd "$(dirname "$file")" && "$TESTSPEED" "$(basename "$file")" 40000 1 0 >"$TMP/solo.txt" 2>&1)
  (cd "$(dirname "$file")" && "$TESTSPEED" "$(basename "$file")" 40000 1 0 >"$TMP/a.txt" 2>&1) &
  (cd "$(dirname "$file")" && "$TESTSPEED" "$(basename "$file")" 40000 1 0 >"$TMP/b.txt" 2>&1)
  wait
  solo=$(rate_of "$TMP/solo.txt"); a=$(rate_of "$TMP/a.txt"); b=$(rate_of "$TMP/b.txt")
  awk -v n="$(basename "$file")" -v s="$solo" -v a="$a" -v b="$b" \
    'BEGIN { printf "| `%s` | %.0f | %.0f + %.0f | %.2fx |\n", n, s, a, b, (a + b) / s }'
}
if [[ -n $TESTSPEED ]]; then
  log "two independent simulations at once (the machine's ceiling)"
  {
    echo "| model | one process alone (mj_step/s) | two processes at once (mj_step/s each) | ceiling |"
    echo "|---|---|---|---|"
    for model in hopper ant; do ceiling "$ROOT/adapters/mujoco/models/$model.xml"; done
  } >"$TMP/ceiling.md"
else
  echo "mujoco-testspeed not installed: the ceiling was not measured." >"$TMP/ceiling.md"
fi

log "vector env scaling"
"$B/capi_vec_env_bench" --envs 8 --seconds "$SECS" --rounds 3 mujoco:hopper mujoco:ant bullet:cartpole \
  builtin:pendulum >"$TMP/vec.md"
# The same with one CPU-bound process beside it (a user's machine is rarely
# idle): 2 threads must not be slower than 1 (issue 18).
log "vector env scaling beside a busy process"
BUSY_LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
yes >/dev/null &
BUSY=$!
"$B/capi_vec_env_bench" --envs 8 --seconds "$SECS" --rounds 3 mujoco:hopper mujoco:ant bullet:cartpole \
  builtin:pendulum >"$TMP/vec_busy.md" || { kill "$BUSY"; exit 1; }
kill "$BUSY"
wait "$BUSY" 2>/dev/null || true
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"

{
  echo "# Simulator adapters: step rate"
  echo
  echo "Written by \`bench/run_env_bench.sh\` ($(date -u +%Y-%m-%d), commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)),"
  echo "on $(nproc) cores ($(sed -n 's/^model name[^:]*: //p' /proc/cpuinfo | head -1)); load average before $LOAD_BEFORE, after $LOAD_AFTER."
  echo "Every rate is measured in this one run, on the same model with the same frame skip, each case for ${SECS} s."
  echo
  echo "## MuJoCo: \`lfd_env_step\` against a raw \`mj_step\` loop"
  echo
  echo "Target: lfd ≥ 0.95× the raw loop's env steps per second."
  echo
  cat "$TMP/mujoco.md"
  echo
  echo "MuJoCo's own \`mujoco-testspeed\` on the same model files (raw \`mj_step\` calls, so divide by the"
  echo "task's frame skip to compare with env steps):"
  echo
  cat "$TMP/testspeed.md"
  echo
  echo "## Bullet: \`lfd_env_step\` against a raw \`stepSimulation\` loop"
  echo
  echo "Target: lfd ≥ 0.95× the raw loop."
  echo
  cat "$TMP/bullet.md"
  echo
  echo "## Vector env: 1 against 2 threads"
  echo
  echo "\`lfd_vec_env_step\` on 8 envs with random actions and auto-reset. Target: ≥ 1.8× on this 2-core machine."
  echo "The built-in pendulum steps in well under a microsecond, so thread hand-off dominates it; it is"
  echo "shown to make that cost visible. Best of 3 interleaved rounds each. The pool times"
  echo "blocks of steps on the caller alone and on both threads and uses the faster (sdk/env/vec_env.h),"
  echo "so 2 threads must never be much slower than 1: target ≥ 0.95× for every task, here and below."
  echo
  cat "$TMP/vec.md"
  echo
  echo "### Beside one busy process"
  echo
  echo "The same measurement with \`yes >/dev/null\` running throughout (load average before it $BUSY_LOAD_BEFORE)."
  echo "Target: 2 threads ≥ 0.95× of 1 thread."
  echo
  cat "$TMP/vec_busy.md"
  echo
  echo "What the two cores give two *independent* single-threaded simulations here (two"
  echo "\`mujoco-testspeed\` processes at once against one alone): the most any thread pool can reach."
  echo
  cat "$TMP/ceiling.md"
} >"$OUT"
log "wrote $OUT"
