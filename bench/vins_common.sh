# Shared by bench/run_vins_sweep.sh and bench/run_vins_bench.sh (sourced):
# the tasks, their field settings, and the demonstration datasets.
#
# Tasks end on success (end_on_success=true), as the paper's Fetch episodes
# do, so that the TD value counts the steps to the goal. The value and the
# model see the paper's reduced state plus the goal (the value of a state
# depends on where the goal is): reach the arm, push the block and arm, pick
# the block, arm and gripper; only the arm (reach, push) or the arm and
# gripper (pick) are perturbed for negative sampling (paper appendix D.2).
task_env() { echo "mujoco:$1?end_on_success=true"; }

task_fields() {
  case "$1" in
    reach) echo "value_fields=grip_pos,desired_goal model_fields=grip_pos,desired_goal
                 perturb_fields=grip_pos" ;;
    push) echo "value_fields=grip_pos,object_pos,desired_goal
                model_fields=grip_pos,object_pos,desired_goal perturb_fields=grip_pos" ;;
    pick_and_place) echo "value_fields=grip_pos,object_pos,gripper_state,desired_goal
                          model_fields=grip_pos,object_pos,gripper_state,desired_goal
                          perturb_fields=grip_pos,gripper_state" ;;
    *) echo "vins_common: unknown task $1" >&2; exit 2 ;;
  esac
}

# Demonstrations: successful episodes of the task's scripted controller under
# Gaussian action noise (sigma = DEMO_NOISE x half the action range), the
# unsuccessful ones filtered out. Seed s gets its own dataset (episode seeds
# from s x 100000; evaluation episodes start at 1000000 and 2000000).
DEMO_NOISE="${DEMO_NOISE:-0.2}"

# demos_file BUILD DIR TASK EPISODES SEED -> prints the dataset's path,
# generating it once.
demos_file() {
  local build="$1" dir="$2" task="$3" n="$4" seed="$5"
  local f="$dir/${task}_${n}_noise${DEMO_NOISE}_seed${seed}.lfdd"
  if [ ! -f "$f" ]; then
    LD_LIBRARY_PATH="$build/lib" "$build/bin/lfd" demos generate --env "$(task_env "$task")" \
      --levels "scripted+noise=$DEMO_NOISE" --episodes "$n" --only-successful \
      --seed "$((seed * 100000))" -o "$f" --force >/dev/null
  fi
  echo "$f"
}

# The acting half-width alpha per task, from the sweep
# (docs/results/vins_sweep.md, 2500 VINS steps): push 0.2, pick 0.1 (the
# learner's default, also used for reach, which the sweep did not cover).
task_alpha() {
  case "$1" in
    push) echo 0.2 ;;
    *) echo 0.1 ;;
  esac
}

# vins_setup BUILD RUNS_SUBDIR: builds what the VINS benches run (unless
# SKIP_BUILD=1, e.g. for a copy of a build), sets RUNS_DIR (default
# BUILD/vins_runs/RUNS_SUBDIR), DEMOS_DIR and LFD_ADAPTER_PATH.
vins_setup() {
  local build="$1" sub="$2"
  if [ "${SKIP_BUILD:-0}" != 1 ]; then
    cmake -S "$ROOT" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLFD_BUILD_ADAPTERS=ON >/dev/null
    cmake --build "$build" -j"$(nproc)" --target lfd lfd_cli lfd_mujoco bench_vins_bench \
      >/dev/null
  fi
  RUNS_DIR="${RUNS_DIR:-$build/vins_runs/$sub}"
  DEMOS_DIR="$build/vins_runs/demos"
  mkdir -p "$RUNS_DIR" "$DEMOS_DIR"
  export LFD_ADAPTER_PATH="$build/lib"
}

# run_jobs NAME FILE: runs the file's command lines, JOBS at a time.
run_jobs() {
  echo "$1: $(wc -l <"$2") runs to do, $JOBS at a time" >&2
  tr '\n' '\0' <"$2" | xargs -0 -r -P "$JOBS" -I{} bash -c '{}'
}
