// Tests of the "irpo" learner (sdk/learners/irpo/). The KL penalty's
// gradient and the frozen-actor warm-up are checked on the update itself
// (tests/unit/rl/ppo_update_test.cc: KlPenaltyGradientAloneMatchesFiniteDifferences,
// FrozenActorUpdatesOnlyTheCritic); the boosting operator in
// tests/unit/data/boost_test.cc.
#include "learners/irpo/irpo.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/checkpoint_io.h"
#include "data/policy_io.h"
#include "eval/evaluate.h"
#include "learners/bc/bc.h"
#include "learners/learner_registry.h"
#include "policy/policy.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

// The scripted expert of point_reach with heavy action noise: 80% reach the
// goal, slowly (docs/demos.md's expert+noise).
Dataset noisy_demos(Env& env, uint32_t episodes, float noise, uint64_t seed) {
  Dataset ds(env.spec().obs_dim, env.spec().act_space);
  ds.fields() = env.spec().fields;
  RecordOptions o;
  o.episodes = episodes;
  o.seed = seed;
  o.noise = noise;
  record(env, nullptr, o, ds);
  return ds;
}

std::vector<uint8_t> checkpoint_bytes(const Learner& l) {
  return serialize_checkpoint(l.save_state());
}

void run(Learner& l, Env& env, uint64_t steps) {
  l.set_env(&env);
  l.train(steps, nullptr, nullptr);
  l.set_env(nullptr);
}

TEST(IrpoTest, ConfigErrorsAreNamed) {
  std::string msg;
  EXPECT_EQ(code_of([] { IrpoLearner l(Config{{"bc_init_steps", "0"}}); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("bc_init_steps"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { IrpoLearner l(Config{{"boost_by", "shortest"}}); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("boost_by"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { IrpoLearner l(Config{{"kl_schedule", "cosine"}}); }), LFD_E_CONFIG);
  EXPECT_EQ(code_of([] { IrpoLearner l(Config{{"iterations", "0"}}); }), LFD_E_CONFIG);
  EXPECT_EQ(code_of([] { IrpoLearner l(Config{{"warmup_fraction", "1"}}); }), LFD_E_CONFIG);
  // Needs demonstrations and an env.
  auto env = make_env("builtin:point_reach", Config());
  IrpoLearner l(Config{{"steps", "64"}, {"steps_per_rollout", "32"}});
  EXPECT_EQ(code_of([&] { l.train(0, nullptr, nullptr); }), LFD_E_STATE);
  l.set_env(env.get());
  EXPECT_EQ(code_of([&] { l.train(0, nullptr, nullptr); }, &msg), LFD_E_STATE);
  EXPECT_NE(msg.find("demonstrations"), std::string::npos) << msg;
  EXPECT_EQ(code_of([&] { l.export_policy(); }), LFD_E_STATE);
}

// Small: two iterations of clone, one warm-up rollout, three RL rollouts
// and a boost (12 phase steps in all).
Config small_irpo(const std::string& schedule) {
  return {{"iterations", "2"},      {"steps", "256"},          {"steps_per_rollout", "32"},
          {"warmup_fraction", "0.25"}, {"epochs", "2"},        {"minibatch_size", "16"},
          {"hidden", "16"},         {"bc_init_steps", "40"},   {"bc_init_batch", "32"},
          {"select_every", "2"},    {"select_episodes", "2"},   {"kl_coef", "0.1"},
          {"kl_schedule", schedule}};
}

// Resumes from a checkpoint taken after every phase step (each boundary:
// after cloning, within and after the warm-up, within and after RL, after
// the boost) and checks it ends bit for bit where the whole run ends.
void expect_resume_at_every_boundary(const Config& cfg) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = noisy_demos(*env, 6, 0.5f, 3);
  IrpoLearner whole(cfg);
  whole.add_demonstrations(demos);
  whole.set_env(env.get());
  std::vector<std::vector<uint8_t>> at;
  std::vector<IrpoLearner::Phase> phases;
  ProgressReporter none(nullptr, nullptr, "train", 0);
  at.push_back(checkpoint_bytes(whole));  // before anything: the demos travel along
  phases.push_back(whole.phase());
  while (!whole.finished()) {
    whole.iterate(0, none);
    at.push_back(checkpoint_bytes(whole));
    phases.push_back(whole.phase());
  }
  whole.set_env(nullptr);
  ASSERT_EQ(at.size(), 13u);
  // Every phase was a boundary.
  for (auto p : {IrpoLearner::Phase::kClone, IrpoLearner::Phase::kWarmup,
                 IrpoLearner::Phase::kRl, IrpoLearner::Phase::kBoost, IrpoLearner::Phase::kDone})
    EXPECT_NE(std::find(phases.begin(), phases.end(), p), phases.end());
  const std::vector<uint8_t>& end = at.back();
  const std::vector<uint8_t> policy = serialize_policy(whole.export_policy());
  for (size_t i = 0; i + 1 < at.size(); ++i) {
    std::unique_ptr<Learner> r = restore_learner(parse_checkpoint(at[i].data(), at[i].size()));
    auto e2 = make_env("builtin:point_reach", Config());
    run(*r, *e2, 0);
    EXPECT_TRUE(r->finished()) << i;
    EXPECT_EQ(checkpoint_bytes(*r), end) << "resumed after phase step " << i;
    EXPECT_EQ(serialize_policy(r->export_policy()), policy) << i;
  }
}

TEST(IrpoTest, ResumeAtEveryPhaseBoundaryIsBitIdentical) {
  expect_resume_at_every_boundary(small_irpo("fixed"));
}

TEST(IrpoTest, ResumeWithAnEmaReferenceIsBitIdentical) {
  expect_resume_at_every_boundary(small_irpo("ema"));
}

TEST(IrpoTest, ResumeWithCloneFromBestIsBitIdentical) {
  Config c = small_irpo("fixed");
  c["clone_from"] = "best";
  expect_resume_at_every_boundary(c);
}

TEST(IrpoTest, BudgetIsSplitOverIterationsAndTheWarmupKeepsTheActor) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = noisy_demos(*env, 6, 0.5f, 3);
  IrpoLearner l(small_irpo("fixed"));
  l.add_demonstrations(demos);
  l.set_env(env.get());
  EXPECT_EQ(l.default_budget(), 256u);
  ProgressReporter none(nullptr, nullptr, "train", 0);
  l.iterate(0, none);  // clone
  ASSERT_EQ(l.phase(), IrpoLearner::Phase::kWarmup);
  const rl::ActorCritic cloned = l.model();
  EXPECT_EQ(cloned.pi().params(), l.reference().pi().params());
  l.iterate(0, none);  // the warm-up rollout
  EXPECT_EQ(l.phase(), IrpoLearner::Phase::kRl);
  EXPECT_EQ(l.steps_done(), 32u);
  EXPECT_EQ(l.model().pi().params(), cloned.pi().params());
  EXPECT_EQ(l.model().log_std(), cloned.log_std());
  EXPECT_NE(l.model().vf().params(), cloned.vf().params());
  l.iterate(0, none);  // RL moves the actor
  EXPECT_NE(l.model().pi().params(), cloned.pi().params());
  while (!l.finished()) l.iterate(0, none);
  EXPECT_EQ(l.steps_done(), 256u);
  EXPECT_EQ(l.iteration_index(), 2u);
  ASSERT_EQ(l.history().size(), 2u);
  // The second iteration cloned the boosted demonstrations of the first.
  EXPECT_EQ(l.history()[1].demos, l.history()[0].boosted_demos);
  EXPECT_EQ(l.history()[0].replaced + l.history()[0].added + l.history()[0].rejected, 6.0);
  // boost_by=off keeps the demonstrations.
  Config off = small_irpo("fixed");
  off["boost_by"] = "off";
  IrpoLearner k(off);
  k.add_demonstrations(demos);
  run(k, *env, 0);
  EXPECT_EQ(k.history()[1].demos, 6.0);
  EXPECT_EQ(k.history()[0].boosted_demos, 6.0);
  const PolicySnapshot s = k.export_policy();
  EXPECT_NE(s.metadata.at("irpo_iterations").find("iteration=2 demos=6"), std::string::npos)
      << s.metadata.at("irpo_iterations");
}

// clone_from=best: iteration 2 clones onto a copy of the best policy (with
// its observation statistics), so with a vanishing cloning step it starts
// where iteration 1's best policy is, return for return; the default clones
// onto a new network.
TEST(IrpoTest, CloneFromBestStartsIterationTwoAtTheBestPolicy) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = noisy_demos(*env, 6, 0.5f, 3);
  ProgressReporter none(nullptr, nullptr, "train", 0);
  for (const std::string from : {"best", "scratch"}) {
    Config c = small_irpo("fixed");
    c["clone_from"] = from;
    c["bc_init_lr"] = "1e-8";
    IrpoLearner l(c);
    l.add_demonstrations(demos);
    l.set_env(env.get());
    while (l.history().size() < 2 || l.phase() == IrpoLearner::Phase::kClone) {
      if (l.phase() == IrpoLearner::Phase::kClone && l.history().size() == 1) {
        const rl::ActorCritic best = l.best();
        l.iterate(0, none);  // iteration 2's clone
        const float diff = (l.model().pi().params() - best.pi().params()).cwiseAbs().maxCoeff();
        const auto& h = l.history();
        if (from == "best") {
          EXPECT_LT(diff, 1e-4f);
          EXPECT_NEAR(h[1].bc_return, h[0].best_return, 1e-3 * std::abs(h[0].best_return) + 1e-3);
        } else {
          EXPECT_GT(diff, 1e-2f);
        }
        break;
      }
      l.iterate(0, none);
    }
    ASSERT_EQ(l.history().size(), 2u) << from;
  }
}

// The behaviour the method is for: from noisy, slow demonstrations of
// point_reach, IRPO's policy reaches the goal more often and sooner than
// behavior cloning on the same demonstrations (the bc learner, Gaussian NLL),
// and its demonstrations get shorter and more successful.
TEST(IrpoTest, BeatsBehaviorCloningOnNoisyDemonstrations) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = noisy_demos(*env, 20, 0.8f, 0);
  IrpoLearner irpo(Config{{"iterations", "3"}, {"steps", "30000"}, {"steps_per_rollout", "1024"},
                          {"bc_init_steps", "2000"}, {"epochs", "5"}});
  irpo.add_demonstrations(demos);
  run(irpo, *env, 0);
  // The same network as irpo's policy.
  BcLearner bc(Config{{"loss", "gaussian_nll"}, {"hidden", "64,64"}, {"activation", "tanh"},
                      {"steps", "5000"}});
  bc.add_demonstrations(demos);
  bc.train(0, nullptr, nullptr);
  const EvalResult ri = evaluate(Policy(irpo.export_policy()), *env, 50, 777);
  const EvalResult rb = evaluate(Policy(bc.export_policy()), *env, 50, 777);
  EXPECT_GT(ri.success_rate, rb.success_rate + 0.15) << ri.success_rate << " vs " << rb.success_rate;
  EXPECT_GT(ri.mean_return, rb.mean_return + 5.0) << ri.mean_return << " vs " << rb.mean_return;
  const auto& h = irpo.history();
  ASSERT_EQ(h.size(), 3u);
  EXPECT_GT(ri.mean_return, h[0].bc_return);  // better than its own first BC too
  EXPECT_LT(h[2].demo_length, h[0].demo_length);
  EXPECT_GE(h[2].demo_success, h[0].demo_success);
}

TEST(IrpoTest, RegisteredAndDocumentedDefaults) {
  std::unique_ptr<Learner> l = make_learner("irpo", Config());
  ASSERT_TRUE(l);
  EXPECT_TRUE(l->online());
  const Config& c = l->resolved_config();
  EXPECT_EQ(c.at("iterations"), "3");
  EXPECT_EQ(c.at("bc_init_loss"), "nll");
  EXPECT_EQ(c.at("boost_by"), "length");
  EXPECT_EQ(c.at("kl_schedule"), "fixed");
}

}  // namespace
}  // namespace lfd
