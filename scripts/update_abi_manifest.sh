#!/usr/bin/env bash
# Records the ABI of a built liblfd.so as the new reference, for deliberate ABI changes:
#   tests/abi/liblfd.abi      the abidw baseline that tests/abi's abidiff test compares with
# (tests/abi/liblfd.symbols is generated from lfd.h by scripts/gen_api.py; this script
# refuses a library whose exports differ from it.)
#
#   scripts/update_abi_manifest.sh [BUILD_DIR]     (default: build/release)
#
# Builds the `lfd` target in BUILD_DIR first (configuring the release preset if BUILD_DIR
# is build/release and not configured yet). Refuses to record a library that exports
# anything but lfd_* symbols. Review `git diff tests/abi/` before committing: a removed or
# changed symbol breaks every host built against the previous release.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build=${1:-build/release}

if [[ ! -f $build/CMakeCache.txt ]]; then
  if [[ $build == build/release ]]; then
    cmake --preset release > /dev/null
  else
    echo "update_abi_manifest.sh: $build is not a configured build directory" >&2
    exit 2
  fi
fi
cmake --build "$build" --target lfd -j2 > /dev/null
lib=$build/lib/liblfd.so
if [[ ! -f $lib ]]; then
  echo "update_abi_manifest.sh: $lib was not built" >&2
  exit 1
fi

symbols=$(nm -D --defined-only "$lib" | awk '$2 != "A" { sub(/@.*/, "", $3); print $3 }' |
          LC_ALL=C sort -u)
leaks=$(grep -v -E '^lfd_[a-z0-9_]+$' <<< "$symbols" || true)
if [[ -n $leaks ]]; then
  echo "update_abi_manifest.sh: $lib exports symbols that are not lfd_*; fix the version" >&2
  echo "script (sdk/capi/liblfd.map) instead of recording them:" >&2
  sed 's/^/  /' <<< "$leaks" >&2
  exit 1
fi
sections=$(readelf -S --wide "$lib")
if ! grep -q '[.]debug_info' <<< "$sections"; then
  echo "update_abi_manifest.sh: $lib has no DWARF; abidw needs it to describe types" >&2
  exit 1
fi

if [[ $symbols != "$(LC_ALL=C sort -u tests/abi/liblfd.symbols)" ]]; then
  echo "update_abi_manifest.sh: $lib exports other symbols than tests/abi/liblfd.symbols" >&2
  echo "(generated from lfd.h): run scripts/gen_api.py and rebuild" >&2
  diff <(printf '%s\n' "$symbols") <(LC_ALL=C sort -u tests/abi/liblfd.symbols) >&2 || true
  exit 1
fi
abidw --exported-interfaces-only --headers-dir include/lfd --drop-private-types --no-show-locs \
  --no-corpus-path --no-comp-dir-path --type-id-style hash --out-file tests/abi/liblfd.abi "$lib"
# Translation-unit paths are informational (abidiff ignores them): keep them repo-relative.
sed -i "s|path='$root/|path='|g" tests/abi/liblfd.abi
echo "update_abi_manifest.sh: recorded the abidw baseline tests/abi/liblfd.abi of" \
  "$(wc -l < tests/abi/liblfd.symbols) symbols (from $lib)"
git -C "$root" --no-pager diff --stat -- tests/abi/liblfd.symbols tests/abi/liblfd.abi 2> /dev/null || true
