#!/usr/bin/env bash
# The installed SDK as a user gets it: `cmake --install` into a prefix, the
# prefix moved elsewhere, then
#   1. a CMake project with find_package(lfd COMPONENTS mujoco) builds and runs
#      (lfd::lfd, lfd::mujoco, lfd::runtime; adapters and liblfd_interop found
#      beside the moved liblfd);
#   2. the same host built with pkg-config (lfd.pc, lfd-runtime.pc) runs;
#   3. no installed binary holds a path of the build tree or the checkout;
#   4. the moved CLI finds its experts (share/lfd/experts beside bin/).
#
#   relocated_install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "relocated_install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/first" > "$work/install.log" ||
  { cat "$work/install.log" >&2; fail "cmake --install failed"; }
mv "$work/first" "$work/moved"
prefix="$work/moved"
unset LFD_ADAPTER_PATH LFD_EXPERTS_DIR LFD_LIBRARY

# 1. find_package
cmake -S "$source/tests/install/consumer" -B "$work/cmake_build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; fail "find_package(lfd) failed"; }
cmake --build "$work/cmake_build" > "$work/build.log" 2>&1 ||
  { cat "$work/build.log" >&2; fail "the find_package consumer did not build"; }
"$work/cmake_build/consumer" "$work/a.csv" || fail "the find_package consumer failed"
policy=$(ls "$prefix"/share/lfd/experts/*.lfdp | head -n 1)
"$work/cmake_build/runtime_consumer" "$policy" || fail "the lfd::runtime consumer failed"

# 2. pkg-config
libdir=$(PKG_CONFIG_PATH= PKG_CONFIG_LIBDIR="$(dirname "$(find "$prefix" -name lfd.pc)")" \
  pkg-config --variable=libdir lfd)
[[ $(cd "$libdir" && pwd) == "$prefix"/* ]] || fail "pkg-config's libdir $libdir is not in $prefix"
pc() { PKG_CONFIG_PATH= PKG_CONFIG_LIBDIR="$(dirname "$(find "$prefix" -name lfd.pc)")" pkg-config "$@"; }
# shellcheck disable=SC2046
cc -std=c99 -o "$work/pc_consumer" "$source/tests/install/consumer/consumer.c" \
  $(pc --cflags --libs lfd) -Wl,-rpath,"$libdir" || fail "the pkg-config consumer did not build"
"$work/pc_consumer" "$work/b.csv" || fail "the pkg-config consumer failed"
# shellcheck disable=SC2046
cc -std=c99 -o "$work/pc_runtime" "$source/tests/install/consumer/runtime_consumer.c" \
  $(pc --cflags --libs lfd-runtime) -Wl,-rpath,"$libdir" || fail "lfd-runtime.pc did not build"
"$work/pc_runtime" "$policy" || fail "the lfd-runtime pkg-config consumer failed"

# 3. no compiled-in path
for f in "$prefix"/bin/* "$prefix"/lib*/*.so* "$prefix"/lib*/*/*.so*; do
  [[ -f $f ]] || continue
  if grep -q -a -F -e "$build" -e "$source" "$f"; then
    fail "$f holds a path of the build tree or the checkout: $(strings "$f" | grep -F -e "$build" -e "$source" | head -n 3)"
  fi
done

# 4. the moved CLI's experts
out=$("$prefix/bin/lfd" expert list)
echo "$out" | head -n 1 | grep -q -F "$prefix/bin/../share/lfd/experts" ||
  fail "the moved lfd looks for experts elsewhere: $(echo "$out" | head -n 1)"
echo "$out" | grep -E '^mujoco:hopper ' | grep -q -v scripted ||
  fail "the moved lfd does not see the hopper expert snapshot"
echo "relocated_install_test: ok ($prefix)"
