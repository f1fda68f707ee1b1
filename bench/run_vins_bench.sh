#!/usr/bin/env bash
# The VINS results (docs/results/vins.md), in the shape of the paper's
# Table 1 (VINS against BC: reach 10, pick and push 100 and 200
# demonstrations) and Table 2 (ablations on pick and push: without BC, with
# the oracle model with and without BC, without negative sampling). Every
# run trains `vins` with its defaults and the task's fields and acting alpha
# (bench/vins_common.sh) on its own dataset; 5 seeds; 500 evaluation
# episodes per run and variant, except the oracle variants (ORACLE_EPISODES,
# every candidate is simulated). Never edit the output by hand: re-run this.
#   bench/run_vins_bench.sh [BUILD_DIR] (default build/bench)
#   SEEDS="0 1 2 3 4" JOBS=2 EPISODES=500 ORACLE_EPISODES=100 (defaults)
#   CELLS="push:100 pick_and_place:100 reach:10 push:200 pick_and_place:200"
#   TUNED="pick_and_place:100:steps=10000,alpha=0.05" (cells rerun with a
#   task's own settings, bc and vins only; TUNED="" for none)
#   Runs are kept in RUNS_DIR (default BUILD_DIR/vins_runs/table) and not
#   rerun while they exist; the table covers every run there.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
SEEDS="${SEEDS:-0 1 2 3 4}"
JOBS="${JOBS:-2}"
EPISODES="${EPISODES:-500}"
ORACLE_EPISODES="${ORACLE_EPISODES:-100}"
CELLS="${CELLS:-push:100 pick_and_place:100 reach:10 push:200 pick_and_place:200}"
# TASK:N:key=value,... (docs/results/vins_sweep.md's best pick cell)
TUNED="${TUNED:-pick_and_place:100:steps=10000,alpha=0.05}"
OUT="$ROOT/docs/results/vins.md"
# shellcheck source=bench/vins_common.sh
. "$ROOT/bench/vins_common.sh"
vins_setup "$BUILD" table

jobs_file="$RUNS_DIR/jobs.txt"
: >"$jobs_file"
for cell in $CELLS; do
  task="${cell%%:*}"
  n="${cell##*:}"
  variants="bc,vins,no_bc,oracle,oracle_no_bc,no_ns"
  [ "$task" = reach ] && variants="bc,vins"
  for s in $SEEDS; do
    out="$RUNS_DIR/${task}_${n}_seed$s.jsonl"
    [ -s "$out" ] && continue
    demos="$(demos_file "$BUILD" "$DEMOS_DIR" "$task" "$n" "$s")"
    cargs=""
    for kv in $(task_fields "$task") "alpha=$(task_alpha "$task")"; do cargs+=" --config $kv"; done
    echo "$BUILD/bench/vins_bench --env '$(task_env "$task")' --demos $demos --seed $s" \
      "--episodes $EPISODES --oracle-episodes $ORACLE_EPISODES --no-bc-alpha 1" \
      "--variants $variants $cargs > $out.tmp && mv $out.tmp $out" >>"$jobs_file"
  done
done
# Per-task settings: a cell run again with the sweep's best settings for its
# task (bc and vins only), reported apart from the shared-default tables.
for cell in $TUNED; do
  task="${cell%%:*}"
  rest="${cell#*:}"
  n="${rest%%:*}"
  kvs="${rest#*:}"
  for s in $SEEDS; do
    out="$RUNS_DIR/${task}_${n}_tuned_seed$s.jsonl"
    [ -s "$out" ] && continue
    demos="$(demos_file "$BUILD" "$DEMOS_DIR" "$task" "$n" "$s")"
    cargs=""
    for kv in $(task_fields "$task") ${kvs//,/ }; do cargs+=" --config $kv"; done
    echo "$BUILD/bench/vins_bench --env '$(task_env "$task")' --demos $demos --seed $s" \
      "--episodes $EPISODES --variants bc,vins $cargs" \
      "| sed 's/^{/{\"setting\":\"$kvs\",/' > $out.tmp && mv $out.tmp $out" >>"$jobs_file"
  done
done
run_jobs run_vins_bench "$jobs_file"
cat "$RUNS_DIR"/*.jsonl | /usr/bin/python3 "$ROOT/bench/vins_report.py" table \
  --commit "$(git -C "$ROOT" rev-parse --short HEAD)" >"$OUT"
echo "wrote $OUT" >&2
