#include "eval/evaluate.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"

namespace lfd {
namespace {

// A policy that always outputs zero: its "pi" has zero weights.
Policy zero_policy(uint32_t obs_dim, uint32_t act_dim) {
  PolicySnapshot s;
  s.algorithm = "zero";
  s.obs_dim = obs_dim;
  s.act_space = ActionSpace::box(act_dim, std::vector<float>(act_dim, -1),
                                 std::vector<float>(act_dim, 1));
  Rng rng(0);
  nn::MlpSpec spec;
  spec.input_dim = obs_dim;
  spec.output_dim = act_dim;
  nn::Mlp net(spec, rng);
  net.params().setZero();
  s.networks.push_back(net.to_data("pi"));
  return Policy(s);
}

TEST(EvaluateTest, AZeroPolicyNeverReachesTheGoalAndRunsToTheHorizon) {
  auto env = make_env("builtin:point_reach", {});
  Policy p = zero_policy(6, 2);
  const EvalResult r = evaluate(p, *env, 5, 0);
  EXPECT_EQ(r.episodes, 5u);
  EXPECT_EQ(r.success_rate, 0.0);
  EXPECT_EQ(r.mean_length, 50.0);
  EXPECT_EQ(r.mean_return, -50.0);
  EXPECT_EQ(r.std_return, 0.0);
}

TEST(EvaluateTest, MismatchedDimensionsAreRefused) {
  auto env = make_env("builtin:pendulum", {});
  Policy p = zero_policy(6, 2);
  try {
    evaluate(p, *env, 1, 0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_DIMENSION);
  }
}

TEST(RecordTest, NoiseLowersQualityAndOnlySuccessfulFilters) {
  auto env = make_env("builtin:mountain_car", {});
  Dataset clean(2, ActionSpace::discrete(3)), noisy(2, ActionSpace::discrete(3));
  RecordOptions o;
  o.episodes = 20;
  record(*env, nullptr, o, clean);
  o.noise = 0.5f;
  o.quality_level = 1;
  record(*env, nullptr, o, noisy);
  EXPECT_GT(clean.level_stats()[0].mean_return, noisy.level_stats()[0].mean_return);
  EXPECT_EQ(noisy.level_stats()[0].level, 1);
  Dataset ok(2, ActionSpace::discrete(3));
  o.only_successful = true;
  record(*env, nullptr, o, ok);
  EXPECT_EQ(ok.episodes().size(), 20u);
  EXPECT_EQ(ok.level_stats()[0].success_rate, 1.0);
  EXPECT_EQ(ok.fields().size(), 2u);  // copied from the env
  EXPECT_EQ(ok.metadata().at("task"), "builtin:mountain_car");
}

TEST(RecordTest, SameSeedRecordsTheSameEpisodes) {
  auto env = make_env("builtin:point_reach", {});
  Dataset a(6, ActionSpace::box(2)), b(6, ActionSpace::box(2));
  RecordOptions o;
  o.episodes = 3;
  o.noise = 0.3f;
  o.seed = 77;
  record(*env, nullptr, o, a);
  record(*env, nullptr, o, b);
  ASSERT_EQ(a.episodes().size(), b.episodes().size());
  for (size_t i = 0; i < a.episodes().size(); ++i) {
    EXPECT_EQ(a.episodes()[i].obs, b.episodes()[i].obs);
    EXPECT_EQ(a.episodes()[i].act, b.episodes()[i].act);
  }
}

}  // namespace
}  // namespace lfd
