#!/usr/bin/env bash
# THE test command: installs what is missing, builds the release preset and runs every test.
#
#   scripts/test.sh [extra ctest arguments, e.g. -L abi or -R Bc]
#
# Works from any directory. Build tree: build/release.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

"$root/scripts/bootstrap.sh"
cmake --preset release > /dev/null
cmake --build --preset release
ctest --preset release -j2 --output-on-failure "$@"
