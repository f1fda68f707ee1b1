#!/usr/bin/env bash
# The README's picture, docs/images/hopper.png: the hopper's PPO expert
# (experts/mujoco_hopper.lfdp) mid-hop, drawn by `lfd eval --frames` (MuJoCo's
# own renderer on an offscreen EGL context, docs/envs/mujoco.md "Rendering").
# Never edit the image by hand: re-run this.
#   bench/render_readme_frame.sh [BUILD_DIR]   (default build/release; built here)
#   STEP=90 (default): the frame after this many steps of evaluation episode 0
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/release}"
STEP="${STEP:-90}"
OUT="$ROOT/docs/images/hopper.png"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target lfd lfd_mujoco lfd_cli >/dev/null
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
# The episode stops at the frame wanted (horizon = STEP); the dynamics are the task's own.
"$BUILD/bin/lfd" eval --policy "$ROOT/experts/mujoco_hopper.lfdp" \
  --env "mujoco:hopper?horizon=$STEP" --episodes 1 --frames "$TMP/frames" \
  --width 640 --height 360 >/dev/null
mkdir -p "$(dirname "$OUT")"
cp "$TMP/frames/frame_000_$(printf %05d "$STEP").png" "$OUT"
commit="$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
git -C "$ROOT" diff --quiet HEAD 2>/dev/null || commit="$commit, uncommitted changes"
echo "wrote $OUT (step $STEP of episode seed 1000000, 640x360; commit $commit)"
