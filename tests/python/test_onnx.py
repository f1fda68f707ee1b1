"""ONNX export (docs/onnx.md): every exportable policy kind is written, checked by
python3-onnx's checker and run in OpenCV's DNN module (a runtime lfd did not write), and must
give what lfd_policy_act gives within 1e-5. VINS's shooting is refused. onnx, cv2 and numpy
are required: without them this module fails to import (it does not skip)."""

import os
import sys
import tempfile
import unittest

import cv2
import numpy as np
import onnx
import onnx.checker

from _common import REPO, lfd, run_cli, scaled_timeout

TOLERANCE = 1e-5
DATA = os.path.join(REPO, "tests", "data")
EXPERTS = os.path.join(REPO, "experts")


def observations(policy, env=None, seed=0):
    """A batch that exercises every part of the graph: typical values, values far outside the
    training data (the normalizer's clip and the action clip are active there) and, with an
    env, the env's own start states."""
    rng = np.random.RandomState(seed)
    rows = [rng.randn(64, policy.obs_dim), 30.0 * rng.randn(32, policy.obs_dim)]
    if env is not None:
        rows.append(np.array([env.reset(seed + i) for i in range(32)], dtype=np.float64))
    return np.concatenate(rows).astype(np.float32)


def run_opencv(path, obs):
    net = cv2.dnn.readNetFromONNX(path)
    net.setInput(obs)
    return np.asarray(net.forward(), dtype=np.float32)


class OnnxParityCase(unittest.TestCase):
    """Exports `policy`, checks the model, runs it in OpenCV, compares with lfd."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def check_parity(self, kind, policy, obs, expect_ops=()):
        path = os.path.join(self.tmp.name, kind + ".onnx")
        policy.export_onnx(path)
        with open(path, "rb") as f:
            self.assertEqual(f.read(), policy.export_onnx_bytes())
        model = onnx.load(path)
        onnx.checker.check_model(model, full_check=True)
        self.assertEqual([(o.domain, o.version) for o in model.opset_import], [("", 13)])
        self.assertEqual(model.ir_version, 7)
        graph = model.graph
        self.assertEqual([i.name for i in graph.input], ["obs"])
        self.assertEqual([o.name for o in graph.output], ["action"])
        in_dims = graph.input[0].type.tensor_type.shape.dim
        out_dims = graph.output[0].type.tensor_type.shape.dim
        self.assertEqual([in_dims[0].dim_param, in_dims[1].dim_value], ["N", policy.obs_dim])
        self.assertEqual([out_dims[0].dim_param, out_dims[1].dim_value], ["N", policy.act_dim])
        ops = [n.op_type for n in graph.node]
        for op in expect_ops:
            self.assertIn(op, ops)
        got = run_opencv(path, obs)
        # lfd_policy_act row by row, and lfd_policy_act_batch (its batched kernels may round
        # differently in the last bit).
        want = np.array([policy.act(o) for o in obs], dtype=np.float32)
        batch = np.asarray(policy.act_batch(obs), dtype=np.float32)
        self.assertEqual(got.shape, want.shape)
        diff = float(max(np.max(np.abs(got - want)), np.max(np.abs(got - batch))))
        sys.stderr.write("onnx parity %s: max abs difference %.3g over %d observations\n"
                         % (kind, diff, len(obs)))
        self.assertLessEqual(diff, TOLERANCE, "%s: OpenCV and lfd_policy_act differ" % kind)
        return got, want


def train_bc(demos, steps, **config):
    with lfd.Learner("bc", {k: str(v) for k, v in config.items()}) as learner:
        learner.add_demonstrations(demos)
        learner.train(steps)
        return learner.export_policy()


class ExportedPoliciesActAsLfdDoesTest(OnnxParityCase):
    @classmethod
    def setUpClass(cls):
        cls.env = lfd.Env("builtin:point_reach")  # box(2) in [-1, 1]
        cls.demos = lfd.record(cls.env, episodes=10, seed=0, noise=0.2)

    @classmethod
    def tearDownClass(cls):
        cls.demos.close()
        cls.env.close()

    def test_normalized_tanh_squashed_bc(self):
        with train_bc(self.demos, 300, hidden="32,32", seed=1) as policy:  # squash=auto: tanh
            got, _ = self.check_parity("bc_normalizer_tanh", policy,
                                       observations(policy, self.env),
                                       expect_ops=("Sub", "Mul", "Max", "Min", "Gemm", "Relu",
                                                   "Tanh"))
            self.assertTrue(np.all(np.abs(got) <= 1.0))

    def test_clipped_bc(self):
        with train_bc(self.demos, 300, hidden="32", squash="none", activation="tanh",
                      seed=2) as policy:
            obs = observations(policy, self.env, seed=5)
            got, want = self.check_parity("bc_clip", policy, obs, expect_ops=("Max", "Min"))
            # The clip is active somewhere, or this would not test it.
            self.assertTrue(np.any(np.abs(want) == 1.0))

    def test_unnormalized_gaussian_state_std_with_layer_norm(self):
        with train_bc(self.demos, 300, hidden="16,16", loss="gaussian_nll", log_std="state",
                      layer_norm="true", normalize_obs="false", seed=3) as policy:
            self.check_parity("bc_gaussian_state_std_layer_norm", policy,
                              observations(policy, self.env, seed=6),
                              expect_ops=("MatMul", "Div", "Sqrt", "Slice"))

    def test_discrete_argmax_bc(self):
        with lfd.Env("builtin:mountain_car") as env:
            demos = lfd.record(env, episodes=3, seed=0, noise=0.1)
            with train_bc(demos, 300, hidden="32,32", seed=4) as policy:
                self.assertTrue(policy.discrete)
                got, _ = self.check_parity("bc_discrete_argmax", policy,
                                           observations(policy, env, seed=7),
                                           expect_ops=("ArgMax", "Cast"))
                self.assertTrue(set(np.unique(got)) <= {0.0, 1.0, 2.0})
            demos.close()

    def test_golden_bc_gaussian_tanh_layer_norm(self):
        with lfd.Policy.load(os.path.join(DATA, "golden_v1.lfdp")) as policy:
            self.check_parity("golden_v1_bc", policy, observations(policy, seed=8),
                              expect_ops=("MatMul", "Tanh"))

    def test_ppo_expert_gaussian_with_running_normalizer(self):
        with lfd.Policy.load(os.path.join(EXPERTS, "mujoco_hopper.lfdp")) as policy:
            self.assertEqual(policy.algorithm, "ppo")
            self.check_parity("ppo_hopper_expert", policy, observations(policy, seed=9))


class RefusalsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def vins_policy(self):
        with lfd.Env("builtin:point_reach") as env:
            demos = lfd.record(env, episodes=4, seed=0, noise=0.2)
        config = {"value_hidden": "8", "model_hidden": "8", "steps": "20", "bc_steps": "20",
                  "k": "4"}
        with lfd.Learner("vins", config) as learner:
            learner.add_demonstrations(demos)
            learner.train(0)
            policy = learner.export_policy()
        demos.close()
        return policy

    def test_vins_shooting_is_refused_naming_the_kind(self):
        path = os.path.join(self.tmp.name, "vins.onnx")
        with self.vins_policy() as policy:
            self.assertEqual(policy.info().act_kind, lfd.ACT_PROCEDURE)
            with self.assertRaises(lfd.LFDError) as ctx:
                policy.export_onnx(path)
            self.assertEqual(ctx.exception.status_name, "LFD_E_UNSUPPORTED")
            self.assertIn("policy kind 'vins_shoot'", str(ctx.exception))
            self.assertFalse(os.path.exists(path))
            with self.assertRaises(lfd.LFDError) as ctx:
                policy.export_onnx_bytes()
            self.assertEqual(ctx.exception.status_name, "LFD_E_UNSUPPORTED")
            lfdp = os.path.join(self.tmp.name, "vins.lfdp")
            policy.save(lfdp)
        proc = run_cli("export", lfdp, "--onnx", path, timeout=scaled_timeout(60))
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn("LFD_E_UNSUPPORTED", proc.stderr)
        self.assertIn("vins_shoot", proc.stderr)
        self.assertFalse(os.path.exists(path))

    def test_bad_paths(self):
        with lfd.Policy.load(os.path.join(DATA, "golden_v1.lfdp")) as policy:
            with self.assertRaises(lfd.LFDError) as ctx:
                policy.export_onnx("")
            self.assertEqual(ctx.exception.status_name, "LFD_E_INVALID_ARGUMENT")
            self.assertIn("'path' is empty", str(ctx.exception))
            missing = os.path.join(self.tmp.name, "no_such_dir", "x.onnx")
            with self.assertRaises(lfd.LFDError) as ctx:
                policy.export_onnx(missing)
            self.assertEqual(ctx.exception.status_name, "LFD_E_IO")
            self.assertIn(missing, str(ctx.exception))


class CliExportTest(unittest.TestCase):
    def test_cli_writes_what_the_library_writes_and_keeps_existing_files(self):
        src = os.path.join(DATA, "golden_v1.lfdp")
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "golden.onnx")
            proc = run_cli("export", src, "--onnx", out)
            self.assertEqual(proc.returncode, 0, proc.stderr)
            self.assertIn("opset 13", proc.stdout)
            with lfd.Policy.load(src) as policy, open(out, "rb") as f:
                self.assertEqual(f.read(), policy.export_onnx_bytes())
            proc = run_cli("export", src, "--onnx", out)  # exists: refused without --force
            self.assertEqual(proc.returncode, 1)
            self.assertIn("--force", proc.stderr)
            self.assertEqual(run_cli("export", src, "--onnx", out, "--force").returncode, 0)
            proc = run_cli("export", src)  # --onnx is required
            self.assertEqual(proc.returncode, 2)


if __name__ == "__main__":
    unittest.main()
