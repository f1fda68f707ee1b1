# Sourced by the benchmark drivers that compare with PyTorch (run_nn_bench.sh,
# run_sprinql_perf.sh): checks that Debian's python3-torch is there and makes
# OpenBLAS the BLAS it loads (through update-alternatives when it is not).
torch_env_check() {
  local py=$1 log=$2
  if ! "$py" -c "import torch" 2>/dev/null; then
    "$log" "python3-torch is missing: apt-get install -y python3-torch libopenblas0-pthread"
    return 1
  fi
  local arch=x86_64-linux-gnu dir lib want cur
  dir=/usr/lib/$arch/openblas-pthread
  for lib in libblas.so.3 liblapack.so.3; do
    want="$dir/$lib"
    [ -e "$want" ] || { "$log" "$want is missing: apt-get install -y libopenblas0-pthread"; return 1; }
    cur="$(update-alternatives --query "$lib-$arch" 2>/dev/null | sed -n 's/^Value: //p')"
    if [ "$cur" != "$want" ]; then
      "$log" "selecting OpenBLAS for $lib (was: ${cur:-none})"
      update-alternatives --set "$lib-$arch" "$want" >&2
    fi
  done
}
