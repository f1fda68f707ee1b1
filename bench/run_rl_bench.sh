#!/usr/bin/env bash
# Online RL on mujoco:hopper for 1M env steps, 3 seeds, with three
# configurations: the `ppo` learner's defaults (SB3's PPO hyperparameters with
# observation and reward normalization and a linear lr decay; what `lfd expert
# train` uses for hopper), RL Zoo's tuned Hopper-v3 PPO preset, and the `trpo`
# learner's defaults. Per run: total wall time, its split into
# simulation (timed inside the env's reset/step, bench/capi_ppo_bench.cc) and
# learning, the deterministic return at the end (10 episodes); the training-
# return curves of all runs as one plot. Writes docs/results/rl.md and
# docs/results/rl_hopper.svg (never edit them by hand: re-run this).
#   bench/run_rl_bench.sh [BUILD_DIR] (default build/bench)
#   SEEDS="0 1 2" STEPS=1000000 CONFIGS="ppo_default rl_zoo trpo" (defaults)
#   Each run's result (JSON, with the commit it ran on) and curve (CSV) are
#   kept in RUNS_DIR (default docs/results/raw/rl, committed beside the table)
#   and not rerun while they exist (RERUN=1 reruns), so configs can be run at
#   different times; the table covers every run of CONFIGS in RUNS_DIR.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
SEEDS="${SEEDS:-0 1 2}"
STEPS="${STEPS:-1000000}"
CONFIGS="${CONFIGS:-ppo_default rl_zoo trpo}"
OUT="$ROOT/docs/results/rl.md"
SVG="$ROOT/docs/results/rl_hopper.svg"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target lfd lfd_cli lfd_mujoco bench_capi_ppo_bench >/dev/null
RUNS_DIR="${RUNS_DIR:-$ROOT/docs/results/raw/rl}"
mkdir -p "$RUNS_DIR"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

algo_of() {
  case "$1" in
    trpo) echo trpo ;;
    *) echo ppo ;;
  esac
}

config_of() {
  case "$1" in
    ppo_default | trpo) echo "" ;;
    # RL Zoo hyperparams/ppo.yml, Hopper-v3 (as sdk/cli/expert.cc's preset).
    rl_zoo) echo "steps_per_rollout=512 minibatch_size=32 gamma=0.999 lr=9.80828e-05
                  lr_schedule=constant ent_coef=0.00229519 clip=0.2 epochs=5 lambda=0.99
                  max_grad_norm=0.7 vf_coef=0.835671 log_std_init=-2 ortho_init=false
                  activation=relu hidden=256,256" ;;
    *) echo "run_rl_bench: unknown config $1" >&2; exit 2 ;;
  esac
}

: >"$TMP/runs.jsonl"
curves=()
for c in $CONFIGS; do
  args=()
  for kv in $(config_of "$c"); do args+=(--config "$kv"); done
  for s in $SEEDS; do
    run="$RUNS_DIR/${c}_seed$s"
    if [ ! -f "$run.json" ] || [ "${RERUN:-0}" = 1 ]; then
      load0="$(cut -d' ' -f1 /proc/loadavg)"
      "$BUILD/bench/capi_ppo_bench" --env mujoco:hopper --algo "$(algo_of "$c")" \
        --seed "$s" --label "$c" \
        "${args[@]}" --config "steps=$STEPS" --config "curve_file=$run.csv" \
        --config eval_every=0 >"$run.tmp"
      # The 1-minute load average before and after the run (other work on the
      # machine distorts the timings).
      /usr/bin/python3 -c 'import json,sys; r=json.loads(open(sys.argv[1]).read()); r["load"]=[float(sys.argv[2]), float(open("/proc/loadavg").read().split()[0])]; r["commit"]=sys.argv[3]; r["tree_clean"]=sys.argv[4]=="clean"; print(json.dumps(r))' \
        "$run.tmp" "$load0" "$(git -C "$ROOT" rev-parse --short HEAD)" \
        "$(test -z "$(git -C "$ROOT" status --porcelain --untracked-files=no)" && echo clean || echo dirty)" >"$run.json"
      rm -f "$run.tmp"
    fi
    cat "$run.json" >>"$TMP/runs.jsonl"
    curves+=("$run.csv")
  done
done
"$BUILD/bin/lfd" plot "${curves[@]}" -o "$SVG" --force --x steps --y train_return \
  --title "mujoco:hopper: training return (mean and min..max over seeds)"

/usr/bin/python3 - "$TMP/runs.jsonl" "$OUT" "$STEPS" \
  "$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)" "$(nproc)" <<'PY'
import json, sys, statistics, datetime
rows = [json.loads(l) for l in open(sys.argv[1])]
out, steps, commit, ncpu = sys.argv[2:6]
def ms(xs):
    m = statistics.mean(xs)
    return "%.1f ± %.1f" % (m, statistics.stdev(xs) if len(xs) > 1 else 0.0)
names = {"ppo_default": "`ppo` defaults (SB3's hyperparameters: 64,64 tanh, 2048 steps/rollout, 10 epochs, minibatch 64; plus obs/reward normalization and linear lr decay)",
         "rl_zoo": "`ppo` with RL Zoo's Hopper-v3 preset: 256,256 relu, 512 steps/rollout, 5 epochs, minibatch 32",
         "trpo": "`trpo` defaults: 64,64 tanh, 2048 steps/rollout, max KL 0.01, CG 20, L-BFGS critic"}
L = ["# Online RL engine: PPO and TRPO on `mujoco:hopper`", "",
     "Written by `bench/run_rl_bench.sh` (%s, commit %s, %s cores). Each run trains a learner for %s env steps on one env through "
     "the C ABI (`bench/capi_ppo_bench.cc`): the task's env is wrapped in a host env that times "
     "every reset and step, so *sim* is the simulation inside the run and *learning* is "
     "everything else (inference, normalization, GAE, PPO updates). The return is the "
     "deterministic policy's mean over 10 episodes (reset seeds from 1000000) after training." %
     (datetime.date.today().isoformat(), commit, ncpu, steps), "",
     "Target: total wall time ≤ 2× the simulation time of the same steps. The last column is the "
     "machine's 1-minute load average before and after the run: above 1 means other work shared "
     "the 2 cores, which slows both parts of a run.", "",
     "| config | seed | env steps | total (s) | sim (s) | learning (s) | total / sim | return | load before, after |",
     "|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    L.append("| %s | %d | %d | %.1f | %.1f | %.1f | %.2f | %.1f ± %.1f | %.1f, %.1f |" % (
        r["label"], r["seed"], r["steps"], r["total_s"], r["sim_s"], r["learn_s"], r["ratio"],
        r["eval_return"], r["eval_std"], r["load"][0], r["load"][1]))
L += ["", "Over seeds (mean ± std), beside RL Zoo's PPO on Hopper-v3 at 1M steps (≈ 2400). Our "
      "hopper follows Gymnasium's v4 model (docs/envs/mujoco_locomotion.md), not Gym v3's:", "",
      "| config | runs | total / sim | target ≤ 2 | return at the end |", "|---|---|---|---|---|"]
for label in dict.fromkeys(r["label"] for r in rows):
    rs = [r for r in rows if r["label"] == label]
    ratios = [r["ratio"] for r in rs]
    met = "met" if max(ratios) <= 2.0 else "MISSED (worst %.2f)" % max(ratios)
    L.append("| %s | %d | %s | %s | %s |" % (names.get(label, label), len(rs),
             "%.2f ± %.2f" % (statistics.mean(ratios),
                              statistics.stdev(ratios) if len(ratios) > 1 else 0.0),
             met, ms([r["eval_return"] for r in rs])))
L += ["", "Training return over env steps (all runs; mean line and min..max band per config):", "",
      "![hopper learning curves](rl_hopper.svg)", ""]
open(out, "w").write("\n".join(L) + "\n")
print("wrote", out)
PY
