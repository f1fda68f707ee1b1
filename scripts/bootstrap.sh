#!/usr/bin/env bash
# Installs every Debian 12 package that building lfd and running its tests need.
#
#   scripts/bootstrap.sh           build + tests + CI (sanitizers, fuzzing, ABI checks)
#   scripts/bootstrap.sh --bench   also what only the benchmarks need (PyTorch, OpenBLAS)
#
# Idempotent and quiet: when everything is installed it prints nothing and runs no apt
# command at all; otherwise it runs `apt-get update` once and installs only what is
# missing. Works as root, or through sudo when it is available.
set -euo pipefail

usage() {
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
}

bench=0
for arg in "$@"; do
  case "$arg" in
    --bench) bench=1 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "bootstrap.sh: unknown option '$arg' (expected --bench or --help)" >&2; exit 2 ;;
  esac
done

packages=(
  # toolchain
  cmake g++ make pkg-config binutils
  # libraries the SDK and its tools build against
  libeigen3-dev libflatbuffers-dev flatbuffers-compiler libcli11-dev nlohmann-json3-dev
  # dataset import/export (liblfd_interop)
  libhdf5-dev zlib1g-dev
  # simulator adapters
  # (libqhull-dev: Debian's mujoco CMake target names /usr/include/libqhull_r)
  libmujoco-dev libqhull-dev libbullet-dev
  # rendering (lfd_env_render): MuJoCo's renderer on an EGL context with no display -- the
  # EGL headers (build), glvnd's libEGL, Mesa's EGL and its software driver (llvmpipe)
  libegl-dev libegl1 libegl-mesa0 libgl1-mesa-dri
  # scale-out (liblfd_mpi, `lfd train --mpi`, the mpirun tests): Open MPI
  libopenmpi-dev openmpi-bin
  # videos (lfd eval --video pipes frames to ffmpeg; the tests check them with ffprobe)
  ffmpeg
  # tests and benchmarks harness
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # ABI checks (abidw/abidiff)
  abigail-tools
  # fuzzing (libFuzzer runtime) and sanitizer symbolization
  clang-14 libclang-rt-14-dev llvm-14
  # Python binding tests (Debian's /usr/bin/python3)
  python3 python3-numpy
  # interop tests write files in each project's layout with h5py
  python3-h5py
  # the wheel test (scripts/build_wheel.sh into a fresh venv, no package index)
  python3-venv python3-pip python3-setuptools python3-wheel
  # ONNX export tests: the model checker and a runtime lfd did not write (tests/python/test_onnx.py)
  python3-onnx python3-opencv
)
if [[ $bench == 1 ]]; then
  # Benchmarks compare against PyTorch given a fast BLAS; tests and CI never need these.
  packages+=(python3-torch libopenblas0-pthread)
  # bench/run_env_bench.sh compares with MuJoCo's own testspeed sample.
  packages+=(libmujoco-samples)
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  if [[ $status != installed ]]; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} == 0 ]]; then
  exit 0
fi

if [[ $(id -u) == 0 ]]; then
  as_root=()
elif command -v sudo > /dev/null 2>&1; then
  as_root=(sudo)
else
  echo "bootstrap.sh: missing Debian packages: ${missing[*]}" >&2
  echo "bootstrap.sh: not root and sudo is not available; install them as root:" >&2
  echo "  apt-get update && apt-get install -y ${missing[*]}" >&2
  exit 1
fi

echo "bootstrap.sh: installing ${missing[*]}"
apt=("${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get)
"${apt[@]}" update -qq
"${apt[@]}" install -y -qq --no-install-recommends "${missing[@]}"
