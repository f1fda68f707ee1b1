// Tests of the offline soft-Q learners (sdk/learners/sprinql/: sprinql,
// iqlearn, sqil).
#include "learners/sprinql/sprinql.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numeric>

#include "core/error.h"
#include "data/checkpoint_io.h"
#include "data/policy_io.h"
#include "eval/evaluate.h"
#include "learners/learner_registry.h"
#include "policy/policy.h"
#include "unit/learners/ranked_demos.h"
#include "unit/nn/fd_check.h"
#include "unit/status_of.h"

namespace lfd {
namespace {

using lfd::testing::code_of;
using lfd::testing::ranked_point_reach;
using nn::testing::fd_rel_error;
using nn::testing::fd_rel_error_of_wrong;
using nn::testing::kFdTol;

Config tiny(Config extra = {}) {
  Config c = {{"hidden", "16,16"},      {"batch_size", "16"},    {"cql_samples", "3"},
              {"reward_steps", "50"},   {"reward_hidden", "16"}, {"reward_segments", "4"},
              {"steps", "200"},         {"seed", "3"}};
  for (const auto& kv : extra) c[kv.first] = kv.second;
  return c;
}

// tiny() without the keys a variant does not have.
Config tiny_for(const std::string& algo) {
  if (algo == "sprinql") return tiny();
  return Config{{"hidden", "16,16"}, {"batch_size", "16"}, {"steps", "150"}, {"seed", "3"}};
}

Dataset small_ranked() {
  std::unique_ptr<Env> env = make_env("builtin:point_reach", Config());
  return ranked_point_reach(*env, 3, 4, 4, 5);
}

void expect_critic_gradient_matches(SoftQLearner& l) {
  const Dataset ds = small_ranked();
  l.add_demonstrations(ds);
  const Rng rng(5);
  std::vector<nn::Vector> g;
  l.critic_loss_for_test(rng, &g);
  ASSERT_EQ(g.size(), l.critics_for_test().size());
  for (size_t k = 0; k < g.size(); ++k) {
    SCOPED_TRACE(k);
    nn::Mlp& head = l.critics_for_test().head(k);
    auto f = [&] { return l.critic_loss_for_test(rng, nullptr); };
    EXPECT_LT(fd_rel_error(head.params().data(), head.num_params(), f, g[k].data()), kFdTol);
    EXPECT_GT(fd_rel_error_of_wrong(head.params().data(), head.num_params(), f, g[k].data()),
              kFdTol);
  }
}

// Every term of the critic loss (v0, the weighted chi^2 term, the
// regularizer as the code and as the paper writes it, CQL) against central
// differences; tanh networks, so that no kink is crossed.
TEST(SprinqlTest, CriticLossGradientMatchesFiniteDifferences) {
  for (const char* relu : {"false", "true"}) {
    SCOPED_TRACE(relu);
    SoftQLearner l(tiny({{"activation", "tanh"}, {"rr_relu", relu}, {"reward_steps", "0"}}),
                   SoftQLearner::Variant::kSprinql);
    expect_critic_gradient_matches(l);
  }
  SoftQLearner sqil(Config{{"hidden", "16,16"}, {"batch_size", "16"}, {"activation", "tanh"}},
                    SoftQLearner::Variant::kSqil);
  expect_critic_gradient_matches(sqil);
}

TEST(SprinqlTest, WeightsFollowTheReferenceRewardAndSumToOne) {
  const Dataset ds = small_ranked();
  SoftQLearner l(tiny({{"reward_steps", "300"}, {"steps", "1"}, {"weights", "normalized"}}),
                 SoftQLearner::Variant::kSprinql);
  l.add_demonstrations(ds);
  l.train(0, nullptr, nullptr);
  const std::vector<double>& m = l.level_reward_means();
  ASSERT_EQ(m.size(), 3u);
  EXPECT_GT(m[0], m[1]);
  EXPECT_GT(m[0], m[2]);
  const std::vector<double> w = l.level_weights();
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12);
  EXPECT_GT(w[0], w[1]);
  const PolicySnapshot s = l.export_policy();
  EXPECT_EQ(s.metadata.at("levels"), "0,1,2");
  EXPECT_NE(s.metadata.at("level_weights").find(','), std::string::npos);
}

TEST(SprinqlTest, SnapshotActsAsTheInMemoryActorWithinTheBounds) {
  const Dataset ds = small_ranked();
  SoftQLearner l(tiny(), SoftQLearner::Variant::kSprinql);
  l.add_demonstrations(ds);
  EXPECT_EQ(code_of([&] { l.export_policy(); }), LFD_E_STATE);
  l.train(0, nullptr, nullptr);
  const Policy p(l.export_policy());
  Rng rng(1);
  for (int k = 0; k < 20; ++k) {
    float obs[6], a[2], b[2];
    for (float& v : obs) v = static_cast<float>(rng.uniform(-3, 3));
    p.act(obs, a);
    l.act(obs, b);
    EXPECT_NEAR(a[0], b[0], 1e-5);
    EXPECT_NEAR(a[1], b[1], 1e-5);
    EXPECT_LE(std::fabs(a[0]), 1.0f);
  }
}

std::vector<uint8_t> bytes_of(const Learner& l) { return serialize_checkpoint(l.save_state()); }

// The whole state but the count of iterate() calls (a resumed run splits
// its work into other calls).
std::vector<uint8_t> state_of(const Learner& l) {
  LearnerState st = l.save_state();
  st.u64s.erase("iteration");
  return serialize_checkpoint(st);
}

TEST(SprinqlTest, ResumeIsBitExactInEitherPhase) {
  const Dataset ds = small_ranked();
  for (const char* algo : {"sprinql", "iqlearn", "sqil"}) {
    SCOPED_TRACE(algo);
    std::unique_ptr<Learner> straight = make_learner(algo, tiny_for(algo));
    straight->add_demonstrations(ds);
    straight->train(0, nullptr, nullptr);
    // Stops inside the reference-reward phase (sprinql) and inside the soft-Q phase.
    for (uint64_t stop : {uint64_t{30}, uint64_t{120}}) {
      std::unique_ptr<Learner> first = make_learner(algo, tiny_for(algo));
      first->add_demonstrations(ds);
      first->train(stop, nullptr, nullptr);
      const std::vector<uint8_t> b = bytes_of(*first);
      std::unique_ptr<Learner> resumed = restore_learner(parse_checkpoint(b.data(), b.size()));
      resumed->train(0, nullptr, nullptr);
      EXPECT_EQ(state_of(*resumed), state_of(*straight)) << "stopped at " << stop;
      EXPECT_EQ(serialize_policy(resumed->export_policy()),
                serialize_policy(straight->export_policy()));
    }
  }
}

// Continuous mountain car ranked by quality: 2 expert episodes, 10 with
// 85% and 20 with 95% uniform random actions (which mostly fail). BC on all
// of it regresses to timid actions that never build the momentum; SPRINQL
// weights the levels by its reference reward and drives up the hill.
TEST(SprinqlTest, BeatsBcOnAllLevelsOnARankedBuiltinTask) {
  std::unique_ptr<Env> env = make_env("builtin:mountain_car?actions=continuous", Config());
  const Dataset ds = testing::ranked_mountain_car(*env);
  auto success = [&](Learner& l) {
    l.add_demonstrations(ds);
    l.train(0, nullptr, nullptr);
    return evaluate(Policy(l.export_policy()), *env, 20, 777).success_rate;
  };
  std::unique_ptr<Learner> bc = make_learner("bc", Config{{"hidden", "64,64"}});
  SoftQLearner sprinql(Config{{"hidden", "32,32"}, {"batch_size", "32"}, {"cql_samples", "4"},
                              {"steps", "1500"}, {"reward_steps", "300"}, {"reward_hidden", "32"},
                              {"reward_segments", "8"}, {"seed", "1"}},
                       SoftQLearner::Variant::kSprinql);
  const double bc_success = success(*bc), sprinql_success = success(sprinql);
  EXPECT_LE(bc_success, 0.2);
  EXPECT_GE(sprinql_success, 0.9);
  EXPECT_GT(sprinql.level_weights()[0], sprinql.level_weights()[2]);
}

TEST(SprinqlTest, KeysAreCheckedPerVariantAndUnboundedActionsAreRefused) {
  std::string msg;
  EXPECT_EQ(code_of([] { SoftQLearner l(Config{{"bogus", "1"}}, SoftQLearner::Variant::kSprinql); }),
            LFD_E_CONFIG);
  // IQ-Learn and SQIL have neither reward, regularizer nor CQL keys.
  EXPECT_EQ(code_of([] { SoftQLearner l(Config{{"cql_coef", "1"}}, SoftQLearner::Variant::kIqLearn); }),
            LFD_E_CONFIG);
  EXPECT_EQ(code_of([] { SoftQLearner l(Config{{"reward_steps", "1"}}, SoftQLearner::Variant::kSqil); }),
            LFD_E_CONFIG);
  EXPECT_EQ(code_of([] { SoftQLearner l(Config{{"weights", "best"}}, SoftQLearner::Variant::kSprinql); }),
            LFD_E_CONFIG);
  Dataset unbounded(3, ActionSpace::box(1));
  Episode ep;
  ep.quality_level = 0;
  ep.obs = {0, 0, 0, 1, 1, 1};
  ep.act = {0.5f};
  ep.rew = {0};
  unbounded.add_episode(ep);
  SoftQLearner l(tiny(), SoftQLearner::Variant::kSprinql);
  l.add_demonstrations(unbounded);
  EXPECT_EQ(code_of([&] { l.train(0, nullptr, nullptr); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("finite bounds"), std::string::npos) << msg;
  SoftQLearner none(tiny_for("iqlearn"), SoftQLearner::Variant::kIqLearn);
  EXPECT_EQ(code_of([&] { none.train(0, nullptr, nullptr); }), LFD_E_STATE);
}

}  // namespace
}  // namespace lfd

