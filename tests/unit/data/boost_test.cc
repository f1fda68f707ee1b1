// Tests of IRPO's boosting operator (sdk/data/boost.h) on hand-built episodes.
#include "data/boost.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <string>
#include <vector>

#include "core/error.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

// obs = [x, goal]; `steps` steps, reward r per step, actions alternating by
// `jitter` around 0; success or not.
Episode make_episode(float goal, uint32_t steps, float r, bool success, float jitter = 0.0f,
                     int32_t level = 1) {
  Episode ep;
  ep.quality_level = level;
  for (uint32_t t = 0; t <= steps; ++t) {
    ep.obs.push_back(static_cast<float>(t));
    ep.obs.push_back(goal);
  }
  for (uint32_t t = 0; t < steps; ++t) {
    ep.act.push_back((t % 2 ? 1.0f : -1.0f) * jitter);
    ep.rew.push_back(r);
  }
  ep.end_flags = success ? (LFD_END_SUCCESS | LFD_END_TERMINATED) : LFD_END_TRUNCATED;
  return ep;
}

Dataset goal_dataset() {
  Dataset d(2, ActionSpace::box(1));
  d.fields() = {{"position", 0, 1}, {"goal", 1, 1}};
  return d;
}

TEST(BoostTest, PerGoalReplacesOnlyWhenShorterAndAddsNewGoals) {
  Dataset d = goal_dataset();
  d.add_episode(make_episode(0.0f, 10, -1, true));   // goal A: success in 10
  d.add_episode(make_episode(1.0f, 30, -1, false));  // goal B: failure
  Dataset cand = goal_dataset();
  cand.add_episode(make_episode(0.01f, 12, -1, true));  // A, longer: rejected
  cand.add_episode(make_episode(0.02f, 8, -1, true));   // A, shorter: replaces
  cand.add_episode(make_episode(1.0f, 30, -2, false));  // B, failed with a lower return: rejected
  cand.add_episode(make_episode(1.0f, 25, -1, true));   // B, success beats failure: replaces
  cand.add_episode(make_episode(2.0f, 40, -1, true));   // C: no demonstration yet, added
  BoostOptions o;  // length, per key, cell 0.05
  const BoostStats st = boost_dataset(d, cand, o);
  EXPECT_EQ(st.candidates, 5u);
  EXPECT_EQ(st.replaced, 2u);
  EXPECT_EQ(st.rejected, 2u);
  EXPECT_EQ(st.added, 1u);
  ASSERT_EQ(d.episodes().size(), 3u);
  EXPECT_EQ(d.episodes()[0].steps(), 8u);
  EXPECT_EQ(d.episodes()[0].quality_level, 1);  // the replaced one's level
  EXPECT_EQ(d.episodes()[1].steps(), 25u);
  EXPECT_TRUE(d.episodes()[1].success());
  EXPECT_EQ(d.episodes()[2].steps(), 40u);
  EXPECT_EQ(d.episodes()[2].quality_level, 0);  // added

  // The keys: the goal field quantized (0.0, 0.01, 0.02 share a 0.05 cell).
  EXPECT_EQ(boost_key(d, d.episodes()[0], 0.05), boost_key(d, cand.episodes()[0], 0.05));
  EXPECT_NE(boost_key(d, d.episodes()[0], 0.05), boost_key(d, d.episodes()[1], 0.05));
  EXPECT_NE(boost_key(d, d.episodes()[0], 0.005), boost_key(d, cand.episodes()[0], 0.005));
}

TEST(BoostTest, WithoutAGoalFieldTheFirstObservationIsTheKey) {
  Dataset d(2, ActionSpace::box(1));
  d.add_episode(make_episode(0.0f, 10, -1, true));
  Dataset cand(2, ActionSpace::box(1));
  cand.add_episode(make_episode(5.0f, 5, -1, true));  // another start: added
  cand.add_episode(make_episode(0.0f, 5, -1, true));  // same start, shorter: replaces
  const BoostStats st = boost_dataset(d, cand, BoostOptions());
  EXPECT_EQ(st.added, 1u);
  EXPECT_EQ(st.replaced, 1u);
  EXPECT_EQ(d.episodes()[0].steps(), 5u);
}

TEST(BoostTest, GlobalReplacesTheWorstWhenBetter) {
  Dataset d = goal_dataset();
  d.add_episode(make_episode(0.0f, 10, 1.0f, false));  // return 10
  d.add_episode(make_episode(1.0f, 10, 3.0f, false));  // return 30
  BoostOptions o;
  o.scope = BoostScope::kGlobal;
  o.by = BoostBy::kReturn;
  Dataset cand = goal_dataset();
  cand.add_episode(make_episode(7.0f, 10, 0.5f, false));  // 5 < worst 10: rejected
  cand.add_episode(make_episode(7.0f, 10, 2.0f, false));  // 20 > 10: replaces episode 0
  cand.add_episode(make_episode(7.0f, 10, 2.5f, false));  // 25 > worst (now 20): replaces it
  const BoostStats st = boost_dataset(d, cand, o);
  EXPECT_EQ(st.rejected, 1u);
  EXPECT_EQ(st.replaced, 2u);
  EXPECT_EQ(st.added, 0u);
  ASSERT_EQ(d.episodes().size(), 2u);
  EXPECT_DOUBLE_EQ(d.episodes()[0].episode_return(), 25.0);
  EXPECT_DOUBLE_EQ(d.episodes()[1].episode_return(), 30.0);
}

TEST(BoostTest, SmoothnessAndNoneIndicators) {
  const Episode rough = make_episode(0, 10, -1, true, 1.0f);
  const Episode smooth = make_episode(0, 10, -1, true, 0.1f);
  EXPECT_NEAR(episode_smoothness(rough, 1), 4.0, 1e-9);
  EXPECT_NEAR(episode_smoothness(smooth, 1), 0.04, 1e-6);
  EXPECT_TRUE(boost_better(smooth, rough, BoostBy::kSmoothness));
  EXPECT_FALSE(boost_better(rough, smooth, BoostBy::kSmoothness));
  EXPECT_FALSE(boost_better(rough, smooth, BoostBy::kLength));  // equal length and return
  EXPECT_TRUE(boost_better(rough, smooth, BoostBy::kNone));
  // Success comes first for smoothness too.
  EXPECT_TRUE(boost_better(rough, make_episode(0, 10, -1, false, 0.0f), BoostBy::kSmoothness));

  Dataset d = goal_dataset();
  d.add_episode(smooth);
  Dataset cand = goal_dataset();
  cand.add_episode(rough);
  BoostOptions o;
  o.by = BoostBy::kNone;
  EXPECT_EQ(boost_dataset(d, cand, o).replaced, 1u);
  EXPECT_NEAR(episode_smoothness(d.episodes()[0], 1), 4.0, 1e-9);
}

TEST(BoostTest, BadInputIsRefusedAndChangesNothing) {
  Dataset d = goal_dataset();
  d.add_episode(make_episode(0, 10, -1, true));
  Dataset other(3, ActionSpace::box(1));
  std::string msg;
  EXPECT_EQ(code_of([&] { boost_dataset(d, other, BoostOptions()); }, &msg), LFD_E_DIMENSION);
  EXPECT_NE(msg.find("obs 2"), std::string::npos) << msg;
  BoostOptions o;
  o.cell = 0;
  Dataset cand = goal_dataset();
  cand.add_episode(make_episode(0, 5, -1, true));
  EXPECT_EQ(code_of([&] { boost_dataset(d, cand, o); }), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(d.episodes().size(), 1u);
  EXPECT_EQ(d.episodes()[0].steps(), 10u);
  EXPECT_EQ(code_of([] { parse_boost_by("shortest"); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("length, return, smoothness"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { parse_boost_scope("local"); }), LFD_E_CONFIG);
  EXPECT_EQ(code_of([&] { d.replace_episode(5, make_episode(0, 5, -1, true)); }),
            LFD_E_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace lfd
