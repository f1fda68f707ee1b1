// Tests of the "softguide" learner (sdk/learners/softguide/). The dual, the
// MMD^2 estimator and the constrained line search are tested on their own
// (tests/unit/rl/constrained_step_test.cc, demo_discrepancy_test.cc).
#include "learners/softguide/softguide.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/checkpoint_io.h"
#include "data/policy_io.h"
#include "eval/evaluate.h"
#include "learners/learner_registry.h"
#include "learners/ppo/ppo.h"
#include "policy/policy.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

const char* kSparseCar = "builtin:mountain_car?actions=continuous&reward=sparse";

// One noisy expert trajectory, as the authors' demonstration files hold.
Dataset one_demo(Env& env) {
  Dataset ds(env.spec().obs_dim, env.spec().act_space);
  ds.fields() = env.spec().fields;
  RecordOptions o;
  o.episodes = 1;
  o.noise = 0.3f;
  record(env, nullptr, o, ds);
  return ds;
}

void run(Learner& l, Env& env, uint64_t steps) {
  l.set_env(&env);
  l.train(steps, nullptr, nullptr);
  l.set_env(nullptr);
}

TEST(SoftguideTest, ConfigErrorsAreNamed) {
  std::string msg;
  EXPECT_EQ(code_of([] { SoftguideLearner l(Config{{"mode", "lagrange"}}); }, &msg),
            LFD_E_CONFIG);
  EXPECT_NE(msg.find("mode"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { SoftguideLearner l(Config{{"tolerance", "0"}}); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("never opens"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { SoftguideLearner l(Config{{"discrepancy", "kl"}}); }), LFD_E_CONFIG);
  SoftguideLearner ok(Config{{"tolerance", "0"}, {"tolerance_schedule", "linear"}});
  EXPECT_DOUBLE_EQ(ok.tolerance(100), 1.0);
  SoftguideLearner geo(Config{{"tolerance", "0.1"}, {"tolerance_rate", "0.5"},
                              {"tolerance_max", "0.2"}});
  EXPECT_DOUBLE_EQ(geo.tolerance(1), 0.15);
  EXPECT_DOUBLE_EQ(geo.tolerance(5), 0.2);
  // Demonstrations are required, and of box actions.
  auto env = make_env(kSparseCar, Config());
  SoftguideLearner none(Config{{"steps_per_rollout", "64"}});
  none.set_env(env.get());
  EXPECT_EQ(code_of([&] { none.train(64, nullptr, nullptr); }, &msg), LFD_E_STATE);
  EXPECT_NE(msg.find("demonstrations"), std::string::npos) << msg;
  Dataset discrete(2, ActionSpace::discrete(3));
  EXPECT_EQ(code_of([&] { none.add_demonstrations(discrete); }), LFD_E_UNSUPPORTED);
}

// The paper's claim on its first task: on sparse continuous mountain car the
// guided policy reaches the goal from one noisy demonstration within a budget
// where PPO, exploring alone, does not.
TEST(SoftguideTest, ReachesTheSparseGoalWherePpoDoesNot) {
  auto env = make_env(kSparseCar, Config());
  const Dataset demo = one_demo(*env);
  ASSERT_TRUE(demo.episodes()[0].success());
  for (uint64_t seed : {0, 1}) {
    const Config cfg = {{"steps", "10000"}, {"seed", std::to_string(seed)}};
    SoftguideLearner guided(cfg);
    guided.add_demonstrations(demo);
    run(guided, *env, 0);
    PpoLearner alone(cfg);
    run(alone, *env, 0);
    const EvalResult g = evaluate(Policy(guided.export_policy()), *env, 10, 500);
    const EvalResult p = evaluate(Policy(alone.export_policy()), *env, 10, 500);
    EXPECT_GE(g.success_rate, 0.9) << seed;
    EXPECT_LE(p.success_rate, 0.1) << seed;
  }
}

// Far from the demonstrations under a tiny tolerance, the first step finds no
// feasible point in the trust region and recovers by minimizing D until it is
// under the tolerance.
TEST(SoftguideTest, RecoveryReachesFeasibility) {
  auto env = make_env(kSparseCar, Config());
  const Dataset demo = one_demo(*env);
  SoftguideLearner l(Config{{"steps_per_rollout", "256"}, {"tolerance", "0.003"},
                            {"tolerance_relative", "false"}, {"tolerance_rate", "0"},
                            {"discrepancy", "mmd"},
                            {"recovery_steps", "2000"}});
  l.add_demonstrations(demo);
  run(l, *env, 256);
  const SoftguideStats& g = l.last_guidance();
  EXPECT_EQ(g.which, rl::ConstraintCase::kInfeasible);
  EXPECT_GT(g.discrepancy, g.tolerance);
  EXPECT_GT(g.recovery_steps, 0u);
  EXPECT_LT(g.recovery_steps, 2000u);
  EXPECT_LT(g.discrepancy_after, g.tolerance);
  // Near the tolerance from then on (the observation statistics move with
  // each rollout, so D does too): the next step is a dual one, which never
  // increases D beyond the tolerance or above where it started.
  run(l, *env, 256);
  const SoftguideStats& n = l.last_guidance();
  EXPECT_EQ(n.which, rl::ConstraintCase::kDual);
  EXPECT_LE(n.discrepancy_after, std::max(n.tolerance, n.discrepancy) + 1e-9);
}

// recovery_when=over: an iteration that starts over the tolerance recovers
// (Adam on D until D < d) even where the linearized problem is feasible and
// the default takes the dual step.
TEST(SoftguideTest, RecoveryWhenOverRecoversWhereTheDefaultTakesTheDualStep) {
  auto env = make_env(kSparseCar, Config());
  const Dataset demo = one_demo(*env);
  for (const std::string when : {"infeasible", "over"}) {
    SoftguideLearner l(Config{{"steps_per_rollout", "256"}, {"tolerance", "0.5"},
                              {"tolerance_rate", "0"}, {"recovery_when", when},
                              {"recovery_steps", "2000"}});
    l.add_demonstrations(demo);
    run(l, *env, 256);
    const SoftguideStats& g = l.last_guidance();
    EXPECT_GT(g.discrepancy, g.tolerance) << when;
    if (when == "infeasible") {
      EXPECT_EQ(g.which, rl::ConstraintCase::kDual);
      EXPECT_EQ(g.recovery_steps, 0u);
    } else {
      EXPECT_EQ(g.which, rl::ConstraintCase::kInfeasible);
      EXPECT_GT(g.recovery_steps, 0u);
      EXPECT_LT(g.recovery_steps, 2000u);
      EXPECT_LT(g.discrepancy_after, g.tolerance);
    }
  }
}

TEST(SoftguideTest, ImitationAndPenaltyModesPullTowardsTheDemonstration) {
  auto env = make_env(kSparseCar, Config());
  const Dataset demo = one_demo(*env);
  for (const char* mode : {"imitate", "penalty"}) {
    SoftguideLearner l(Config{{"mode", mode}, {"steps_per_rollout", "256"}, {"discrepancy", "l2"},
                              {"penalty_coef", "100"}});
    l.add_demonstrations(demo);
    run(l, *env, 256);
    const double first = l.last_guidance().discrepancy;
    run(l, *env, 256 * 9);
    EXPECT_LT(l.last_guidance().discrepancy_after, 0.5 * first) << mode;
  }
}

// POfD: the discriminator learns to tell the policy's pairs from the
// demonstration's (better than chance, and better with training), and the
// shaping -lambda log D is a bonus.
TEST(SoftguideTest, PofdDiscriminatorLearnsAndShapesTheReward) {
  auto env = make_env(kSparseCar, Config());
  const Dataset demo = one_demo(*env);
  SoftguideLearner l(Config{{"mode", "pofd"}, {"steps_per_rollout", "256"}, {"pofd_coef", "1"},
                            {"pofd_steps", "50"}, {"discrepancy", "l2"}});
  l.add_demonstrations(demo);
  run(l, *env, 256);
  const SoftguideStats first = l.last_guidance();
  EXPECT_LT(first.disc_loss, std::log(2.0));  // better than chance
  EXPECT_GT(first.shaping, 0.0);              // -log D >= 0
  run(l, *env, 256 * 15);
  EXPECT_LT(l.last_guidance().disc_loss, first.disc_loss);
  EXPECT_GT(l.last_guidance().shaping, 0.0);
}

TEST(SoftguideTest, CheckpointResumeIsBitIdentical) {
  auto env = make_env(kSparseCar, Config());
  const Dataset demo = one_demo(*env);
  for (const char* mode : {"constrained", "pofd"}) {
  const Config cfg = {{"steps_per_rollout", "128"}, {"hidden", "16"}, {"tolerance", "0.5"},
                      {"mode", mode}};
  SoftguideLearner whole(cfg);
  whole.add_demonstrations(demo);
  run(whole, *env, 4 * 128);
  for (uint64_t at : {0, 2}) {
    SoftguideLearner first(cfg);
    first.add_demonstrations(demo);
    if (at) run(first, *env, at * 128);
    const std::vector<uint8_t> bytes = serialize_checkpoint(first.save_state());
    std::unique_ptr<Learner> r = restore_learner(parse_checkpoint(bytes.data(), bytes.size()));
    auto e2 = make_env(kSparseCar, Config());
    run(*r, *e2, (4 - at) * 128);
    EXPECT_EQ(serialize_checkpoint(r->save_state()), serialize_checkpoint(whole.save_state()))
        << at;
    EXPECT_EQ(serialize_policy(r->export_policy()), serialize_policy(whole.export_policy()))
        << mode << " " << at;
  }
  }
}

}  // namespace
}  // namespace lfd
