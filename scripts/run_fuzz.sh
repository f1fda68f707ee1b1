#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang-14 and runs each for a
# bounded time on its seed corpus (golden files + generated seeds).
#   scripts/run_fuzz.sh [SECONDS_PER_TARGET]     (default 60)
# Environment: LFD_FUZZ_BUILD_DIR (default build/fuzz), LFD_FUZZ_JOBS (2): the
# build's jobs, and how many targets fuzz at once (each is one single-threaded
# process, so on 2 cores two at a time give each target the same time and a
# core of its own in half the wall time). Each target's output goes to
# $LFD_FUZZ_BUILD_DIR/fuzz/logs/TARGET.log; its last lines are printed.
# Exits non-zero when a target finds a crash; the reproducer is left in
# $LFD_FUZZ_BUILD_DIR/fuzz/artifacts/.
set -euo pipefail

seconds="${1:-60}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LFD_FUZZ_BUILD_DIR:-$root/build/fuzz}"
jobs="${LFD_FUZZ_JOBS:-2}"

# -O1 with line tables only, as OSS-Fuzz builds its targets: a fifth less compile time
# than RelWithDebInfo's -O2 -g, and the stacks of a crash keep their lines.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DLFD_BUILD_FUZZ=ON -DLFD_BUILD_BENCH=OFF -DLFD_BUILD_ADAPTERS=OFF >/dev/null
cmake --build "$build" --target lfd_fuzz -j"$jobs"

bin="$build/fuzz"
corpus="$bin/corpus"
artifacts="$bin/artifacts"
mkdir -p "$corpus/dataset" "$corpus/policy" "$corpus/checkpoint" "$artifacts"
"$bin/lfd_fuzz_seeds" "$corpus" "$root/tests/data"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
logs="$bin/logs"
mkdir -p "$logs"
status=0
running=()  # "pid target" of the targets fuzzing now

# Waits for the oldest running target and prints its result.
finish_one() {
  local pid=${running[0]%% *} target=${running[0]#* } rc=0
  running=("${running[@]:1}")
  wait "$pid" || rc=$?
  echo "== $target for ${seconds}s (exit $rc)"
  tail -n 25 "$logs/$target.log"
  [[ $rc == 0 ]] || status=1
}

# fuzz TARGET MAX_LEN ARTIFACT_PREFIX DIRS...: starts one target in the background,
# after waiting for a free slot.
fuzz() {
  local target=$1 max_len=$2 prefix=$3
  shift 3
  while ((${#running[@]} >= jobs)); do finish_one; done
  "$bin/$target" -max_total_time="$seconds" -rss_limit_mb=2048 -max_len="$max_len" \
    -timeout=10 -print_final_stats=1 -artifact_prefix="$artifacts/$prefix" "$@" \
    > "$logs/$target.log" 2>&1 &
  running+=("$! $target")
}

for kind in dataset policy checkpoint; do
  # A per-target working corpus, so the seed directory stays small.
  mkdir -p "$bin/work/$kind"
  fuzz "${kind}_load_fuzz" 65536 "${kind}-" "$bin/work/$kind" "$corpus/$kind"
done
# The interop readers (liblfd_interop): NPZ and CSV from the committed seeds,
# the HDF5 importers from structure the fuzzer decides (no seeds needed).
for kind in npz csv hdf5; do
  mkdir -p "$bin/work/interop_$kind"
  seeds=()
  [[ $kind != hdf5 ]] && seeds=("$root/tests/data/interop")
  fuzz "interop_${kind}_fuzz" 16384 "interop-$kind-" "$bin/work/interop_$kind" "${seeds[@]}"
done
# Random sequences of public calls (tests/fuzz/api_sequence_fuzz.cc): no seed
# corpus, the programs grow from nothing.
mkdir -p "$bin/work/api"
fuzz api_sequence_fuzz 4096 "api-" "$bin/work/api"
while ((${#running[@]} > 0)); do finish_one; done
exit "$status"
