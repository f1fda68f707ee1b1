#!/usr/bin/env bash
# Soft expert guidance against its baselines on sparse rewards (docs/results/softguide.md).
#
#   bench/run_softguide_bench.sh [BUILD_DIR]        (default build/bench)
#   PARTS="main ablations" (default) picks the parts; JOBS=2 runs two at a time;
#   STEPS=300000 is every method's env-step budget on the MuJoCo tasks (STEPS_CAR
#   on mountain car); TASKS_MAIN / TASKS_ABL, SEEDS_MAIN (softguide, pre-train)
#   and SEEDS_OTHER (the rest) narrow a run; REPORT_ONLY=1 only rewrites the
#   table; SKIP_BUILD=1 uses BUILD_DIR as it is; RAW, OUT and WORK move the raw results, the table and the scratch
#   elsewhere (a smoke run: STEPS=4096 STEPS_CAR=4096 TASKS_MAIN=car SEEDS_MAIN=0
#   SEEDS_OTHER=0 PARTS=main with RAW, OUT and WORK under /tmp).
#
# Per task and seed: ONE imperfect demonstration (an early PPO snapshot, or the
# scripted controller with noise on mountain car), recorded on the dense
# reward so that its return is the one the table reports; then one run per
# method and seed through bench/capi_offline_bench on the SPARSE variant
# (checkpointed every 20480 env steps: an interrupted table resumes; finished
# runs are skipped), the final policy evaluated on the dense variant. Raw
# per-run results and learning curves are kept in docs/results/raw/softguide/;
# bench/softguide_report.py writes the tables.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
PARTS="${PARTS:-main ablations}"
JOBS="${JOBS:-2}"
STEPS="${STEPS:-300000}"
STEPS_CAR="${STEPS_CAR:-50000}"
TASKS_MAIN="${TASKS_MAIN:-car idp hopper halfcheetah}"
TASKS_ABL="${TASKS_ABL:-car hopper}"
SEEDS_MAIN="${SEEDS_MAIN:-0 1 2 3 4}"
SEEDS_OTHER="${SEEDS_OTHER:-0 1 2}"
RAW="${RAW:-$ROOT/docs/results/raw/softguide}"
OUT="${OUT:-$ROOT/docs/results/softguide.md}"
WORK="${WORK:-$BUILD/softguide_runs}"
# shellcheck source=bench/table_common.sh
source "$ROOT/bench/table_common.sh"
table_setup lfd lfd_cli lfd_mujoco bench_capi_offline_bench

dense_env() {
  case "$1" in
    car) echo "builtin:mountain_car?actions=continuous" ;;
    idp) echo "mujoco:inverted_double_pendulum" ;;
    hopper | halfcheetah | walker2d | ant) echo "mujoco:$1" ;;
    *) echo "run_softguide_bench: unknown task $1" >&2; exit 2 ;;
  esac
}
sparse_env() {
  case "$1" in
    car) echo "builtin:mountain_car?actions=continuous&reward=sparse" ;;
    idp) echo "mujoco:inverted_double_pendulum?reward=sparse_height" ;;
    *) echo "mujoco:$1?reward=sparse_progress" ;;
  esac
}
# The one demonstration: imperfect (the table reports its dense return).
demo_source() {
  case "$1" in
    car) echo "expert+noise=0.3" ;;
    idp) echo "expert@30000" ;;
    hopper | walker2d) echo "expert@300000" ;;
    halfcheetah | ant) echo "expert@100000" ;;
  esac
}
steps_of() { if [ "$1" = car ]; then echo "$STEPS_CAR"; else echo "$STEPS"; fi; }

dataset() {  # task seed [source] -> path (generated once)
  local task=$1 seed=$2 src="${3:-$(demo_source "$1")}"
  local out="$WORK/data/$1_${src//[^a-zA-Z0-9.]/_}_s$2.lfdd"
  if [ ! -f "$out" ]; then
    mkdir -p "$WORK/data"
    "$LFD" demos generate --env "$(dense_env "$task")" --levels "$src" --episodes 1 \
      --seed $((1000 * seed + 7)) -o "$out.tmp" --force >/dev/null
    mv "$out.tmp" "$out"
  fi
  echo "$out"
}

references() {  # the expert's and the demonstrator's dense returns
  table_references "$1" "$(dense_env "$1")" "expert,$(demo_source "$1")" 20
}

# Method -> learner and config; every method spends the task's budget.
method_args() {  # method task seed csv
  local m=$1 task=$2 seed=$3 csv=$4 n
  n="$(steps_of "$task")"
  local common="--config steps=$n --config curve_file=$csv --config eval_every=$((n / 20)) --config eval_episodes=5"
  case "$m" in
    softguide) echo "--algo softguide $common" ;;
    softguide_mmd) echo "--algo softguide --config discrepancy=mmd $common" ;;
    softguide_d0_*) echo "--algo softguide --config tolerance=${m#softguide_d0_} $common" ;;
    softguide_eps_*) echo "--algo softguide --config tolerance_rate=${m#softguide_eps_} $common" ;;
    softguide_worse) echo "--algo softguide $common" ;;
    softguide_over) echo "--algo softguide --config recovery_when=over $common" ;;
    softguide_over_d01) echo "--algo softguide --config recovery_when=over --config tolerance=0.01 $common" ;;
    softguide_over_ls1) echo "--algo softguide --config recovery_when=over --config log_std_init=-1 $common" ;;
    pretrain) echo "--algo ppo --config bc_init_steps=2000 --config log_std_init=-1 $common" ;;
    ppo) echo "--algo ppo $common" ;;
    penalty) echo "--algo softguide --config mode=penalty $common" ;;
    penalty_ann) echo "--algo softguide --config mode=penalty --config penalty_schedule=linear $common" ;;
    mmd_il) echo "--algo softguide --config mode=imitate $common" ;;
    pofd) echo "--algo softguide --config mode=pofd $common" ;;
    *) echo "run_softguide_bench: unknown method $m" >&2; exit 2 ;;
  esac | sed "s/\$/ --config seed=$seed/"
}
# The ablation of how imperfect the demonstration is: an earlier snapshot.
worse_source() { case "$1" in car) echo "expert+noise=0.6" ;; hopper) echo "expert@100000" ;; *) demo_source "$1" ;; esac; }

run_one() {  # task method seed
  local task=$1 m=$2 seed=$3
  local out="$RAW/$task/${m}_s$seed.json"
  [ -f "$out" ] && return 0
  mkdir -p "$RAW/$task" "$WORK/ckpt"
  local data csv args
  if [ "$m" = softguide_worse ]; then data="$(dataset "$task" "$seed" "$(worse_source "$task")")"
  else data="$(dataset "$task" "$seed")"; fi
  csv="$RAW/$task/${m}_s$seed.csv"
  args="$(method_args "$m" "$task" "$seed" "$csv")"
  # shellcheck disable=SC2086
  table_run "$out" "$task $m s$seed" "task=$task method=$m seed=$seed demo=$data" $args \
    --demos "$data" --env "$(sparse_env "$task")" --eval-env "$(dense_env "$task")" \
    --episodes 20 --eval-seed 1000000 --label "$m" \
    --checkpoint "$WORK/ckpt/${task}_${m}_s$seed.lfdc" --checkpoint-every 20480
}
export -f run_one table_run dataset method_args demo_source worse_source dense_env sparse_env steps_of
export ROOT RAW WORK LFD RUN STEPS STEPS_CAR COMMIT CLEAN

jobs_file="$WORK/jobs.txt"
: >"$jobs_file"
add() { local t=$1 m=$2; shift 2; for s in "$@"; do echo "$t $m $s" >>"$jobs_file"; done; }
for part in $PARTS; do
  case "$part" in
    main)
      for t in $TASKS_MAIN; do references "$t"; done
      for s in $SEEDS_MAIN; do
        for t in $TASKS_MAIN; do for m in softguide pretrain; do add "$t" "$m" "$s"; done; done
        if [[ " $SEEDS_OTHER " == *" $s "* ]]; then
          for t in $TASKS_MAIN; do
            for m in ppo pofd penalty penalty_ann mmd_il; do add "$t" "$m" "$s"; done
          done
        fi
      done ;;
    ablations)
      for s in $SEEDS_OTHER; do
        for t in $TASKS_ABL; do
          for m in softguide_mmd softguide_d0_0.01 softguide_d0_0.5 softguide_eps_0 softguide_eps_0.05 softguide_worse softguide_over softguide_over_ls1 softguide_over_d01; do
            add "$t" "$m" "$s"
          done
        done
      done ;;
  esac
done
if [ "${REPORT_ONLY:-0}" != 1 ]; then
  while read -r t m s; do
    if [ "$m" = softguide_worse ]; then dataset "$t" "$s" "$(worse_source "$t")" >/dev/null
    else dataset "$t" "$s" >/dev/null; fi
  done <"$jobs_file"
  xargs -P "$JOBS" -L 1 bash -c 'run_one "$@"' _ <"$jobs_file"
fi
/usr/bin/python3 "$ROOT/bench/softguide_report.py" "$RAW" "$OUT" --steps "$STEPS" --steps-car "$STEPS_CAR"
