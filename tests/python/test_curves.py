"""Learning curves: every registered learner writes one (`curve_file`) with an
evaluation in it. Its own module (ctest python_test_curves) because it trains all
twelve learners: the release suite runs it; scripts/sanitize.sh leaves it out, as
it does the other learning runs (the learners' code runs sanitized in their own
tests)."""

import csv
import unittest

from _common import CliTestCase, run_cli as run

ENV = "builtin:point_reach"


def configs(*items):
    """--config K=V for each item (the flag takes one pair)."""
    return [arg for item in items for arg in ("--config", item)]


class CurvesTest(CliTestCase):
    def test_every_learner_writes_a_learning_curve(self):
        # Two ranked levels (the ranked learners need them), small networks, tiny budgets.
        good, bad = self.path("good.lfdd"), self.path("bad.lfdd")
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "10", "--noise", "0.1",
                          "--level", "0", "-o", good))
        self.assertOk(run("demos", "record", "--env", ENV, "--episodes", "10", "--noise", "0.8",
                          "--level", "1", "--seed", "100", "-o", bad))
        small = {
            "bc": ["steps=600"],
            "ppo": ["steps=1024", "steps_per_rollout=256"],
            "trpo": ["steps=1024", "steps_per_rollout=256"],
            "irpo": ["steps=1536", "steps_per_rollout=256", "iterations=2"],
            "softguide": ["steps=1024", "steps_per_rollout=256"],
            "vins": ["bc_steps=50", "bc_hidden=16", "steps=1000", "value_hidden=16",
                     "model_hidden=16", "k=8"],
            "vins_rl": ["vins_bc_steps=50", "vins_steps=500", "vins_value_hidden=16",
                        "vins_model_hidden=16", "vins_bc_hidden=16", "vins_k=8", "steps=600",
                        "stage_steps=200"],
            "sprinql": ["reward_steps=200", "steps=1000"],
            "iqlearn": ["steps=1000"],
            "sqil": ["steps=1000"],
            "dwbc": ["steps=1000"],
            "demodice": ["steps=1000"],
        }
        names = run("train", "--help").stdout
        for algo, keys in small.items():
            with self.subTest(algo=algo):
                self.assertIn(algo, names)
                curve = self.path(algo + ".csv")
                proc = run("train", "--algo", algo, "--demos", good, "--demos", bad, "--env", ENV,
                           "--eval-episodes", "0", "-o", self.path(algo + ".lfdp"),
                           *configs("curve_file=" + curve, "eval_every=500", "eval_episodes=2",
                                    *(keys if algo.startswith("vins") else keys + ["hidden=16"])))
                self.assertOk(proc)
                with open(curve) as f:
                    rows = list(csv.DictReader(f))
                self.assertGreaterEqual(len(rows), 1)
                self.assertEqual(list(rows[0])[:2], ["steps", "wall_seconds"])
                self.assertTrue(any(r["eval_return"] != "" for r in rows),
                                "%s evaluated its policy in the curve" % algo)


if __name__ == "__main__":
    unittest.main()
