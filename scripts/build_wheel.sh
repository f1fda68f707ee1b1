#!/usr/bin/env bash
# Builds the Python wheel of lfd: the ctypes package with liblfd, its adapters
# (liblfd_mujoco, liblfd_bullet) and liblfd_interop inside, so that after
#   python3 -m pip install --no-build-isolation dist/lfd-*.whl
# `import lfd` works with no environment variable. Machines here reach no
# Python package index, so the wheel is built from Debian's python3-setuptools
# and python3-wheel without build isolation.
#
#   scripts/build_wheel.sh [OUT_DIR]          (default: dist/ of the checkout)
#   LFD_WHEEL_BUILD_DIR=DIR                   CMake build tree (default: build/wheel)
#   LFD_WHEEL_CONFIGURE=0                     use that tree as it is configured (the tests
#                                             reuse the release tree this way)
#
# The version is CMake's (project(lfd VERSION ...)), the one source of it. The
# source tree is left as it was: the package is staged in a temporary
# directory, built there, and only the .whl is written to OUT_DIR.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=$(mkdir -p "${1:-$root/dist}" && cd "${1:-$root/dist}" && pwd)
build="${LFD_WHEEL_BUILD_DIR:-$root/build/wheel}"
python=${PYTHON:-/usr/bin/python3}
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT

version=$(sed -n 's/^project(lfd VERSION \([0-9.]*\).*/\1/p' "$root/CMakeLists.txt")
[[ -n $version ]] || { echo "build_wheel: no version in CMakeLists.txt" >&2; exit 1; }

echo "build_wheel: building lfd $version in $build" >&2
if [[ ${LFD_WHEEL_CONFIGURE:-1} != 0 ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLFD_BUILD_TESTS=OFF \
    -DLFD_BUILD_BENCH=OFF -DLFD_REQUIRE_ADAPTERS=ON > /dev/null
fi
cmake --build "$build" -j"$(nproc)" --target lfd lfd_mujoco lfd_bullet lfd_interop > /dev/null
# Installed copies: their RPATH is $ORIGIN, with no path of this machine.
cmake --install "$build" --prefix "$stage/prefix" > /dev/null

cp -r "$root/bindings/python/lfd" "$stage/lfd"
find "$stage/lfd" -name '__pycache__' -prune -exec rm -rf {} +
for lib in lfd lfd_mujoco lfd_bullet lfd_interop; do
  src=$(find "$stage/prefix" -name "lib$lib.so.$version" -print -quit)
  [[ -n $src ]] || { echo "build_wheel: lib$lib.so.$version was not built" >&2; exit 1; }
  cp "$src" "$stage/lfd/lib$lib.so.1"  # the SONAME the loaders ask for
done
cat > "$stage/pyproject.toml" <<TOML
[build-system]
requires = ["setuptools>=61", "wheel"]
build-backend = "setuptools.build_meta"

[project]
name = "lfd"
version = "$version"
description = "Learning control policies from imperfect demonstrations (liblfd and its ctypes binding)"
requires-python = ">=3.8"
optional-dependencies = { numpy = ["numpy"] }

[tool.setuptools]
packages = ["lfd"]

[tool.setuptools.package-data]
lfd = ["*.so.1"]
TOML
# A wheel that holds native libraries is tagged for this platform.
cat > "$stage/setup.py" <<'PY'
from setuptools import setup
from setuptools.dist import Distribution


class BinaryDistribution(Distribution):
    def has_ext_modules(self):
        return True


setup(distclass=BinaryDistribution)
PY
(cd "$stage" && "$python" -m pip wheel --no-build-isolation --no-deps -q -w "$out" .)
ls "$out"/lfd-"$version"-*.whl
