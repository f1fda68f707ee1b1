#!/usr/bin/env bash
# IRPO against its baselines on imperfect demonstrations (docs/results/irpo.md).
#
#   bench/run_irpo_bench.sh [BUILD_DIR]        (default build/bench)
#   PARTS="main ablations lambda k4 warm" (default) picks the parts (k4: IRPO with 4
#   iterations, for the per-iteration curves of iterations 1-4; warm: IRPO with
#   clone_from=best, lfd's option); JOBS=2 runs two at
#   a time; STEPS=400000 is every RL method's env-step budget; TASKS_MAIN /
#   TASKS_ABL / TASKS_LAMBDA and SEEDS_MAIN / SEEDS_OTHER narrow a run;
#   REPORT_ONLY=1 only rewrites the table; SKIP_BUILD=1 uses BUILD_DIR as it is; RAW, OUT and WORK move the raw
#   results, the table and the scratch (datasets, checkpoints) elsewhere (a
#   smoke run: STEPS=8192 TASKS_MAIN=reach SEEDS_MAIN=0 PARTS=main with RAW,
#   OUT and WORK under /tmp).
#
# Per task and seed: one imperfect dataset from `lfd demos generate` (an early
# PPO snapshot on the locomotion tasks, the scripted controller with action
# noise on the goal tasks; each seed its own episodes), then one run per method
# and seed through bench/capi_offline_bench (checkpointed every 20480 env
# steps: an interrupted table resumes where it stopped; finished runs are
# skipped). Raw per-run results (JSON with the commit and IRPO's iteration
# table) and learning curves are kept in docs/results/raw/irpo/;
# bench/irpo_report.py writes the tables.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
PARTS="${PARTS:-main ablations lambda k4 warm}"
JOBS="${JOBS:-2}"
STEPS="${STEPS:-400000}"
TASKS_MAIN="${TASKS_MAIN:-hopper halfcheetah reach push}"
TASKS_ABL="${TASKS_ABL:-reach push}"
TASKS_LAMBDA="${TASKS_LAMBDA:-hopper}"
TASKS_K4="${TASKS_K4:-hopper reach}"
SEEDS_MAIN="${SEEDS_MAIN:-0 1 2 3 4}"
SEEDS_OTHER="${SEEDS_OTHER:-0 1 2}"
ITERATIONS="${ITERATIONS:-3}"
RAW="${RAW:-$ROOT/docs/results/raw/irpo}"
OUT="${OUT:-$ROOT/docs/results/irpo.md}"
WORK="${WORK:-$BUILD/irpo_runs}"
# shellcheck source=bench/table_common.sh
source "$ROOT/bench/table_common.sh"
table_setup lfd lfd_cli lfd_mujoco bench_capi_offline_bench

# The demonstrations of each task: clearly imperfect (docs/results/irpo.md
# reports their return and success against the expert's).
demo_source() {
  case "$1" in
    hopper) echo "expert@300000" ;;       # about 40% of the expert's return
    halfcheetah) echo "expert@100000" ;;  # about half
    # The scripted controller with epsilon-random actions: BC's mean action is
    # the expert's shrunk towards 0 (Gaussian noise would average away).
    reach) echo "expert+eps=0.9" ;;
    push) echo "expert+eps=0.5" ;;
    *) echo "run_irpo_bench: unknown task $1" >&2; exit 2 ;;
  esac
}
goal_task() { case "$1" in push | reach) return 0 ;; *) return 1 ;; esac; }
demo_episodes() { if goal_task "$1"; then echo 100; else echo 20; fi; }

dataset() {  # task seed -> path (generated once)
  local task=$1 seed=$2 out="$WORK/data/$1_s$2.lfdd"
  if [ ! -f "$out" ]; then
    mkdir -p "$WORK/data"
    "$LFD" demos generate --env "mujoco:$task" --levels "$(demo_source "$task")" \
      --episodes "$(demo_episodes "$task")" --seed $((1000 * seed + 7)) -o "$out.tmp" \
      --force >/dev/null
    mv "$out.tmp" "$out"
  fi
  echo "$out"
}

# The expert's and the demonstrations' references (50 episodes each, seeds
# apart from every training and evaluation seed).
references() { table_references "$1" "mujoco:$1" "expert,$(demo_source "$1")" 50; }

# Method -> learner and config. Every RL method spends STEPS env steps on the
# PPO engine with the same network and PPO keys; IRPO splits them over
# ITERATIONS iterations. Goal tasks keep the policy with the highest success
# rate (as the authors) and boost per goal; locomotion keeps the highest return
# and boosts globally (their starts differ only by reset noise).
task_keys() {
  if goal_task "$1"; then echo "--config select_by=success --config boost_scope=key"
  else echo "--config select_by=return --config boost_scope=global"; fi
}
method_args() {  # method task seed csv -> capi_offline_bench arguments (without --demos/--env)
  local m=$1 task=$2 seed=$3 csv=$4
  local rl="--algo irpo --config steps=$STEPS $(task_keys "$task") --config curve_file=$csv --config eval_every=$((STEPS / 20)) --config eval_episodes=5"
  local one="$rl --config iterations=1 --config boost_by=off"
  local it="$rl --config iterations=$ITERATIONS"
  case "$m" in
    bc) echo "--algo bc --config loss=gaussian_nll --config hidden=64,64 --config activation=tanh" ;;
    vpt) echo "$one --config kl_schedule=fixed" ;;
    tgrl) echo "$one --config kl_schedule=linear --config kl_coef_end=0" ;;
    proto) echo "$one --config kl_schedule=ema" ;;
    irpo) echo "$it" ;;
    irpo_noboost) echo "$it --config boost_by=off" ;;
    irpo_warm) echo "$it --config clone_from=best" ;;
    irpo_k4) echo "$rl --config iterations=4" ;;
    irpo_nof) echo "$it --config boost_by=none" ;;
    irpo_smooth) echo "$it --config boost_by=smoothness" ;;
    lambda_*) echo "$it --config kl_coef=${m#lambda_}" ;;
    *) echo "run_irpo_bench: unknown method $m" >&2; exit 2 ;;
  esac | sed "s/\$/ --config seed=$seed/"
}

run_one() {  # task method seed
  local task=$1 m=$2 seed=$3
  local out="$RAW/$task/${m}_s$seed.json"
  [ -f "$out" ] && return 0
  mkdir -p "$RAW/$task" "$WORK/ckpt"
  local data csv args
  data="$(dataset "$task" "$seed")"
  csv="$RAW/$task/${m}_s$seed.csv"
  args="$(method_args "$m" "$task" "$seed" "$csv")"
  # shellcheck disable=SC2086
  table_run "$out" "$task $m s$seed" "task=$task method=$m seed=$seed" $args --demos "$data" \
    --env "mujoco:$task" --episodes 30 --eval-seed 1000000 --label "$m" \
    --checkpoint "$WORK/ckpt/${task}_${m}_s$seed.lfdc" --checkpoint-every 20480
}
export -f run_one table_run dataset method_args task_keys demo_source demo_episodes goal_task
export ROOT RAW WORK LFD RUN STEPS COMMIT CLEAN ITERATIONS

jobs_file="$WORK/jobs.txt"
: >"$jobs_file"
add() {  # task method seeds...
  local task=$1 m=$2
  shift 2
  for s in "$@"; do echo "$task $m $s" >>"$jobs_file"; done
}
# Seed-major order, so that a table stopped early has every method at the
# same number of seeds.
for part in $PARTS; do
  case "$part" in
    main)
      for t in $TASKS_MAIN; do references "$t"; done
      for s in $SEEDS_MAIN; do
        for t in $TASKS_MAIN; do
          for m in bc vpt tgrl proto irpo; do add "$t" "$m" "$s"; done
        done
      done
      for s in $SEEDS_OTHER; do
        for t in $TASKS_MAIN; do add "$t" irpo_noboost "$s"; done
      done ;;
    ablations)
      for s in $SEEDS_OTHER; do
        for t in $TASKS_ABL; do
          for m in irpo_nof irpo_smooth; do add "$t" "$m" "$s"; done
        done
      done ;;
    warm)
      for s in $SEEDS_MAIN; do
        for t in $TASKS_MAIN; do add "$t" irpo_warm "$s"; done
      done ;;
    k4)
      for s in $SEEDS_OTHER; do
        for t in $TASKS_K4; do add "$t" irpo_k4 "$s"; done
      done ;;
    lambda)
      for s in $SEEDS_OTHER; do
        for t in $TASKS_LAMBDA; do
          for l in 0 0.0001 0.01 0.1 1; do add "$t" "lambda_$l" "$s"; done
        done
      done ;;
  esac
done
if [ "${REPORT_ONLY:-0}" != 1 ]; then
  # Datasets first (one process, so two jobs never write the same file).
  while read -r t m s; do dataset "$t" "$s" >/dev/null; done <"$jobs_file"
  xargs -P "$JOBS" -L 1 bash -c 'run_one "$@"' _ <"$jobs_file"
fi
/usr/bin/python3 "$ROOT/bench/irpo_report.py" "$RAW" "$OUT" --steps "$STEPS" \
  --iterations "$ITERATIONS"
