#!/usr/bin/env bash
# Builds the asan preset (Debug, AddressSanitizer + UndefinedBehaviorSanitizer, no
# benchmarks) and runs the whole test suite under it. Leaks, memory errors and undefined
# behaviour all fail the run (see the asan test preset in CMakePresets.json).
#
#   scripts/sanitize.sh [extra ctest arguments]
#
# Works from any directory. Build tree: build/asan.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

"$root/scripts/bootstrap.sh"
cmake --preset asan > /dev/null
cmake --build --preset asan
ctest --preset asan -j2 --output-on-failure "$@"
