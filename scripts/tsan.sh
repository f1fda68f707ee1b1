#!/usr/bin/env bash
# Builds the tsan preset (Debug at -O1, ThreadSanitizer, no benchmarks) and runs the tests
# labelled "threads" under it (tests/CMakeLists.txt says which, and why those): the
# libraries and only the test binaries that hold such tests are built (target
# lfd_threads_tests). Any ThreadSanitizer report -- a data race, a lock-order inversion, a
# signal-unsafe call -- fails its test (TSAN_OPTIONS in the tsan test preset:
# halt_on_error=1, exitcode=66).
#
#   scripts/tsan.sh [extra ctest arguments, e.g. -R Threads]
#
# Works from any directory. Build tree: build/tsan. Prints the time of each step.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

"$root/scripts/bootstrap.sh"
# GCC 12's TSan runtime cannot map its shadow memory when the kernel randomizes mmap with
# more than 28 bits (FATAL: ThreadSanitizer: unexpected memory mapping); the build runs the
# test binaries too (test discovery), so both run without address randomization there.
no_aslr=()
if [[ $(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo 0) -gt 28 ]]; then
  no_aslr=(setarch "$(uname -m)" -R)
fi
start=$SECONDS
cmake --preset tsan > /dev/null
configured=$SECONDS
"${no_aslr[@]}" cmake --build --preset tsan
built=$SECONDS
status=0
"${no_aslr[@]}" ctest --preset tsan --output-on-failure "$@" || status=$?
echo "tsan.sh: configure $((configured - start)) s, build $((built - configured)) s," \
  "tests $((SECONDS - built)) s"
exit "$status"
