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
  # Outside a git checkout (or without git) the runs say "unknown" and "false".
  COMMIT="$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  CLEAN=false
  if git -C "$ROOT" rev-parse --git-dir >/dev/null 2>&1 &&
    test -z "$(git -C "$ROOT" status --porcelain --untracked-files=no 2>/dev/null)"; then
    CLEAN=true
  fi
}

# table_run OUT LABEL FIELDS ARG...: one raw run. capi_offline_bench ARG... writes
# OUT.tmp; bench/annotate_run.py adds FIELDS (space-separated key=value), the
# commit, the tree state, the load and the CPU, and moves it to OUT; prints
# "done LABEL: return ...". A run that fails leaves no OUT (prints "failed
# LABEL", returns 1); a killed one leaves only its checkpoint, from which the
# next invocation resumes. Drivers export it with their run_one.
table_run() {
  local out=$1 label=$2 fields=$3 load0 summary
  shift 3
  load0="$(cut -d' ' -f1 /proc/loadavg)"
  if ! "$RUN" "$@" >"$out.tmp"; then
    echo "failed $label" >&2
    rm -f "$out.tmp"
    return 1
  fi
  # shellcheck disable=SC2086
  summary="$(/usr/bin/python3 "$ROOT/bench/annotate_run.py" "$out.tmp" "$out" "$load0" \
    "$COMMIT" "$CLEAN" $fields)"
  rm -f "$out.tmp"
  echo "done $label: $summary"
}

# table_references TASK ENV LEVELS EPISODES: RAW/TASK/references.json, the
# per-level returns of `lfd demos generate --env ENV --levels LEVELS` over
# EPISODES episodes each from seed 555555 (apart from every training and
# evaluation seed); made once.
table_references() {
  local task=$1 env=$2 levels=$3 episodes=$4 out="$RAW/$1/references.json"
  [ -f "$out" ] && return
  mkdir -p "$RAW/$task"
  "$LFD" demos generate --env "$env" --levels "$levels" --episodes "$episodes" --seed 555555 \
    -o "$WORK/ref_$task.lfdd" --force >/dev/null
  "$LFD" demos stats "$WORK/ref_$task.lfdd" --json >"$out.tmp"
  mv "$out.tmp" "$out"
}
