// Tests of SPRINQL's reference reward (sdk/learners/reference_reward.h).
#include "learners/reference_reward.h"

#include <gtest/gtest.h>

#include <numeric>

#include "core/error.h"
#include "unit/archive_util.h"
#include "unit/status_of.h"

namespace lfd {
namespace {

// Three levels of 20 episodes of 10 steps on random states: the best level
// acts +0.8 in every coordinate, the middle 0, the worst -0.8.
Transitions ranked_set(uint64_t seed) {
  Rng rng(seed);
  std::vector<Dataset> ds;
  Dataset d(3, ActionSpace::box(2, {-1, -1}, {1, 1}));
  for (int level = 0; level < 3; ++level)
    for (int e = 0; e < 20; ++e) {
      Episode ep;
      ep.quality_level = level;
      for (int t = 0; t <= 10; ++t)
        for (int i = 0; i < 3; ++i) ep.obs.push_back(static_cast<float>(rng.normal()));
      const float a = 0.8f * static_cast<float>(1 - level);
      for (int t = 0; t < 10; ++t) {
        ep.act.push_back(a);
        ep.act.push_back(a);
        ep.rew.push_back(0);
      }
      ep.end_flags = LFD_END_TRUNCATED;
      d.add_episode(ep);
    }
  ds.push_back(d);
  return Transitions::from(ds);
}

ReferenceRewardOptions small_options(bool bt) {
  ReferenceRewardOptions o;
  o.hidden = {32};
  o.steps = 300;
  o.segments = 8;
  o.segment_length = 50;  // longer than the episodes: cut to their 10 steps
  o.bradley_terry = bt;
  return o;
}

TEST(ReferenceRewardTest, OrdersTheLevelsOfAHandBuiltRankedSetWithEitherLoss) {
  const Transitions t = ranked_set(1);
  const LevelSampler levels(t.level, {0, 1, 2});
  for (bool bt : {false, true}) {
    SCOPED_TRACE(bt ? "bradley_terry" : "exp_margin");
    Rng rng(2);
    ReferenceReward r(small_options(bt), RankedTransitions{&t, &levels}, rng);
    EXPECT_EQ(r.segment_length(), 10u);
    const std::vector<double> before = r.level_means();
    double first = 0, last = 0;
    while (!r.finished()) {
      const double loss = r.step(rng);
      if (r.steps_done() == 1) first = loss;
      last = loss;
    }
    EXPECT_LT(last, first);
    const std::vector<double> m = r.level_means();
    EXPECT_GT(m[0], m[1]);
    EXPECT_GT(m[1], m[2]);
    EXPECT_GT(m[0] - m[2], 2 * std::fabs(before[0] - before[2]));  // learned, not by chance
    for (double v : m) {
      EXPECT_GT(v, 0.2);
      EXPECT_LT(v, 2.2);
    }
    const std::vector<double> w = ReferenceReward::normalized(m);
    EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12);
    EXPECT_GT(w[0], w[1]);
    EXPECT_GT(w[1], w[2]);
  }
}

TEST(ReferenceRewardTest, StateRoundTripsAndALevelWithoutEpisodesIsRefused) {
  const Transitions t = ranked_set(3);
  const LevelSampler levels(t.level, {0, 1, 2});
  Rng rng(4);
  ReferenceReward a(small_options(false), RankedTransitions{&t, &levels}, rng);
  for (int i = 0; i < 5; ++i) a.step(rng);
  LearnerState st;
  testing::save_described(a, &st, "reward_");
  Rng other(9);
  ReferenceReward b(small_options(false), RankedTransitions{&t, &levels}, other);
  testing::load_described(b, st, "reward_");
  EXPECT_EQ(b.steps_done(), 5u);
  EXPECT_EQ(b.net().params(), a.net().params());
  Rng r1(7), r2(7);
  EXPECT_EQ(a.step(r1), b.step(r2));

  // A level whose episodes are all too short for any window cannot happen
  // (the length is cut to the shortest); a level without transitions is
  // refused by the sampler.
  EXPECT_EQ(testing::code_of([&] { LevelSampler(t.level, {0, 5}); }), LFD_E_STATE);
}

}  // namespace
}  // namespace lfd
