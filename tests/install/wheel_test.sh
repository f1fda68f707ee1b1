#!/usr/bin/env bash
# The Python wheel (scripts/build_wheel.sh) as a user installs it: into a fresh
# virtual environment (Debian's python3 with its site packages, no index), then
# `import lfd` with no environment variable runs a MuJoCo task, imports a
# dataset (liblfd_interop) and reports CMake's version; the checkout is left
# as it was.
#
#   wheel_test.sh SOURCE_DIR BUILD_DIR        (a configured release tree, used as it is)
set -euo pipefail
source=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "wheel_test: $*" >&2; exit 1; }
before=$(git -C "$source" status --porcelain --untracked-files=all -- bindings 2>/dev/null || true)

LFD_WHEEL_CONFIGURE=0 LFD_WHEEL_BUILD_DIR="$2" "$source/scripts/build_wheel.sh" "$work/dist" > "$work/wheel.log" 2>&1 ||
  { cat "$work/wheel.log" >&2; fail "build_wheel.sh failed"; }
wheel=$(ls "$work"/dist/lfd-*.whl)
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
"$work/venv/bin/python" -m pip install -q --no-build-isolation --no-deps --no-index "$wheel" ||
  fail "pip install $wheel failed"
version=$(sed -n 's/^project(lfd VERSION \([0-9.]*\).*/\1/p' "$source/CMakeLists.txt")
cd "$work"  # not the checkout: the package must come from the venv
env -u LFD_LIBRARY -u LFD_ADAPTER_PATH -u PYTHONPATH "$work/venv/bin/python" - "$version" <<'PY' ||
import os, sys
import lfd
want = sys.argv[1]
assert lfd.__version__ == want, (lfd.__version__, want)
assert lfd.version_string() == want, (lfd.version_string(), want)
assert os.path.dirname(lfd.library_path()) == os.path.dirname(lfd.__file__), lfd.library_path()
env = lfd.Env("mujoco:hopper")
obs = env.reset(1)
assert len(obs) == 11
ds = lfd.Dataset.for_env(env)
ds.add_episode([obs, obs], [[0.0, 0.0, 0.0]], [1.0])
path = os.path.join(os.getcwd(), "d.csv")
ds.to_file(path, "csv")
assert len(lfd.Dataset.from_file(path)) == 1
print("wheel ok:", lfd.__version__, lfd.library_path())
PY
  fail "the installed package does not work"
after=$(git -C "$source" status --porcelain --untracked-files=all -- bindings 2>/dev/null || true)
[[ $before == "$after" ]] || fail "building the wheel changed the checkout: $after"
echo "wheel_test: ok"
