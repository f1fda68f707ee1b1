// Tests of the "trpo" learner (sdk/learners/trpo/).
#include "learners/learner_registry.h"
#include "learners/trpo/trpo.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "core/error.h"
#include "data/checkpoint_io.h"
#include "data/policy_io.h"
#include "eval/evaluate.h"
#include "policy/policy.h"
#include "rl/fisher.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

void run(Learner& l, Env& env, uint64_t steps) {
  l.set_env(&env);
  l.train(steps, nullptr, nullptr);
  l.set_env(nullptr);
}

// The policy view of a (copied) model, as the learner builds it.
rl::PolicyRef view(rl::ActorCritic& ac) {
  rl::PolicyRef p;
  p.net = &ac.pi();
  p.head.categorical = ac.discrete();
  if (!ac.discrete()) {
    p.log_std = &ac.log_std();
    p.head.gaussian.act_dim = ac.act_space().dim;
    p.head.gaussian.log_std_min = rl::ActorCritic::kLogStdMin;
    p.head.gaussian.log_std_max = rl::ActorCritic::kLogStdMax;
  }
  return p;
}

TEST(TrpoLearnerTest, ConfigErrorsAreNamed) {
  std::string msg;
  EXPECT_EQ(code_of([] { TrpoLearner l(Config{{"max_kl_div", "0.01"}}); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("max_kl_div"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { TrpoLearner l(Config{{"max_kl", "0"}}); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("max_kl"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { TrpoLearner l(Config{{"critic", "sgd"}}); }), LFD_E_CONFIG);
  EXPECT_EQ(code_of([] { TrpoLearner l(Config{{"cg_iters", "0"}}); }), LFD_E_CONFIG);
  EXPECT_EQ(code_of([] { TrpoLearner l(Config{{"backtrack", "1.5"}}); }), LFD_E_CONFIG);
  EXPECT_EQ(code_of([] { TrpoLearner l(Config{{"num_envs", "2"}, {"num_threads", "3"}}); }, &msg),
            LFD_E_CONFIG);
  EXPECT_NE(msg.find("num_threads"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { TrpoLearner l(Config{{"eval_every", "-1"}}); }), LFD_E_CONFIG);
  EXPECT_EQ(code_of([] { make_learner("trpo", Config{{"lr", "0.1"}}); }), LFD_E_CONFIG);
}

TEST(TrpoLearnerTest, DefaultsFollowSeeds) {
  auto l = make_learner("trpo", Config());
  EXPECT_TRUE(l->online());
  EXPECT_FALSE(l->trained());
  EXPECT_EQ(l->default_budget(), 1000000u);
  EXPECT_EQ(code_of([&] { l->train(10, nullptr, nullptr); }), LFD_E_STATE);
  EXPECT_EQ(code_of([&] { l->export_policy(); }), LFD_E_STATE);
  const auto& o = static_cast<TrpoLearner&>(*l).step_options();
  EXPECT_EQ(o.max_kl, 0.01);
  EXPECT_EQ(o.damping, 0.01f);
  EXPECT_EQ(o.cg.max_iterations, 20);
  EXPECT_EQ(o.line_search_steps, 10);
  EXPECT_EQ(o.backtrack, 0.5);
  EXPECT_EQ(o.accept_ratio, 0.1);
}

// Every accepted step stays inside the trust region, measured independently
// on the rollout the step used: mean KL(old || new) <= max_kl.
void expect_steps_in_trust_region(const std::string& env_spec, const Config& cfg, int iters) {
  auto env = make_env(env_spec, Config());
  TrpoLearner l(cfg);
  l.set_env(env.get());
  int accepted = 0;
  for (int i = 0; i < iters; ++i) {
    rl::ActorCritic before = l.iterations() == 0 ? rl::ActorCritic() : l.model();
    ProgressReporter progress(nullptr, nullptr, "train", 0);
    l.iterate(0, progress);
    if (i == 0) continue;  // the model is built by the first iteration
    const TrpoIterationStats& st = l.last_stats();
    rl::ActorCritic after = l.model();
    const rl::PolicyDist old = rl::policy_distribution(view(before), l.buffer().obs);
    const double kl = rl::policy_mean_kl(view(after), l.buffer().obs, old, nullptr);
    if (st.step.accepted) {
      ++accepted;
      EXPECT_LE(kl, l.step_options().max_kl * (1 + 1e-4)) << "iteration " << i;
      EXPECT_NEAR(kl, st.step.kl, 1e-4 * l.step_options().max_kl + 1e-9);
      EXPECT_GT(st.step.improvement, 0.0);
      EXPECT_GT(st.step.step_fraction, 0.0);
    } else {
      EXPECT_EQ(kl, 0.0);
      EXPECT_EQ(before.pi().params(), after.pi().params());
    }
  }
  EXPECT_GE(accepted, iters / 2);
}

TEST(TrpoLearnerTest, AcceptedStepsKeepTheKlBoundGaussian) {
  expect_steps_in_trust_region("builtin:pendulum",
                               {{"num_envs", "2"}, {"steps_per_rollout", "200"},
                                {"hidden", "32,32"}},
                               6);
}

TEST(TrpoLearnerTest, AcceptedStepsKeepTheKlBoundCategorical) {
  expect_steps_in_trust_region("builtin:mountain_car",
                               {{"steps_per_rollout", "256"}, {"max_kl", "0.02"},
                                {"hidden", "16"}, {"normalize_advantages", "true"}},
                               8);
}


std::vector<uint8_t> checkpoint_bytes(const Learner& l) {
  return serialize_checkpoint(l.save_state());
}

// Checkpoint after k = 2 iterations, restore, run 2 more: the same
// parameters, optimizer and collector state (checkpoint bytes) and policy
// as 4 uninterrupted iterations.
void expect_resume_is_bit_identical(const Config& cfg, const std::string& spec) {
  auto e1 = make_env(spec, Config());
  TrpoLearner whole(cfg);
  const uint64_t per = whole.steps_per_iteration();
  run(whole, *e1, 4 * per);
  EXPECT_EQ(whole.iterations(), 4u);

  auto e2 = make_env(spec, Config());
  TrpoLearner first(cfg);
  run(first, *e2, 2 * per);
  const std::vector<uint8_t> bytes = checkpoint_bytes(first);
  std::unique_ptr<Learner> resumed = restore_learner(parse_checkpoint(bytes.data(), bytes.size()));
  EXPECT_EQ(resumed->algorithm(), "trpo");
  EXPECT_EQ(resumed->steps_done(), 2 * per);
  auto e3 = make_env(spec, Config());  // a new env object, as after loading
  run(*resumed, *e3, 2 * per);

  EXPECT_EQ(resumed->steps_done(), whole.steps_done());
  EXPECT_EQ(checkpoint_bytes(*resumed), checkpoint_bytes(whole));
  EXPECT_EQ(serialize_policy(resumed->export_policy()), serialize_policy(whole.export_policy()));
  EXPECT_EQ(static_cast<TrpoLearner&>(*resumed).model().vf().params(), whole.model().vf().params());
  // And the run did learn something: the policy moved.
  EXPECT_NE(serialize_policy(first.export_policy()), serialize_policy(whole.export_policy()));
}

TEST(TrpoLearnerTest, CheckpointResumeIsBitIdenticalLbfgsCritic) {
  expect_resume_is_bit_identical({{"num_envs", "3"}, {"num_threads", "2"},
                                  {"steps_per_rollout", "48"}, {"hidden", "16,16"},
                                  {"normalize_reward", "true"}},
                                 "builtin:pendulum");
}

TEST(TrpoLearnerTest, CheckpointResumeIsBitIdenticalAdamCritic) {
  expect_resume_is_bit_identical({{"num_envs", "2"}, {"steps_per_rollout", "64"},
                                  {"hidden", "16"}, {"critic", "adam"}, {"critic_epochs", "2"},
                                  {"critic_minibatch", "32"}, {"normalize_advantages", "true"}},
                                 "builtin:mountain_car");
}

TEST(TrpoLearnerTest, SameSeedSameResultAndSeedsDiffer) {
  auto env = make_env("builtin:point_reach", Config());
  const Config cfg = {{"num_envs", "2"}, {"steps_per_rollout", "64"}, {"hidden", "16"}};
  TrpoLearner a(cfg), b(cfg);
  Config other = cfg;
  other["seed"] = "1";
  TrpoLearner c(other);
  run(a, *env, 256);
  run(b, *env, 256);
  run(c, *env, 256);
  EXPECT_EQ(serialize_policy(a.export_policy()), serialize_policy(b.export_policy()));
  EXPECT_NE(serialize_policy(a.export_policy()), serialize_policy(c.export_policy()));
  EXPECT_EQ(a.export_policy().algorithm, "trpo");
}

TEST(TrpoLearnerTest, RejectsAnEnvOfAnotherShapeAfterTraining) {
  auto env = make_env("builtin:pendulum", Config());
  TrpoLearner l(Config{{"steps_per_rollout", "16"}});
  run(l, *env, 16);
  auto other = make_env("builtin:point_reach", Config());
  EXPECT_EQ(code_of([&] { l.set_env(other.get()); }), LFD_E_DIMENSION);
}

TEST(TrpoLearnerTest, ImprovesPendulumWithinASmallBudget) {
  // 20000 env steps (20 iterations of 4 x 250), about 0.25 s of CPU in
  // Release. Measured deterministic returns (20 episodes) for seeds 0..11:
  // -207 -221 -208 -212 -634 -508 -271 -614 -211 -192 -253 -387; the policy
  // after the first iteration gets -1159..-1421 and uniformly random torques
  // about -1200 (docs/learners/trpo.md).
  auto env = make_env("builtin:pendulum", Config());
  Rng rng(3);
  double random_return = 0;
  const int episodes = 20;
  for (int e = 0; e < episodes; ++e) {
    float obs[3], act[1];
    env->reset(1000 + e, obs);
    for (;;) {
      act[0] = static_cast<float>(rng.uniform(-2, 2));
      const StepResult r = env->step(act, obs);
      random_return += r.reward;
      if (r.end_flags) break;
    }
  }
  random_return /= episodes;
  const double threshold = -800.0;
  EXPECT_LT(random_return, threshold);

  TrpoLearner l(Config{{"num_envs", "4"}, {"steps_per_rollout", "250"}, {"gamma", "0.9"},
                       {"max_kl", "0.02"}, {"hidden", "32,32"}, {"steps", "20000"}});
  l.set_env(env.get());
  ProgressReporter progress(nullptr, nullptr, "train", 0);
  l.iterate(0, progress);
  const double first = evaluate(Policy(l.export_policy()), *env, episodes, 1000).mean_return;
  EXPECT_LT(first, threshold);
  l.train(0, nullptr, nullptr);
  EXPECT_TRUE(l.finished());
  EXPECT_EQ(l.steps_done(), 20000u);
  const EvalResult r = evaluate(Policy(l.export_policy()), *env, episodes, 1000);
  EXPECT_GT(r.mean_return, threshold) << "first " << first << " random " << random_return;
  EXPECT_GT(r.mean_return, first + 300.0);
}

TEST(TrpoLearnerTest, WritesItsCurveColumns) {
  const std::string path = ::testing::TempDir() + "trpo_curve_test.csv";
  std::remove(path.c_str());
  auto env = make_env("builtin:pendulum", Config());
  TrpoLearner l(Config{{"steps_per_rollout", "100"}, {"hidden", "8"}, {"curve_file", path},
                       {"eval_every", "200"}, {"eval_episodes", "1"}});
  run(l, *env, 300);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::string text;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  std::remove(path.c_str());
  const size_t eol = text.find('\n');
  ASSERT_NE(eol, std::string::npos);
  const std::string header = text.substr(0, eol);
  EXPECT_NE(header.find(",surrogate,expected_improvement,kl,step_fraction,value_loss,entropy"),
            std::string::npos)
      << header;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);  // header + 3 iterations
  // One row per iteration, the last at 300 env steps.
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  EXPECT_EQ(last.rfind("300,", 0), 0u) << last;
}

}  // namespace
}  // namespace lfd
