# Sourced by the results-table drivers (bench/run_{irpo,softguide,sprinql}_bench.sh):
# table_setup TARGET... makes RAW and WORK, builds the targets in BUILD (unless
# REPORT_ONLY=1 or SKIP_BUILD=1) and sets LFD (the CLI), RUN (capi_offline_bench),
# COMMIT (HEAD, short) and CLEAN (whether tracked files are unmodified), which
# every raw run records through bench/annotate_run.py.
table_setup() {
  mkdir -p "$RAW" "$WORK"
  if [ "${REPORT_ONLY:-0}" != 1 ] && [ "${SKIP_BUILD:-0}" != 1 ]; then
    cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$BUILD" -j"$(nproc)" --target "$@" >/dev/null
  fi
  LFD="$BUILD/bin/lfd"
  RUN="$BUILD/bench/capi_offline_bench"
  COMMIT="$(git -C "$ROOT" rev-parse --short HEAD)"
  CLEAN="$(test -z "$(git -C "$ROOT" status --porcelain --untracked-files=no)" && echo true || echo false)"
}
