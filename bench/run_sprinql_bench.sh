#!/usr/bin/env bash
# SPRINQL against its baselines on ranked demonstrations (docs/results/sprinql.md).
#
#   bench/run_sprinql_bench.sh [BUILD_DIR]        (default build/bench)
#   PARTS="n3 n2 ablations" (default) picks the parts; JOBS=2 runs two at a time;
#   STEPS=20000 is every method's gradient-step budget (SPRINQL's reference
#   reward trains REWARD_STEPS=2000 more); TASKS_N3 / TASKS_N2 / TASKS_ABL and
#   SEEDS_MAIN / SEEDS_OTHER narrow a run; REPORT_ONLY=1 only rewrites the table; SKIP_BUILD=1 uses BUILD_DIR as it is;
#   GRADE=snapshots|noise picks how the levels are made (levels_of; noise writes
#   docs/results/sprinql_noise.md from raw/sprinql_noise/);
#   RAW, OUT and WORK move the raw results, the table and the scratch (datasets,
#   checkpoints) elsewhere (a smoke run: STEPS=200 REWARD_STEPS=50 TASKS_N3=hopper
#   SEEDS_MAIN=0 SEEDS_OTHER=0 PARTS=n3 with RAW, OUT and WORK under /tmp).
#
# Per task and seed: a ranked dataset from `lfd demos generate --transitions`
# (each seed its own episodes), the expert and random references, then one run
# per method and seed through bench/capi_offline_bench (checkpointed every 5000
# steps: an interrupted table resumes where it stopped; finished runs are
# skipped). Raw per-run results (JSON with the commit) and learning curves are
# kept in docs/results/raw/sprinql/; bench/sprinql_report.py writes the table.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
PARTS="${PARTS:-n3 n2 ablations}"
JOBS="${JOBS:-2}"
STEPS="${STEPS:-20000}"
REWARD_STEPS="${REWARD_STEPS:-2000}"
TASKS_N3="${TASKS_N3:-hopper halfcheetah walker2d ant push pick_and_place reach}"
TASKS_N2="${TASKS_N2:-hopper push}"
TASKS_ABL="${TASKS_ABL:-hopper push}"
SEEDS_MAIN="${SEEDS_MAIN:-0 1 2 3 4}"
SEEDS_OTHER="${SEEDS_OTHER:-0 1 2}"
GRADE="${GRADE:-snapshots}"
case "$GRADE" in
  snapshots) RAW="${RAW:-$ROOT/docs/results/raw/sprinql}"; OUT="${OUT:-$ROOT/docs/results/sprinql.md}" ;;
  noise) RAW="${RAW:-$ROOT/docs/results/raw/sprinql_noise}"
    OUT="${OUT:-$ROOT/docs/results/sprinql_noise.md}" ;;
  *) echo "run_sprinql_bench: GRADE is snapshots or noise, not $GRADE" >&2; exit 2 ;;
esac
WORK="${WORK:-$BUILD/sprinql_runs}"
# shellcheck source=bench/table_common.sh
source "$ROOT/bench/table_common.sh"
table_setup lfd lfd_cli lfd_mujoco bench_capi_offline_bench

# The quality levels of each task, best first (docs/results/sprinql.md shows each
# level's return). GRADE=snapshots (the default): the committed PPO expert and two
# of its earlier snapshots on locomotion (worse policies, which BC cannot average
# into the expert), the scripted controller with epsilon-random actions on the goal
# tasks; GRADE=noise: the expert with Gaussian action noise (the first table, kept
# in docs/results/sprinql_noise.md: BC averaged that noise away).
levels_of() {
  if [ "$GRADE" = noise ]; then
    case "$1" in
      hopper | halfcheetah) echo "expert,expert+noise=0.1,expert+noise=0.2" ;;
      walker2d | ant) echo "expert,expert+noise=0.2,expert+noise=0.3" ;;
      reach) echo "expert,expert+noise=0.6,expert+noise=1.0" ;;
      push) echo "expert,expert+noise=0.3,expert+noise=0.6" ;;
      pick_and_place) echo "expert,expert+noise=0.2,expert+noise=0.4" ;;
      *) echo "run_sprinql_bench: unknown task $1" >&2; exit 2 ;;
    esac
    return
  fi
  case "$1" in
    hopper | halfcheetah | walker2d | ant) echo "expert,expert@300000,expert@100000" ;;
    reach) echo "expert,expert+eps=0.7,expert+eps=0.9" ;;
    push | pick_and_place) echo "expert,expert+eps=0.3,expert+eps=0.6" ;;
    *) echo "run_sprinql_bench: unknown task $1" >&2; exit 2 ;;
  esac
}
goal_task() { case "$1" in push | pick_and_place | reach) return 0 ;; *) return 1 ;; esac; }
# Transitions per level (the paper's: MuJoCo 1k / 10k / 25k, goal tasks 100 / 5k / 10k);
# N=2 keeps the expert and the worst level.
sizes_of() {
  if goal_task "$1"; then echo "100,5000,10000"; else echo "1000,10000,25000"; fi
}

dataset() {  # task n seed -> path (generated once)
  local task=$1 n=$2 seed=$3 out="$WORK/data/${GRADE}_$1_n$2_s$3.lfdd"
  if [ ! -f "$out" ]; then
    mkdir -p "$WORK/data"
    local lv sz
    lv="$(levels_of "$task")"
    sz="$(sizes_of "$task")"
    if [ "$n" = 2 ]; then
      lv="$(echo "$lv" | cut -d, -f1,3)"
      sz="$(echo "$sz" | cut -d, -f1,3)"
    fi
    "$LFD" demos generate --env "mujoco:$task" --levels "$lv" --transitions "$sz" \
      --seed $((1000 * seed + 7)) -o "$out.tmp" --force >/dev/null
    mv "$out.tmp" "$out"
  fi
  echo "$out"
}

# The expert and random references of the score (their returns over 50 episodes each,
# seeds apart from every training and evaluation seed).
references() { table_references "$1" "mujoco:$1" expert,random 50; }

# Method -> learner and config (every gradient-step method trains STEPS steps;
# hidden 256,256 as the papers; SPRINQL's minibatch is 64 per level and 4 CQL
# samples of each kind, IQ-Learn and SQIL see as many transitions per step, and
# DemoDICE 256 + 256, to fit the budget; DWBC keeps its paper's 256 + 256).
common_curve() {  # the curve keys for a run's CSV
  echo "--config curve_file=$1 --config eval_every=$((STEPS / 10)) --config eval_episodes=5"
}
method_args() {  # method task seed n -> capi_offline_bench arguments (without --demos/--env)
  local m=$1 seed=$3 csv=$5
  local sq="--algo sprinql --config batch_size=64 --config cql_samples=4 --config steps=$STEPS --config reward_steps=$REWARD_STEPS"
  case "$m" in
    bc_e) echo "--algo bc --config levels=0 --config steps=$STEPS" ;;
    bc_o) echo "--algo bc --config levels=$([ "$4" = 2 ] && echo 1 || echo 1,2) --config steps=$STEPS" ;;
    bc_both) echo "--algo bc --config steps=$STEPS" ;;
    wbc) echo "--algo bc --config steps=$STEPS --config level_weights=$(wbc_weights "$2" "$seed" "$4")" ;;
    iq_e) echo "--algo iqlearn --config levels=0 --config batch_size=192 --config steps=$STEPS $(common_curve "$csv")" ;;
    iq_both) echo "--algo iqlearn --config batch_size=192 --config steps=$STEPS $(common_curve "$csv")" ;;
    sqil_e) echo "--algo sqil --config levels=0 --config batch_size=96 --config steps=$STEPS $(common_curve "$csv")" ;;
    sqil_both) echo "--algo sqil --config batch_size=96 --config steps=$STEPS $(common_curve "$csv")" ;;
    dwbc) echo "--algo dwbc --config steps=$STEPS $(common_curve "$csv")" ;;
    demodice) echo "--algo demodice --config batch_size=256 --config steps=$STEPS $(common_curve "$csv")" ;;
    sprinql) echo "$sq $(common_curve "$csv")" ;;
    sprinql_uniform) echo "$sq --config weights=uniform $(common_curve "$csv")" ;;
    sprinql_nocql) echo "$sq --config cql_coef=0 $(common_curve "$csv")" ;;
    sprinql_noreg) echo "$sq --config rr_coef=0 $(common_curve "$csv")" ;;
    *) echo "run_sprinql_bench: unknown method $m" >&2; exit 2 ;;
  esac | sed "s/\$/ --config seed=$seed/"
}

# W-BC: bc with SPRINQL's learned weights of the same dataset (its normalized
# level weights, divided by each level's transitions, so that the loss is
# sum_i w_i E_{D_i}[-log pi] as the paper writes W-BC).
wbc_weights() {  # task seed n
  local j="$RAW/$1/n$3_sprinql_s$2.json"
  /usr/bin/python3 - "$j" "$(sizes_of "$1")" "$3" <<'PY'
import json, sys
w = [float(x) for x in json.loads(open(sys.argv[1]).read())["level_weights"].split(",")]
sizes = [int(x) for x in sys.argv[2].split(",")]
if sys.argv[3] == "2":
    sizes = [sizes[0], sizes[2]]
print(",".join("%.6g" % (wi / ni * 1000.0) for wi, ni in zip(w, sizes)))
PY
}

run_one() {  # task n method seed
  local task=$1 n=$2 m=$3 seed=$4
  local out="$RAW/$task/n${n}_${m}_s$seed.json"
  [ -f "$out" ] && return 0
  mkdir -p "$RAW/$task" "$WORK/ckpt"
  local data csv args
  data="$(dataset "$task" "$n" "$seed")"
  csv="$RAW/$task/n${n}_${m}_s$seed.csv"
  args="$(method_args "$m" "$task" "$seed" "$n" "$csv")"
  # shellcheck disable=SC2086
  table_run "$out" "$task n$n $m s$seed" "task=$task n=$n method=$m seed=$seed" $args \
    --demos "$data" --env "mujoco:$task" --episodes 30 --eval-seed 1000000 --label "$m" \
    --checkpoint "$WORK/ckpt/${GRADE}_${task}_n${n}_${m}_s$seed.lfdc" --checkpoint-every 5000
}
export -f run_one table_run dataset method_args common_curve wbc_weights levels_of sizes_of goal_task
export ROOT RAW WORK LFD RUN STEPS REWARD_STEPS COMMIT CLEAN GRADE

jobs_file="$WORK/jobs.txt"
: >"$jobs_file"
wbc_file="$WORK/jobs_wbc.txt"
: >"$wbc_file"
add() {  # task n method seeds...
  local task=$1 n=$2 m=$3
  shift 3
  for s in "$@"; do
    if [ "$m" = wbc ]; then echo "$task $n $m $s" >>"$wbc_file"; else echo "$task $n $m $s" >>"$jobs_file"; fi
  done
}
for part in $PARTS; do
  case "$part" in
    n3)
      for t in $TASKS_N3; do
        references "$t"
        for m in sprinql bc_both bc_e bc_o dwbc wbc; do add "$t" 3 "$m" $SEEDS_MAIN; done
        for m in iq_e iq_both sqil_e sqil_both demodice; do add "$t" 3 "$m" $SEEDS_OTHER; done
      done ;;
    n2)
      for t in $TASKS_N2; do
        references "$t"
        for m in sprinql bc_both dwbc wbc; do add "$t" 2 "$m" $SEEDS_MAIN; done
        add "$t" 2 demodice $SEEDS_OTHER
      done ;;
    ablations)
      for t in $TASKS_ABL; do
        for m in sprinql_uniform sprinql_nocql sprinql_noreg; do add "$t" 3 "$m" $SEEDS_OTHER; done
      done ;;
  esac
done
if [ "${REPORT_ONLY:-0}" != 1 ]; then
  # Datasets first (one process, so two jobs never write the same file).
  while read -r t n m s; do dataset "$t" "$n" "$s" >/dev/null; done < <(cat "$jobs_file" "$wbc_file")
  xargs -P "$JOBS" -L 1 bash -c 'run_one "$@"' _ <"$jobs_file"
  xargs -P "$JOBS" -L 1 bash -c 'run_one "$@"' _ <"$wbc_file"
fi
/usr/bin/python3 "$ROOT/bench/sprinql_report.py" "$RAW" "$OUT" \
  --steps "$STEPS" --reward-steps "$REWARD_STEPS" --lfd "$LFD" --work "$WORK" --grade "$GRADE"
