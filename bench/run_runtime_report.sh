#!/usr/bin/env bash
# liblfd_runtime.so beside liblfd.so: file size (as built, with the DWARF the
# ABI tests need in liblfd's C layer, and stripped), text/data/bss, exported
# calls and `ldd`. Writes docs/results/runtime.md; never edit that file by hand.
#   bench/run_runtime_report.sh [BUILD_DIR]     (default build/release)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/release}"
OUT="$ROOT/docs/results/runtime.md"
cmake --build "$BUILD" --target lfd lfd_runtime -j"$(nproc)" >/dev/null
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
row() {  # name path
  local lib stripped="$TMP/$1.stripped"
  lib="$(readlink -f "$2")"
  strip --strip-unneeded -o "$stripped" "$lib"
  read -r text data bss _ < <(size "$lib" | tail -1)
  local exports
  exports=$(nm -D --defined-only "$lib" | awk '$2 == "T" || $2 == "W"' | wc -l)
  printf '| `%s` | %s | %s | %s | %s | %s | %s |\n' "$(basename "$(readlink -f "$lib")")" \
    "$(stat -c %s "$lib")" "$(stat -c %s "$stripped")" "$text" "$data" "$bss" "$exports"
}
deps() {  # path
  ldd "$1" | sed -E 's/ \(0x[0-9a-f]+\)//; s/^[[:space:]]+//' | sed 's/^/    /'
}
FULL="$BUILD/lib/liblfd.so.1"
RT="$BUILD/lib/liblfd_runtime.so.1"
{
  echo "# The policy runtime: liblfd_runtime.so beside liblfd.so"
  echo
  echo "Written by \`bench/run_runtime_report.sh\` ($(date -u +%Y-%m-%d), commit $(git -C "$ROOT" rev-parse --short HEAD), $(uname -m), $(c++ --version | head -1))."
  echo
  echo "liblfd_runtime.so serves the policy calls only (lfd.h, \"The policy runtime\"): load, act, act_batch, info, metadata. Sizes in bytes; 'stripped' is \`strip --strip-unneeded\` of the built file; text, data and bss from \`size\`; exports are the defined functions of the dynamic symbol table."
  echo
  echo "| library | file | stripped | text | data | bss | exported calls |"
  echo "|---|---|---|---|---|---|---|"
  row liblfd "$FULL"
  row liblfd_runtime "$RT"
  echo
  echo "\`ldd\` of liblfd.so:"
  echo
  deps "$FULL"
  echo
  echo "\`ldd\` of liblfd_runtime.so:"
  echo
  deps "$RT"
  echo
  echo "That the same policy acts bit for bit alike through both libraries (a BC policy and a VINS policy, whose actions come from the vins_shoot procedure) is ctest's \`abi.runtime_acts_as_liblfd\` (tests/abi/runtime_test.c)."
} > "$OUT"
echo "wrote $OUT" >&2
