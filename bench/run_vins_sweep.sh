#!/usr/bin/env bash
# The sweep that fixes the defaults of the VINS hyperparameters the paper
# leaves open (docs/learners/vins.md): on push and pick_and_place with 100
# demonstrations, 2 seeds (own datasets), 200 evaluation episodes from seed
# 2000000 (not the results' 1000000). One base run per task and seed is
# evaluated after 2500..20000 VINS steps with every alpha and k (acting
# settings need no retraining), one more after 1000..2500 steps; on push,
# each training setting (mu, lambda, rho, tau, batch) is then varied one at
# a time from the base. Writes
# docs/results/vins_sweep.md (never edit it by hand: re-run this).
#   bench/run_vins_sweep.sh [BUILD_DIR] (default build/bench)
#   SEEDS="0 1" JOBS=2 EPISODES=200 (defaults); runs are kept in
#   RUNS_DIR (default BUILD_DIR/vins_runs/sweep) and not rerun while they exist.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
SEEDS="${SEEDS:-0 1}"
JOBS="${JOBS:-2}"
EPISODES="${EPISODES:-200}"
OUT="$ROOT/docs/results/vins_sweep.md"
# shellcheck source=bench/vins_common.sh
. "$ROOT/bench/vins_common.sh"
vins_setup "$BUILD" sweep

# name task "config..." "bench args..."
points=(
  "base|push||--eval-at 2500,5000,10000,20000 --alphas 0.05,0.1,0.2,0.3 --ks 16,64,256"
  "short|push||--eval-at 1000,1500,2500 --alphas 0.1,0.2,0.3"
  "short|pick_and_place||--eval-at 1000,1500,2500 --alphas 0.1,0.2,0.3"
  "mu=0.1|push|mu=0.1|--eval-at 2500,5000 --alphas 0.1,0.2"
  "mu=10|push|mu=10|--eval-at 2500,5000 --alphas 0.1,0.2"
  "ns_lambda=1|push|ns_lambda=1|--eval-at 2500,5000 --alphas 0.1,0.2"
  "ns_lambda=100|push|ns_lambda=100|--eval-at 2500,5000 --alphas 0.1,0.2"
  "rho=0.02|push|rho=0.02|--eval-at 2500,5000 --alphas 0.1,0.2"
  "rho=0.5|push|rho=0.5|--eval-at 2500,5000 --alphas 0.1,0.2"
  "tau=0.02|push|tau=0.02|--eval-at 2500,5000 --alphas 0.1,0.2"
  "batch_size=128|push|batch_size=128|--eval-at 2500,5000 --alphas 0.1,0.2"
  "base|pick_and_place||--eval-at 2500,5000,10000,20000 --alphas 0.05,0.1,0.2,0.3 --ks 16,64,256"
)
# The base of the sweep (the learner's defaults before it).
BASE="mu=1 ns_lambda=10 rho=0.1 tau=0.005 batch_size=256 k=64"

jobs_file="$RUNS_DIR/jobs.txt"
: >"$jobs_file"
for p in "${points[@]}"; do
  IFS='|' read -r name task cfg args <<<"$p"
  for s in $SEEDS; do
    out="$RUNS_DIR/${task}_${name}_seed$s.jsonl"
    [ -s "$out" ] && continue
    demos="$(demos_file "$BUILD" "$DEMOS_DIR" "$task" 100 "$s")"
    cargs=""
    for kv in $BASE $(task_fields "$task") $cfg; do cargs+=" --config $kv"; done
    echo "$BUILD/bench/vins_bench --env '$(task_env "$task")' --demos $demos --seed $s" \
      "--episodes $EPISODES --eval-seed 2000000 --variants bc,vins $args $cargs" \
      "| sed 's/^{/{\"point\":\"$name\",/' > $out.tmp && mv $out.tmp $out" >>"$jobs_file"
  done
done
run_jobs run_vins_sweep "$jobs_file"
cat "$RUNS_DIR"/*.jsonl | /usr/bin/python3 "$ROOT/bench/vins_report.py" sweep \
  --base "$BASE" --commit "$(git -C "$ROOT" rev-parse --short HEAD)" >"$OUT"
echo "wrote $OUT" >&2
