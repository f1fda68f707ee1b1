#!/usr/bin/env bash
# Trains the committed PPO expert snapshots in experts/ with exactly the
# commands they were made with (each task's preset, seed 0; docs/experts.md),
# one task after another, then re-evaluates every demonstrator with
# bench/run_experts.sh. About an hour on 2 cores (walker2d and halfcheetah's
# 256x256 presets take most of it).
#   bench/train_experts.sh [BUILD_DIR] (default build/bench)   TASKS="hopper ..." to pick
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/bench}"
TASKS="${TASKS:-hopper walker2d halfcheetah ant inverted_double_pendulum}"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target lfd lfd_cli lfd_mujoco >/dev/null
export LFD_EXPERTS_DIR="$ROOT/experts"
for t in $TASKS; do
  case "$t" in
    inverted_double_pendulum) keep="30000,100000" ;;  # its preset trains 300k steps
    *) keep="100000,300000" ;;
  esac
  echo "== mujoco:$t (keep at $keep)"
  "$BUILD/bin/lfd" expert train --env "mujoco:$t" --keep-at "$keep" --force
done
"$ROOT/bench/run_experts.sh" "$BUILD"
