#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang-14 and runs each for a
# bounded time on its seed corpus (golden files + generated seeds).
#   scripts/run_fuzz.sh [SECONDS_PER_TARGET]     (default 60)
# Environment: LFD_FUZZ_BUILD_DIR (default build/fuzz), LFD_FUZZ_JOBS (2).
# Exits non-zero when a target finds a crash; the reproducer is left in
# $LFD_FUZZ_BUILD_DIR/fuzz/artifacts/.
set -euo pipefail

seconds="${1:-60}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LFD_FUZZ_BUILD_DIR:-$root/build/fuzz}"
jobs="${LFD_FUZZ_JOBS:-2}"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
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
status=0
for kind in dataset policy checkpoint; do
  target="${kind}_load_fuzz"
  echo "== $target for ${seconds}s"
  # A per-target working corpus, so the seed directory stays small.
  work="$bin/work/$kind"
  mkdir -p "$work"
  if ! "$bin/$target" -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=65536 \
      -timeout=10 -print_final_stats=1 -artifact_prefix="$artifacts/${kind}-" \
      "$work" "$corpus/$kind" 2>&1 | tail -n 25; then
    status=1
  fi
done
# The interop readers (liblfd_interop): NPZ and CSV from the committed seeds,
# the HDF5 importers from structure the fuzzer decides (no seeds needed).
for kind in npz csv hdf5; do
  target="interop_${kind}_fuzz"
  echo "== $target for ${seconds}s"
  work="$bin/work/interop_$kind"
  mkdir -p "$work"
  seeds=()
  [[ $kind != hdf5 ]] && seeds=("$root/tests/data/interop")
  if ! "$bin/$target" -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=16384 \
      -timeout=10 -print_final_stats=1 -artifact_prefix="$artifacts/interop-$kind-" \
      "$work" "${seeds[@]}" 2>&1 | tail -n 25; then
    status=1
  fi
done
# Random sequences of public calls (tests/fuzz/api_sequence_fuzz.cc): no seed
# corpus, the programs grow from nothing.
echo "== api_sequence_fuzz for ${seconds}s"
mkdir -p "$bin/work/api"
if ! "$bin/api_sequence_fuzz" -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=4096 \
    -timeout=10 -print_final_stats=1 -artifact_prefix="$artifacts/api-" "$bin/work/api" 2>&1 |
    tail -n 25; then
  status=1
fi
exit "$status"
