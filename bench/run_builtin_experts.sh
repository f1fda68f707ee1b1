#!/usr/bin/env bash
# Measures the built-in tasks' scripted experts at several noise levels and
# writes docs/results/builtin_experts.md.   bench/run_builtin_experts.sh [build-dir]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build/release}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" --target bench_capi_builtin_experts -j2 > /dev/null
out=$root/docs/results/builtin_experts.md
{
  echo "# Built-in tasks: scripted expert quality"
  echo
  echo "Written by \`bench/run_builtin_experts.sh\` ($(date -u +%Y-%m-%d), commit $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown))."
  echo "Each row records 200 episodes with \`lfd_record\` (reset seeds 1000..1199) and the"
  echo "recorder's noise model: Gaussian noise of std noise × half the action range for box"
  echo "actions, a uniform random choice with probability noise for discrete ones."
  echo
  "$build/bench/capi_builtin_experts"
} > "$out"
echo "wrote $out"
