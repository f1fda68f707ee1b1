#!/usr/bin/env bash
# THE main-job command: installs what is missing, builds only the library and the `lfd`
# tool (release preset), then runs `lfd quickstart`: record imperfect demonstrations of a
# built-in task at two quality levels, train behavior cloning, evaluate, print a table.
#
#   scripts/quickstart.sh [extra arguments for `lfd quickstart`]
#
# Works from any directory. Build tree: build/release.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

"$root/scripts/bootstrap.sh"
echo "quickstart.sh: building lfd and lfd_cli (build/release) ..." >&2
cmake --preset release > /dev/null
cmake --build --preset release --target lfd lfd_cli > /dev/null
exec "$root/build/release/bin/lfd" quickstart "$@"
