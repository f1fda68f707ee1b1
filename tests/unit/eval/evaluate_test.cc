#include "eval/evaluate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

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

TEST(RecordTest, RandomProbOneTakesUniformActionsWhateverThePolicy) {
  auto env = make_env("builtin:point_reach", {});
  const ActionSpace& as = env->spec().act_space;
  ASSERT_TRUE(as.bounded());
  Dataset expert(6, ActionSpace::box(2)), zero(6, ActionSpace::box(2));
  RecordOptions o;
  o.episodes = 4;
  o.seed = 5;
  o.random_prob = 1.0f;
  record(*env, nullptr, o, expert);
  Policy p = zero_policy(6, 2);
  record(*env, &p, o, zero);
  // The policy never matters at epsilon = 1: same seed, same actions.
  ASSERT_EQ(expert.episodes().size(), zero.episodes().size());
  for (size_t i = 0; i < expert.episodes().size(); ++i)
    EXPECT_EQ(expert.episodes()[i].act, zero.episodes()[i].act);
  // And the actions are uniform in [low, high]: mean (low + high) / 2 and
  // variance (high - low)^2 / 12 per coordinate.
  for (uint32_t d = 0; d < 2; ++d) {
    double sum = 0, sum_sq = 0, n = 0;
    for (const Episode& ep : expert.episodes()) {
      for (size_t t = 0; t < ep.steps(); ++t) {
        const double a = ep.act[t * 2 + d];
        EXPECT_GE(a, as.low[d]);
        EXPECT_LE(a, as.high[d]);
        sum += a;
        sum_sq += a * a;
        n += 1;
      }
    }
    ASSERT_GT(n, 100);
    const double range = as.high[d] - as.low[d], mean = sum / n;
    EXPECT_NEAR(mean, 0.5 * (as.low[d] + as.high[d]), 0.1 * range);
    EXPECT_NEAR(sum_sq / n - mean * mean, range * range / 12, 0.2 * range * range / 12);
  }
}

TEST(RecordTest, RandomProbZeroChangesNothingAndAHalfMixes) {
  auto env = make_env("builtin:point_reach", {});
  Dataset plain(6, ActionSpace::box(2)), zero_eps(6, ActionSpace::box(2)),
      half(6, ActionSpace::box(2));
  RecordOptions o;
  o.episodes = 3;
  o.noise = 0.2f;
  o.seed = 11;
  record(*env, nullptr, o, plain);
  o.random_prob = 0.0f;
  record(*env, nullptr, o, zero_eps);
  for (size_t i = 0; i < plain.episodes().size(); ++i) {
    EXPECT_EQ(plain.episodes()[i].act, zero_eps.episodes()[i].act);
    EXPECT_EQ(plain.episodes()[i].source, zero_eps.episodes()[i].source);
  }
  o.random_prob = 0.5f;
  record(*env, nullptr, o, half);
  EXPECT_NE(half.episodes()[0].act, plain.episodes()[0].act);
  EXPECT_NE(half.episodes()[0].source.find("random_prob=0.5"), std::string::npos);
}

TEST(RecordTest, RandomProbOnDiscreteActionsLowersQuality) {
  auto env = make_env("builtin:mountain_car", {});
  Dataset clean(2, ActionSpace::discrete(3)), eps(2, ActionSpace::discrete(3));
  RecordOptions o;
  o.episodes = 10;
  record(*env, nullptr, o, clean);
  o.random_prob = 1.0f;
  record(*env, nullptr, o, eps);
  EXPECT_GT(clean.level_stats()[0].mean_return, eps.level_stats()[0].mean_return);
  EXPECT_EQ(eps.level_stats()[0].success_rate, 0.0);
}

TEST(RecordTest, RandomProbOutsideZeroOneIsRefused) {
  auto env = make_env("builtin:point_reach", {});
  for (float bad : {-0.1f, 1.5f, std::nanf("")}) {
    Dataset ds(6, ActionSpace::box(2));
    RecordOptions o;
    o.random_prob = bad;
    try {
      record(*env, nullptr, o, ds);
      FAIL() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), LFD_E_INVALID_ARGUMENT);
      EXPECT_NE(std::string(e.what()).find("random_prob"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace lfd
