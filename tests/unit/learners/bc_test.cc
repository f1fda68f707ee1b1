#include "learners/bc/bc.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "policy/policy.h"

namespace lfd {
namespace {

// One-step "task": obs x in [-1, 1]; level 0 acts a = x, level 1 acts a = -x.
Dataset two_level_data(int per_level) {
  Dataset ds(1, ActionSpace::box(1, {-1}, {1}));
  Rng rng(3);
  for (int level = 0; level < 2; ++level)
    for (int e = 0; e < per_level; ++e) {
      Episode ep;
      ep.quality_level = level;
      for (int t = 0; t < 10; ++t) {
        const float x = static_cast<float>(rng.uniform(-1, 1));
        ep.obs.push_back(x);
        ep.act.push_back(level == 0 ? x : -x);
        ep.rew.push_back(0);
      }
      ep.obs.push_back(0);
      ep.end_flags = LFD_END_TRUNCATED;
      ds.add_episode(ep);
    }
  return ds;
}

float act_at(const Learner& l, float x) {
  Policy p(l.export_policy());
  float a;
  p.act(&x, &a);
  return a;
}

void train(Learner& l, uint64_t steps) {
  l.train(steps, nullptr, nullptr);
}

TEST(BcTest, LevelSelectionAndLevelWeightsDecideWhomToImitate) {
  const Dataset ds = two_level_data(20);
  BcLearner expert_only({{"levels", "0"}, {"hidden", "16"}, {"validation_fraction", "0"}});
  expert_only.add_demonstrations(ds);
  train(expert_only, 1500);
  EXPECT_GT(act_at(expert_only, 0.5f), 0.3f);

  BcLearner weighted({{"level_weights", "1,0.02"}, {"hidden", "16"}, {"validation_fraction", "0"}});
  weighted.add_demonstrations(ds);
  train(weighted, 1500);
  EXPECT_GT(act_at(weighted, 0.5f), 0.2f);

  BcLearner worse({{"level_weights", "0.02,1"}, {"hidden", "16"}, {"validation_fraction", "0"}});
  worse.add_demonstrations(ds);
  train(worse, 1500);
  EXPECT_LT(act_at(worse, 0.5f), -0.2f);

  // Equal weights: the two levels cancel out near 0.
  BcLearner plain({{"hidden", "16"}, {"validation_fraction", "0"}});
  plain.add_demonstrations(ds);
  train(plain, 1500);
  EXPECT_LT(std::fabs(act_at(plain, 0.5f)), 0.2f);
}

TEST(BcTest, EarlyStoppingFinishesBeforeTheBudget) {
  BcLearner l({{"hidden", "8"}, {"patience", "2"}, {"batch_size", "16"}});
  l.add_demonstrations(two_level_data(10));
  train(l, 100000);
  EXPECT_TRUE(l.finished());
  EXPECT_LT(l.steps_done(), 100000u);
  EXPECT_FALSE(std::isnan(l.best_validation_loss()));
}

TEST(BcTest, LossMustFitTheActionSpace) {
  BcLearner l(Config{{"loss", "cross_entropy"}});
  l.add_demonstrations(two_level_data(2));
  try {
    train(l, 10);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_CONFIG);
  }
}

TEST(BcTest, GaussianNllExportsAFreeLogStd) {
  BcLearner l({{"loss", "gaussian_nll"}, {"hidden", "8"}});
  l.add_demonstrations(two_level_data(5));
  train(l, 50);
  const PolicySnapshot s = l.export_policy();
  EXPECT_EQ(s.head, HeadKind::kGaussian);
  EXPECT_EQ(s.log_std.size(), 1u);
  EXPECT_EQ(s.squash, Squash::kTanh);
}

}  // namespace
}  // namespace lfd
