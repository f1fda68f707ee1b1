#!/usr/bin/env bash
# VINS+RL (the paper's Algorithm 3, learner `vins_rl`) against PPO
# initialized from BC (`ppo` with bc_init_steps), on mujoco:push with 100
# demonstrations (the datasets of bench/run_vins_bench.sh), through the
# `lfd train` CLI with learning curves (success of 100 evaluation episodes
# every 10000 env steps). VINS+RL runs with the paper's acting option 2
# (candidates around 0, alpha 1: `vins_rl_zero`) and with candidates around
# the BC action (`vins_rl_bc`, push's alpha of bench/vins_common.sh). Writes
# docs/results/vins_rl.md and docs/results/vins_rl_push.svg (never edit
# them by hand: re-run this).
#   bench/run_vins_rl_bench.sh [BUILD_DIR] (default build/bench)
#   SEEDS="0 1" STEPS=100000 JOBS=2 METHODS="vins_rl_zero vins_rl_bc ppo_bc" (defaults)
#   Runs are kept in RUNS_DIR (default BUILD_DIR/vins_runs/rl) and not rerun
#   while they exist.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
SEEDS="${SEEDS:-0 1}"
STEPS="${STEPS:-100000}"
JOBS="${JOBS:-2}"
METHODS="${METHODS:-vins_rl_zero vins_rl_bc ppo_bc}"
OUT="$ROOT/docs/results/vins_rl.md"
SVG="$ROOT/docs/results/vins_rl_push.svg"
# shellcheck source=bench/vins_common.sh
. "$ROOT/bench/vins_common.sh"
vins_setup "$BUILD" rl
LFD="$BUILD/bin/lfd"
CURVE="eval_every=10000 eval_episodes=100 eval_seed=1000000"

method_args() {
  local vins=""
  for kv in $(task_fields push); do vins+=" vins_$kv"; done
  case "$1" in
    vins_rl_zero) echo "--algo vins_rl --config option=zero --config vins_alpha=1 $(cfgs $vins)" ;;
    vins_rl_bc) echo "--algo vins_rl --config option=bc --config vins_alpha=$(task_alpha push) $(cfgs $vins)" ;;
    # BC into PPO's own actor (3 x 256 ReLU as VINS's BC), exploration std
    # 0.2 (the demonstrations' noise), gamma 0.98 (Fetch HER's horizon).
    ppo_bc) echo "--algo ppo $(cfgs bc_init_steps=5000 hidden=256,256,256 activation=relu \
                   log_std_init=-1.6 gamma=0.98 lr=0.0001)" ;;
    *) echo "run_vins_rl_bench: unknown method $1" >&2; exit 2 ;;
  esac
}
cfgs() { for kv in "$@"; do printf -- ' --config %s' "$kv"; done; }

jobs_file="$RUNS_DIR/jobs.txt"
: >"$jobs_file"
for m in $METHODS; do
  for s in $SEEDS; do
    run="$RUNS_DIR/${m}_seed$s"
    [ -s "$run.csv" ] && [ -f "$run.lfdp" ] && continue
    demos="$(demos_file "$BUILD" "$DEMOS_DIR" push 100 "$s")"
    echo "LD_LIBRARY_PATH='$BUILD/lib' '$LFD' train $(method_args "$m") $(cfgs $CURVE)" \
      "--config steps=$STEPS --config seed=$s --config curve_file=$run.csv.tmp --demos $demos" \
      "--env '$(task_env push)' --steps 0 --eval-episodes 0 -o $run.lfdp --force" \
      "> $run.log 2>&1 && mv $run.csv.tmp $run.csv" >>"$jobs_file"
  done
done
run_jobs run_vins_rl_bench "$jobs_file"
curves=()
for m in $METHODS; do for s in $SEEDS; do curves+=("$RUNS_DIR/${m}_seed$s.csv"); done; done
LD_LIBRARY_PATH="$BUILD/lib" "$LFD" plot "${curves[@]}" -o "$SVG" --y eval_success --force \
  --title "push, 100 demonstrations: VINS+RL and PPO from BC" >/dev/null
/usr/bin/python3 "$ROOT/bench/vins_report.py" curves --commit "$(git -C "$ROOT" rev-parse --short HEAD)" \
  --table-runs "$BUILD/vins_runs/table" "${curves[@]}" </dev/null >"$OUT"
echo "wrote $OUT and $SVG" >&2
