#!/usr/bin/env bash
# Reliability figures of this build (issue 18), in docs/results/reliability.md.
# Never edit that file by hand: re-run this.
#
#   bench/run_reliability.sh [BUILD_DIR]      (default: build/release)
#
# - soak: resident memory over 10^6 lfd_policy_act calls and 10^4 create/destroy
#   cycles of every handle kind (bench/capi_soak_bench.cc);
# - the counts of the fault loops that run in the test suite: I/O faults
#   injected into saves (tests/unit/data/io_fault_test.cc), SIGKILLs survived by
#   saves (tests/files/kill_test.cc), mutated checkpoints with valid checksums
#   (tests/unit/learners/golden_checkpoint_test.cc), allocation failures
#   (tests/oom/oom_injection_test.cc), each run here and its
#   printed count quoted;
# - libFuzzer executions, when a fuzz build exists (scripts/run_fuzz.sh).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/release}"
OUT="$ROOT/docs/results/reliability.md"
FUZZ_SECONDS="${FUZZ_SECONDS:-30}"
log() { echo "run_reliability: $*" >&2; }

log "building in $BUILD"
cmake --build "$BUILD" -j"$(nproc)" --target bench_capi_soak_bench lfd_capi_tests lfd_data_tests \
  lfd_learners_tests lfd_oom_tests >/dev/null
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

log "soak"
"$BUILD/bench/capi_soak_bench" --acts 1000000 --cycles 10000 >"$TMP/soak.md"

count() {  # binary, gtest filter, the line it prints
  "$BUILD/tests/$1" --gtest_filter="$2" 2>&1 | tee "$TMP/$1.log" | grep "$3" || {
    log "$1 $2 failed"; cat "$TMP/$1.log" >&2; exit 1; }
}
log "fault loops"
IO="$(count lfd_data_tests 'IoFaults.*' 'I/O faults injected')"
KILL="$(count lfd_capi_tests 'KillTest.*' 'kill test:')"
MUT="$(count lfd_learners_tests 'GoldenCheckpoint.MutatedPayloads*' 'mutated checkpoints:')"
OOM="$(count lfd_oom_tests 'OomInjection.*' 'allocation failures injected')"

FUZZ="no fuzz build here (scripts/run_fuzz.sh builds build/fuzz with clang-14): not measured."
if [[ -d $ROOT/build/fuzz ]]; then
  log "fuzzing ${FUZZ_SECONDS} s per target"
  "$ROOT/scripts/run_fuzz.sh" "$FUZZ_SECONDS" >"$TMP/fuzz.log" 2>&1 || true
  FUZZ="$(awk '/^== /{t=$2} /^Done [0-9]+ runs/{printf "%s%s: %s runs in %s s", sep, t, $2, $5; sep="; "}' \
    "$TMP/fuzz.log")"
fi

{
  echo "# Reliability: soak and fault loops"
  echo
  echo "Written by \`bench/run_reliability.sh\` ($(date -u +%Y-%m-%d), commit $(git -C "$ROOT" rev-parse --short HEAD)),"
  echo "on $(nproc) cores ($(sed -n 's/^model name[^:]*: //p' /proc/cpuinfo | head -1)); load average $(cut -d' ' -f1-3 /proc/loadavg)."
  echo
  echo "## Soak"
  echo
  echo "Resident set (VmRSS) sampled ten times in each loop after a warm-up of a tenth of it."
  echo "Target: flat (bounded growth)."
  echo
  cat "$TMP/soak.md"
  echo
  echo "## Fault loops (run by the test suite; counts from this run)"
  echo
  echo "- I/O-failure injection (\`IoFaults.*\`): $IO; each leaves the old file byte-identical and no temporary."
  echo "- Kill test (\`KillTest.*\`): $KILL."
  echo "- Mutated checkpoints with recomputed checksums (\`GoldenCheckpoint.MutatedPayloads*\`): $MUT."
  echo "- libFuzzer: $FUZZ"
  echo "- Allocation-failure injection (\`OomInjection.*\`, the n-th operator new fails, n = 1, 2, ... until the call succeeds, over config, env, record, dataset save/load, learner create/add/train/export, policy load/act and eval): $OOM; each failure is LFD_E_OUT_OF_MEMORY naming the call. Eigen's buffers (malloc) are not counted."
} >"$OUT"
log "wrote $OUT"
