#include "data/dataset.h"

#include <gtest/gtest.h>

#include <cmath>

#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;

Dataset box_dataset() { return Dataset(2, ActionSpace::box(1)); }

// Records one episode of `steps` steps with reward r at every step.
void record(Dataset& ds, int level, int steps, float r, uint32_t flags) {
  ds.begin_episode(level);
  for (int t = 0; t < steps; ++t) {
    const float obs[2] = {static_cast<float>(t), 1.0f};
    const float act[1] = {0.5f};
    ds.add_step(obs, act, r);
  }
  const float last[2] = {static_cast<float>(steps), 1.0f};
  ds.end_episode(last, flags);
}

TEST(Dataset, ConstructorChecksDims) {
  expect_error(LFD_E_INVALID_ARGUMENT, "obs_dim is 0", [] { Dataset(0, ActionSpace::box(1)); });
  expect_error(LFD_E_INVALID_ARGUMENT, "obs_dim is 65537",
               [] { Dataset(65537, ActionSpace::box(1)); });
  expect_error(LFD_E_INVALID_ARGUMENT, "0 dimensions", [] { Dataset(1, ActionSpace::box(0)); });
  expect_error(LFD_E_INVALID_ARGUMENT, "1 choices", [] { Dataset(1, ActionSpace::discrete(1)); });
}

TEST(Dataset, RecordsEpisodes) {
  Dataset ds = box_dataset();
  record(ds, 0, 3, 1.5f, LFD_END_TERMINATED | LFD_END_SUCCESS);
  ASSERT_EQ(ds.episodes().size(), 1u);
  const Episode& ep = ds.episodes()[0];
  EXPECT_EQ(ep.steps(), 3u);
  EXPECT_EQ(ep.obs.size(), 8u);
  EXPECT_EQ(ep.obs[6], 3.0f);
  EXPECT_EQ(ep.act.size(), 3u);
  EXPECT_TRUE(ep.success());
  EXPECT_DOUBLE_EQ(ep.episode_return(), 4.5);
  EXPECT_EQ(ds.total_steps(), 3u);
  EXPECT_FALSE(ds.has_open_episode());
}

TEST(Dataset, ProtocolErrorsAreStateErrors) {
  Dataset ds = box_dataset();
  const float obs[2] = {0, 0};
  const float act[1] = {0};
  expect_error(LFD_E_STATE, "no open episode", [&] { ds.add_step(obs, act, 0); });
  expect_error(LFD_E_STATE, "no open episode", [&] { ds.end_episode(obs, 0); });
  ds.begin_episode(0);
  expect_error(LFD_E_STATE, "already open", [&] { ds.begin_episode(1); });
  expect_error(LFD_E_STATE, "no steps", [&] { ds.end_episode(obs, 0); });
  EXPECT_TRUE(ds.has_open_episode());
  ds.discard_episode();
  EXPECT_FALSE(ds.has_open_episode());
  EXPECT_TRUE(ds.episodes().empty());
  ds.discard_episode();  // no-op without an open episode
}

TEST(Dataset, BadStepsChangeNothing) {
  Dataset ds = box_dataset();
  ds.begin_episode(2);
  const float obs[2] = {1, 2};
  const float act[1] = {3};
  ds.add_step(obs, act, 1.0f);
  const float nan_obs[2] = {1, NAN};
  const float inf_act[1] = {INFINITY};
  expect_error(LFD_E_NUMERIC, "obs[1] is NaN", [&] { ds.add_step(nan_obs, act, 0); });
  expect_error(LFD_E_NUMERIC, "act[0] is infinite", [&] { ds.add_step(obs, inf_act, 0); });
  expect_error(LFD_E_NUMERIC, "reward is NaN", [&] { ds.add_step(obs, act, NAN); });
  expect_error(LFD_E_INVALID_ARGUMENT, "obs is NULL", [&] { ds.add_step(nullptr, act, 0); });
  expect_error(LFD_E_INVALID_ARGUMENT, "act is NULL", [&] { ds.add_step(obs, nullptr, 0); });
  expect_error(LFD_E_NUMERIC, "final_obs[0]", [&] {
    const float bad[2] = {-INFINITY, 0};
    ds.end_episode(bad, 0);
  });
  expect_error(LFD_E_INVALID_ARGUMENT, "unknown bits 0x10", [&] { ds.end_episode(obs, 0x10); });
  expect_error(LFD_E_INVALID_ARGUMENT, "final_obs is NULL", [&] { ds.end_episode(nullptr, 0); });
  ASSERT_TRUE(ds.has_open_episode());
  ds.end_episode(obs, LFD_END_TRUNCATED);
  ASSERT_EQ(ds.episodes().size(), 1u);
  const Episode& ep = ds.episodes()[0];
  EXPECT_EQ(ep.quality_level, 2);
  EXPECT_EQ(ep.obs, (std::vector<float>{1, 2, 1, 2}));
  EXPECT_EQ(ep.act, (std::vector<float>{3}));
  EXPECT_EQ(ep.rew, (std::vector<float>{1}));
  EXPECT_EQ(ep.end_flags, LFD_END_TRUNCATED);
}

TEST(Dataset, QualityLevelRange) {
  Dataset ds = box_dataset();
  expect_error(LFD_E_INVALID_ARGUMENT, "quality_level is -2", [&] { ds.begin_episode(-2); });
  expect_error(LFD_E_INVALID_ARGUMENT, "quality_level is 1001", [&] { ds.begin_episode(1001); });
  EXPECT_FALSE(ds.has_open_episode());
  ds.begin_episode(-1);
  ds.discard_episode();
  ds.begin_episode(1000);
}

TEST(Dataset, DiscreteIndicesChecked) {
  Dataset ds(1, ActionSpace::discrete(3));
  ds.begin_episode(0);
  const float obs[1] = {0};
  for (float bad : {-1.0f, 3.0f, 1.5f}) {
    const float act[1] = {bad};
    expect_error(LFD_E_INVALID_ARGUMENT, "integer index in 0..2",
                 [&] { ds.add_step(obs, act, 0); });
  }
  const float ok[1] = {2.0f};
  ds.add_step(obs, ok, 0);
  ds.end_episode(obs, 0);
  EXPECT_EQ(ds.total_steps(), 1u);
}

TEST(Dataset, AddEpisodeChecksAndLeavesDatasetUnchanged) {
  Dataset ds = test::make_dataset(2);
  const size_t before = ds.episodes().size();
  Episode good = ds.episodes()[0];
  Episode e = good;
  e.obs.pop_back();
  expect_error(LFD_E_DIMENSION, "observation values, expected (4 steps + 1) * 3 = 15",
               [&] { ds.add_episode(e); });
  e = good;
  e.act.push_back(0);
  expect_error(LFD_E_DIMENSION, "action values", [&] { ds.add_episode(e); });
  e = good;
  e.rew.clear();
  e.act.clear();
  e.obs.resize(3);
  expect_error(LFD_E_INVALID_ARGUMENT, "no steps", [&] { ds.add_episode(e); });
  e = good;
  e.rew[1] = NAN;
  expect_error(LFD_E_NUMERIC, "reward", [&] { ds.add_episode(e); });
  e = good;
  e.end_flags = 0x100;
  expect_error(LFD_E_INVALID_ARGUMENT, "end flag", [&] { ds.add_episode(e); });
  e = good;
  e.quality_level = -5;
  expect_error(LFD_E_INVALID_ARGUMENT, "quality level -5", [&] { ds.add_episode(e); });
  e = good;
  e.source = "\xff";
  expect_error(LFD_E_INVALID_ARGUMENT, "source", [&] { ds.add_episode(e); });
  EXPECT_EQ(ds.episodes().size(), before);
  ds.add_episode(good);
  EXPECT_EQ(ds.episodes().size(), before + 1);
}

TEST(Dataset, LevelStatsUsePopulationStd) {
  Dataset ds = box_dataset();
  record(ds, 1, 2, 1.0f, LFD_END_SUCCESS);  // return 2, length 2
  record(ds, 1, 4, 1.0f, 0);                // return 4, length 4
  record(ds, 0, 1, 3.0f, LFD_END_SUCCESS);  // return 3
  record(ds, -1, 1, -1.0f, 0);
  const auto stats = ds.level_stats();
  ASSERT_EQ(stats.size(), 3u);
  EXPECT_EQ(stats[0].level, -1);
  EXPECT_EQ(stats[1].level, 0);
  EXPECT_EQ(stats[2].level, 1);
  const LevelStats& s = stats[2];
  EXPECT_EQ(s.episodes, 2u);
  EXPECT_EQ(s.steps, 6u);
  EXPECT_DOUBLE_EQ(s.mean_return, 3.0);
  EXPECT_DOUBLE_EQ(s.std_return, 1.0);  // population: sqrt(((2-3)^2 + (4-3)^2) / 2)
  EXPECT_DOUBLE_EQ(s.success_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.mean_length, 3.0);
  EXPECT_DOUBLE_EQ(stats[1].std_return, 0.0);
  EXPECT_DOUBLE_EQ(stats[1].success_rate, 1.0);
  EXPECT_EQ(ds.levels(), (std::vector<int32_t>{-1, 0, 1}));
  EXPECT_TRUE(box_dataset().level_stats().empty());
}

TEST(Dataset, ValidateReportsFormatErrors) {
  Dataset ds = test::make_dataset(2);
  ds.validate();
  ds.fields().push_back({"pos", 0, 1});
  expect_error(LFD_E_FORMAT, "named twice", [&] { ds.validate(); });
  ds.fields().pop_back();
  ds.fields().push_back({"far", 2, 5});
  expect_error(LFD_E_FORMAT, "covers", [&] { ds.validate(); });
  ds.fields().pop_back();
  ds.metadata()[""] = "x";
  expect_error(LFD_E_FORMAT, "metadata", [&] { ds.validate(); });
  expect_error(LFD_E_FORMAT, "obs_dim is 0", [] { Dataset().validate(); });
}

TEST(Dataset, AppendChecksSpacesAndState) {
  Dataset a = test::make_dataset(2);
  const Dataset b = test::make_dataset(3);
  a.append(b);
  EXPECT_EQ(a.episodes().size(), 5u);
  a.append(a);
  EXPECT_EQ(a.episodes().size(), 10u);
  Dataset other(3, ActionSpace::box(3));
  expect_error(LFD_E_DIMENSION, "cannot append", [&] { a.append(other); });
  a.begin_episode(0);
  expect_error(LFD_E_STATE, "open episode", [&] { a.append(b); });
  a.discard_episode();
  Dataset c = test::make_dataset(1);
  a.append(std::move(c));
  EXPECT_EQ(a.episodes().size(), 11u);
}

TEST(Dataset, BoundsAreCheckedAndSetOnlyWhenValid) {
  Dataset ds(2, ActionSpace::box(2));
  expect_error(LFD_E_DIMENSION, "action bounds have 1 low and 1 high values, expected 2",
               [&] { ds.set_action_bounds({0}, {1}); });
  expect_error(LFD_E_NUMERIC, "action bound 1 is NaN",
               [&] { ds.set_action_bounds({0, NAN}, {1, 1}); });
  expect_error(LFD_E_INVALID_ARGUMENT, "action bound 0 has low 2 above high 1",
               [&] { ds.set_action_bounds({2, 0}, {1, 1}); });
  expect_error(LFD_E_DIMENSION, "observation bounds",
               [&] { ds.set_observation_bounds({0, 0}, {}); });
  EXPECT_TRUE(ds.action_space().low.empty());  // unchanged by the failed calls
  ds.set_action_bounds({-1, -INFINITY}, {1, INFINITY});
  EXPECT_FALSE(ds.action_space().bounded());  // one coordinate is unbounded
  ds.set_observation_bounds({-5, -5}, {5, 5});
  EXPECT_EQ(ds.obs_high(), (std::vector<float>{5, 5}));
  ds.set_action_bounds({}, {});  // back to unbounded
  EXPECT_TRUE(ds.action_space().low.empty());
  Dataset d(2, ActionSpace::discrete(3));
  expect_error(LFD_E_UNSUPPORTED, "discrete(3)", [&] { d.set_action_bounds({0}, {1}); });
}

TEST(Dataset, AppendAdoptsTheSpacesItLacksAndRefusesOtherBounds) {
  Dataset a(3, ActionSpace::box(2));
  Dataset b = test::make_dataset(2);  // bounds [-1, 1] [-2, 2]
  b.set_env("builtin:test");
  b.set_observation_bounds({-1, -1, -1}, {1, 1, 1});
  a.append(b);
  EXPECT_EQ(a.action_space().low, (std::vector<float>{-1, -2}));
  EXPECT_EQ(a.obs_low(), (std::vector<float>{-1, -1, -1}));
  EXPECT_EQ(a.env(), "builtin:test");
  Dataset c = test::make_dataset(1);
  c.set_action_bounds({-3, -3}, {3, 3});
  expect_error(LFD_E_DIMENSION, "action bounds [-3, 3] [-3, 3] to one with [-1, 1] [-2, 2]",
               [&] { a.append(c); });
  Dataset e = test::make_dataset(1);
  e.set_observation_bounds({0, 0, 0}, {1, 1, 1});
  expect_error(LFD_E_DIMENSION, "observation bounds", [&] { a.append(e); });
  EXPECT_EQ(a.episodes().size(), 2u);  // unchanged by the refusals
}

}  // namespace
}  // namespace lfd
