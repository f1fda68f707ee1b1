"""Rendering: lfd.Env.render, lfd.gym's render_mode="rgb_array", and
`lfd eval --video / --frames` (ffmpeg for the video, lfd's PNG writer for the
frames). Needs an OpenGL context (Mesa's EGL, headless), ffmpeg and ffprobe
(scripts/bootstrap.sh installs them); without them these tests fail, they do
not skip. Frames are small: software GL on CI."""

import json
import os
import shutil
import subprocess
import sys
import unittest

import numpy as np

from _common import CLI, REPO, CliTestCase, run_cli as run, scaled_timeout

import lfd

HOPPER = "mujoco:hopper"
EXPERT = os.path.join(REPO, "experts", "mujoco_hopper.lfdp")


def decode_png(path):
    """An RGB array from a PNG file, by OpenCV (a decoder lfd did not write)."""
    import cv2
    bgr = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if bgr is None:
        raise AssertionError("OpenCV cannot read %s" % path)
    return bgr[:, :, ::-1]


class EnvRenderTest(unittest.TestCase):
    def test_frames_are_images_of_the_moving_task(self):
        with lfd.Env(HOPPER) as env:
            env.reset(5)
            first = env.render(64, 48)
            self.assertEqual(first.shape, (48, 64, 3))
            self.assertEqual(first.dtype, np.uint8)
            self.assertGreater(first.var(), 50.0)
            self.assertGreater(len(np.unique(first.reshape(-1, 3), axis=0)), 20)
            for t in range(30):
                if env.step(np.sin(0.5 * t + np.arange(3)))[2]:
                    break
            later = env.render(64, 48)
            self.assertGreater(np.abs(first.astype(int) - later).mean(), 0.5)
            np.testing.assert_array_equal(later, env.render(64, 48, camera="track"))
            self.assertFalse(np.array_equal(later, env.render(64, 48, camera="free")))

    def test_refusals(self):
        with lfd.Env("builtin:point_reach") as env:
            with self.assertRaises(lfd.LFDError) as ctx:
                env.render(16, 16)
            self.assertEqual(ctx.exception.status, lfd.E_UNSUPPORTED)
            self.assertIn("MuJoCo", str(ctx.exception))
        with lfd.Env(HOPPER) as env:
            for w, h in ((0, 16), (16, 0), (lfd.RENDER_MAX_SIZE + 1, 16)):
                with self.assertRaises(lfd.LFDError) as ctx:
                    env.render(w, h)
                self.assertEqual(ctx.exception.status, lfd.E_INVALID_ARGUMENT)
            for bad in (-1, 2.5, "64", True):
                with self.assertRaises(lfd.LFDError) as ctx:
                    env.render(bad, 16)
                self.assertEqual(ctx.exception.status, lfd.E_INVALID_ARGUMENT)
            with self.assertRaises(lfd.LFDError) as ctx:
                env.render(16, 16, camera="nope")
            self.assertEqual(ctx.exception.status, lfd.E_NOT_FOUND)
            self.assertIn("'track'", str(ctx.exception))

    def test_no_gl_is_a_clear_error_not_a_crash(self):
        # glvnd's libEGL with no vendor library: every way to a display
        # fails, and render says which and why (in a fresh process: the
        # display is chosen once per process).
        code = ("import sys; sys.path.insert(0, %r); import lfd\n"
                "env = lfd.Env('mujoco:hopper')\n"
                "try:\n    env.render(8, 8)\n"
                "except lfd.LFDError as e:\n    print(e.status_name); print(e.message)\n"
                "env.reset(0)\nenv.step([0, 0, 0])\nprint('still stepping')\n") % os.path.join(REPO, "bindings", "python")
        child = dict(os.environ, __EGL_VENDOR_LIBRARY_FILENAMES="/nonexistent/none.json")
        proc = subprocess.run([sys.executable, "-c", code], env=child, capture_output=True,
                              text=True, timeout=scaled_timeout(60))
        self.assertEqual(proc.returncode, 0, proc.stderr)
        lines = proc.stdout.splitlines()
        self.assertEqual(lines[0], "LFD_E_UNSUPPORTED", proc.stdout)
        for tried in ("no OpenGL context for MuJoCo's renderer", "Mesa surfaceless platform",
                      "EGL device", "default EGL display"):
            self.assertIn(tried, lines[1])
        self.assertEqual(lines[-1], "still stepping")


class GymRenderTest(unittest.TestCase):
    def test_rgb_array_mode(self):
        env = lfd.gym.make(HOPPER, render_mode="rgb_array", render_width=40, render_height=30)
        try:
            self.assertEqual(env.render_mode, "rgb_array")
            self.assertIn("rgb_array", env.metadata["render_modes"])
            env.reset(seed=1)
            frame = env.render()
            self.assertEqual((frame.shape, frame.dtype), ((30, 40, 3), np.uint8))
            self.assertGreater(frame.var(), 50.0)
            env.action_space.seed(0)
            for _ in range(20):
                if any(env.step(env.action_space.sample())[2:4]):
                    break
            self.assertFalse(np.array_equal(frame, env.render()))
            # spec.make() makes the same rendering env again.
            with env.spec.make() as again:
                self.assertEqual(again.render_mode, "rgb_array")
                again.reset(seed=1)
                self.assertEqual(again.render().shape, (30, 40, 3))
        finally:
            env.close()
        with lfd.gym.make(HOPPER) as plain:
            self.assertIsNone(plain.render_mode)
            self.assertIsNone(plain.render())

    def test_refusals_at_make(self):
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.gym.make("builtin:point_reach", render_mode="rgb_array")
        self.assertEqual(ctx.exception.status, lfd.E_UNSUPPORTED)
        with self.assertRaises(lfd.LFDError) as ctx:
            lfd.gym.make(HOPPER, render_mode="rgb_array", render_camera="nope")
        self.assertEqual(ctx.exception.status, lfd.E_NOT_FOUND)
        for mode in ("human", "rgb_array_list", "ansi"):
            with self.assertRaises(ValueError):
                lfd.gym.make(HOPPER, render_mode=mode)
        with self.assertRaises(ValueError):
            lfd.gym.make_vec(HOPPER, 2, render_mode="rgb_array")


class CliRenderTest(CliTestCase):
    def eval_args(self, *extra, width="64", fps=None):
        return (["eval", "--policy", EXPERT, "--env", HOPPER + "?horizon=12", "--episodes", "2",
                 "--width", width, "--height", "48"] + list(extra) +
                (["--fps", fps] if fps is not None else []))

    def test_video_through_ffmpeg(self):
        ffprobe = shutil.which("ffprobe")
        self.assertIsNotNone(shutil.which("ffmpeg"), "ffmpeg is needed (scripts/bootstrap.sh)")
        self.assertIsNotNone(ffprobe, "ffprobe is needed (scripts/bootstrap.sh)")
        out = self.path("hopper.mp4")
        proc = run(*self.eval_args("--video", out, "--video-episodes", "2", "--json", fps="25"),
                   cwd=self.dir)
        self.assertOk(proc)
        result = json.loads(proc.stdout)
        self.assertEqual(result["rendered"]["episodes"], 2)
        self.assertEqual(result["rendered"]["frames"], 26)  # (12 steps + the reset) x 2
        probe = subprocess.run(
            [ffprobe, "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
             "stream=width,height,nb_read_frames,codec_name,pix_fmt", "-of", "json", out],
            capture_output=True, text=True, timeout=scaled_timeout(60))
        self.assertEqual(probe.returncode, 0, probe.stderr)
        stream = json.loads(probe.stdout)["streams"][0]
        self.assertEqual((stream["width"], stream["height"]), (64, 48))
        self.assertEqual(int(stream["nb_read_frames"]), 26)
        self.assertEqual(stream["pix_fmt"], "yuv420p")
        self.assertEqual([f for f in os.listdir(self.dir) if "partial" in f], [])
        # An existing file needs --force; the text output names the video.
        proc = run(*self.eval_args("--video", out), cwd=self.dir)
        self.assertEqual(proc.returncode, 1)
        self.assertIn("--force", proc.stderr)
        proc = run(*self.eval_args("--video", out, "--force"), cwd=self.dir)
        self.assertOk(proc)
        self.assertIn("video     %s (13 frames of 64x48" % out, proc.stdout)

    def test_png_frames_are_the_env_s_frames(self):
        frames = self.path("frames")
        proc = run(*self.eval_args("--frames", frames), cwd=self.dir)
        self.assertOk(proc)
        names = sorted(os.listdir(frames))
        self.assertEqual(names, ["frame_000_%05d.png" % t for t in range(13)])
        # The evaluation's first episode, replayed here: the same pixels.
        policy = lfd.Policy.load(EXPERT)
        with lfd.Env(HOPPER + "?horizon=12") as env:
            obs = env.reset(1000000)
            for t in range(13):
                if t > 0:
                    obs = env.step(policy.act(obs))[0]
                np.testing.assert_array_equal(decode_png(os.path.join(frames, names[t])),
                                              env.render(64, 48), err_msg=names[t])
        proc = run(*self.eval_args("--frames", frames), cwd=self.dir)
        self.assertEqual(proc.returncode, 1)
        self.assertIn("already holds frames; pass --force", proc.stderr)

    def test_refusals(self):
        cases = [
            (self.eval_args("--frames", self.path("f"), "--video-episodes", "3"), 2,
             "--video-episodes is 3 but only 2 episodes"),
            (self.eval_args("--frames", self.path("f"), width="0"), 2, "--width 0"),
            (self.eval_args("--frames", self.path("f"), fps="0"), 2, "--fps 0"),
            (self.eval_args("--frames", self.path("f"), "--camera", "nope"), 1,
             "LFD_E_NOT_FOUND"),
        ]
        for args, code, needle in cases:
            proc = run(*args, cwd=self.dir)
            self.assertEqual(proc.returncode, code, "%s: %s" % (args, proc.stderr))
            self.assertIn(needle, proc.stderr, args)
        # No ffmpeg on PATH: a clear error before any episode runs.
        bare = dict(os.environ, PATH="/nonexistent")
        proc = run(*self.eval_args("--video", self.path("v.mp4")), cwd=self.dir, env=bare)
        self.assertEqual(proc.returncode, 1)
        self.assertIn("--video needs ffmpeg on PATH", proc.stderr)
        self.assertFalse(os.path.exists(self.path("v.mp4")))


if __name__ == "__main__":
    unittest.main()
