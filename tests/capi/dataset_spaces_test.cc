// Datasets that know their spaces (lfd 1.2): created for an env, bounds set
// by a host, filled in by lfd_record, kept in the file, and policies trained
// on them that stay inside the action bounds and name their env.
// The env spec calls are experimental (lfd.h).
#define LFD_EXPERIMENTAL_API

#include <cmath>
#include <cstring>

#include "capi/capi_test_util.h"

using lfd_test::TempDir;

namespace {

std::string env_spec_of(const lfd_dataset* ds) {
  char buf[256];
  size_t n = 0;
  EXPECT_EQ(lfd_dataset_env_spec(ds, buf, sizeof buf, &n), LFD_OK) << lfd_last_error();
  return std::string(buf, n);
}

std::string policy_meta(const lfd_policy* p, const char* key) {
  char buf[512];
  size_t n = 0;
  if (lfd_policy_get_metadata(p, key, buf, sizeof buf, &n) != LFD_OK) return "<none>";
  return std::string(buf, n);
}

TEST(DatasetSpaces, CreatedForAnEnvTheDatasetHasItsSpacesFieldsAndSpec) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &env));
  lfd_dataset* ds = nullptr;
  ASSERT_LFD_OK(lfd_dataset_create_for_env(env, &ds));
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(ds, &info));
  struct lfd_env_info ei = LFD_ENV_INFO_INIT;
  ASSERT_LFD_OK(lfd_env_info(env, &ei));
  EXPECT_EQ(info.obs_dim, ei.obs_dim);
  EXPECT_EQ(info.act_dim, ei.act_dim);
  EXPECT_EQ(info.num_fields, ei.num_fields);
  float lo[2], hi[2], elo[2], ehi[2];
  ASSERT_LFD_OK(lfd_dataset_action_bounds(ds, lo, hi));
  ASSERT_LFD_OK(lfd_env_action_bounds(env, elo, ehi));
  EXPECT_EQ(lo[0], elo[0]);
  EXPECT_EQ(hi[1], ehi[1]);
  EXPECT_TRUE(std::isfinite(lo[0]));
  EXPECT_EQ(env_spec_of(ds), "builtin:point_reach");
  // No observation bounds known: infinities.
  std::vector<float> olo(ei.obs_dim), ohi(ei.obs_dim);
  ASSERT_LFD_OK(lfd_dataset_observation_bounds(ds, olo.data(), ohi.data()));
  EXPECT_EQ(olo[0], -INFINITY);
  EXPECT_EQ(ohi[0], INFINITY);
  EXPECT_LFD_ERR(lfd_dataset_create_for_env(nullptr, &ds), LFD_E_INVALID_HANDLE, "env");
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

TEST(DatasetSpaces, BoundsAreCheckedAndRoundTripThroughTheFile) {
  TempDir dir;
  lfd_dataset* ds = nullptr;
  ASSERT_LFD_OK(lfd_dataset_create(3, 2, &ds));
  const float lo[2] = {-1, -INFINITY}, hi[2] = {1, INFINITY};
  const float bad_lo[2] = {2, 0}, nan_lo[2] = {NAN, 0};
  EXPECT_LFD_ERR(lfd_dataset_set_action_bounds(ds, bad_lo, hi), LFD_E_INVALID_ARGUMENT,
                 "low 2 above high 1");
  EXPECT_LFD_ERR(lfd_dataset_set_action_bounds(ds, nan_lo, hi), LFD_E_NUMERIC, "NaN");
  EXPECT_LFD_ERR(lfd_dataset_set_action_bounds(ds, lo, nullptr), LFD_E_INVALID_ARGUMENT,
                 "both 'low' and 'high'");
  float got_lo[2], got_hi[2];
  ASSERT_LFD_OK(lfd_dataset_action_bounds(ds, got_lo, got_hi));
  EXPECT_EQ(got_lo[0], -INFINITY);  // the refused calls changed nothing
  ASSERT_LFD_OK(lfd_dataset_set_action_bounds(ds, lo, hi));
  const float olo[3] = {0, 0, -5}, ohi[3] = {1, 1, 5};
  ASSERT_LFD_OK(lfd_dataset_set_observation_bounds(ds, olo, ohi));
  ASSERT_LFD_OK(lfd_dataset_set_env_spec(ds, "myengine:arm"));
  ASSERT_LFD_OK(lfd_dataset_begin_episode(ds, 0));
  const float obs[3] = {0.5f, 0.5f, 0}, act[2] = {0.1f, 0.2f};
  ASSERT_LFD_OK(lfd_dataset_add_step(ds, obs, act, 1.0f));
  ASSERT_LFD_OK(lfd_dataset_end_episode(ds, obs, LFD_END_TERMINATED));
  ASSERT_LFD_OK(lfd_dataset_save(ds, dir.file("d.lfdd").c_str()));
  lfd_dataset* back = nullptr;
  ASSERT_LFD_OK(lfd_dataset_load(dir.file("d.lfdd").c_str(), &back));
  ASSERT_LFD_OK(lfd_dataset_action_bounds(back, got_lo, got_hi));
  EXPECT_EQ(got_lo[0], -1.0f);
  EXPECT_EQ(got_hi[1], INFINITY);
  float blo[3], bhi[3];
  ASSERT_LFD_OK(lfd_dataset_observation_bounds(back, blo, bhi));
  EXPECT_EQ(blo[2], -5.0f);
  EXPECT_EQ(env_spec_of(back), "myengine:arm");
  // Back to unbounded.
  ASSERT_LFD_OK(lfd_dataset_set_action_bounds(back, nullptr, nullptr));
  ASSERT_LFD_OK(lfd_dataset_action_bounds(back, got_lo, got_hi));
  EXPECT_EQ(got_hi[0], INFINITY);

  lfd_dataset* disc = nullptr;
  ASSERT_LFD_OK(lfd_dataset_create_discrete(3, 4, &disc));
  EXPECT_LFD_ERR(lfd_dataset_set_action_bounds(disc, lo, hi), LFD_E_UNSUPPORTED, "discrete");
  EXPECT_LFD_ERR(lfd_dataset_action_bounds(disc, got_lo, got_hi), LFD_E_UNSUPPORTED, "discrete");
  lfd_dataset_destroy(disc);
  lfd_dataset_destroy(back);
  lfd_dataset_destroy(ds);
}

TEST(DatasetSpaces, RecordFillsWhatThePlainDatasetLacksAndRefusesOtherBounds) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &env));
  lfd_dataset* ds = nullptr;
  ASSERT_LFD_OK(lfd_dataset_create(6, 2, &ds));
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = 2;
  ASSERT_LFD_OK(lfd_record(env, nullptr, &o, ds, nullptr, nullptr));
  float lo[2], hi[2], elo[2], ehi[2];
  ASSERT_LFD_OK(lfd_dataset_action_bounds(ds, lo, hi));
  ASSERT_LFD_OK(lfd_env_action_bounds(env, elo, ehi));
  EXPECT_EQ(lo[1], elo[1]);
  EXPECT_EQ(hi[0], ehi[0]);
  EXPECT_EQ(env_spec_of(ds), "builtin:point_reach");

  lfd_dataset* other = nullptr;
  ASSERT_LFD_OK(lfd_dataset_create(6, 2, &other));
  const float wide_lo[2] = {-3, -3}, wide_hi[2] = {3, 3};
  ASSERT_LFD_OK(lfd_dataset_set_action_bounds(other, wide_lo, wide_hi));
  EXPECT_LFD_ERR(lfd_record(env, nullptr, &o, other, nullptr, nullptr), LFD_E_DIMENSION,
                 "action bounds differ");
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(other, &info));
  EXPECT_EQ(info.episodes, 0u);
  EXPECT_EQ(env_spec_of(other), "");  // nothing changed
  lfd_dataset_destroy(other);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

// Largest |action| of `p` over observations far outside the demonstrations.
float largest_action_far_away(const lfd_policy* p) {
  float worst = 0;
  for (int k = 0; k < 50; ++k) {
    float obs[6], act[2];
    for (int i = 0; i < 6; ++i) obs[i] = 40.0f * std::sin(1.7f * k + 2.3f * i);
    EXPECT_EQ(lfd_policy_act(p, obs, act), LFD_OK) << lfd_last_error();
    worst = std::max({worst, std::fabs(act[0]), std::fabs(act[1])});
  }
  return worst;
}

// A host-built copy of point_reach demonstrations (no spaces known) with
// the actions scaled so that the demonstrated actions reach past +-0.5.
lfd_dataset* host_built(const lfd_dataset* src, bool with_bounds) {
  lfd_dataset* ds = nullptr;
  EXPECT_EQ(lfd_dataset_create(6, 2, &ds), LFD_OK);
  if (with_bounds) {
    const float lo[2] = {-1, -1}, hi[2] = {1, 1};
    EXPECT_EQ(lfd_dataset_set_action_bounds(ds, lo, hi), LFD_OK) << lfd_last_error();
  }
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  EXPECT_EQ(lfd_dataset_info(src, &info), LFD_OK);
  for (uint64_t e = 0; e < info.episodes; ++e) {
    lfd_episode_info ei = LFD_EPISODE_INFO_INIT;
    EXPECT_EQ(lfd_dataset_episode_info(src, e, &ei), LFD_OK);
    std::vector<float> obs((ei.steps + 1) * 6u), act(ei.steps * 2u), rew(ei.steps);
    EXPECT_EQ(lfd_dataset_episode_data(src, e, obs.data(), act.data(), rew.data()), LFD_OK);
    EXPECT_EQ(lfd_dataset_begin_episode(ds, 0), LFD_OK);
    for (uint32_t t = 0; t < ei.steps; ++t)
      EXPECT_EQ(lfd_dataset_add_step(ds, &obs[t * 6u], &act[t * 2u], rew[t]), LFD_OK);
    EXPECT_EQ(lfd_dataset_end_episode(ds, &obs[ei.steps * 6u], ei.end_flags), LFD_OK);
  }
  return ds;
}

TEST(DatasetSpaces, BcOnABoundedDatasetNeverActsOutsideTheBounds) {
  lfd_dataset* recorded = lfd_test::point_reach_demos(20, 0.3f);
  ASSERT_NE(recorded, nullptr);
  // Recorded by lfd_record: bounds known, the policy squashes and names its env.
  lfd_policy* p = lfd_test::train_bc(recorded, 600, "seed=1;hidden=32,32");
  ASSERT_NE(p, nullptr);
  EXPECT_LE(largest_action_far_away(p), 1.0f);
  EXPECT_EQ(policy_meta(p, "env"), "builtin:point_reach");
  lfd_policy_destroy(p);

  // Built by a host step by step: with bounds set, the policy stays inside;
  // without (as before lfd 1.2) the regression runs far outside, which shows
  // the bounded case is not inside by accident.
  lfd_dataset* bounded = host_built(recorded, true);
  lfd_dataset* unbounded = host_built(recorded, false);
  lfd_policy* pb = lfd_test::train_bc(bounded, 600, "seed=1;hidden=32,32");
  lfd_policy* pu = lfd_test::train_bc(unbounded, 600, "seed=1;hidden=32,32");
  ASSERT_NE(pb, nullptr);
  ASSERT_NE(pu, nullptr);
  EXPECT_LE(largest_action_far_away(pb), 1.0f);
  EXPECT_GT(largest_action_far_away(pu), 1.0f);
  EXPECT_EQ(policy_meta(pb, "env"), "<none>");  // the host named no env
  lfd_policy_destroy(pb);
  lfd_policy_destroy(pu);
  lfd_dataset_destroy(unbounded);
  lfd_dataset_destroy(bounded);
  lfd_dataset_destroy(recorded);
}

// Issue 20: a host-built dataset given its bounds takes squash=tanh (refused,
// naming the call that gives bounds, without them), and the squashed policy
// stays inside the bounds.
TEST(DatasetSpaces, SquashTanhOnAHostBuiltDatasetNeedsAndKeepsItsBounds) {
  lfd_dataset* recorded = lfd_test::point_reach_demos(20, 0.3f);
  ASSERT_NE(recorded, nullptr);
  lfd_dataset* bounded = host_built(recorded, true);
  lfd_dataset* unbounded = host_built(recorded, false);
  lfd_config* cfg = nullptr;
  ASSERT_LFD_OK(lfd_config_create(&cfg));
  ASSERT_LFD_OK(lfd_config_parse(cfg, "seed=1;hidden=32,32;squash=tanh"));
  lfd_learner* refused = nullptr;
  ASSERT_LFD_OK(lfd_learner_create("bc", cfg, &refused));
  ASSERT_LFD_OK(lfd_learner_add_demonstrations(refused, unbounded));
  EXPECT_LFD_ERR(lfd_learner_train(refused, 10, nullptr, nullptr), LFD_E_CONFIG,
                 "lfd_dataset_set_action_bounds");
  lfd_learner_destroy(refused);
  // Without bounds the same regression runs past +-1 far from the data
  // (BcOnABoundedDatasetNeverActsOutsideTheBounds), so this is no accident.
  lfd_policy* p = lfd_test::train_bc(bounded, 600, "seed=1;hidden=32,32;squash=tanh");
  ASSERT_NE(p, nullptr);
  EXPECT_LE(largest_action_far_away(p), 1.0f);
  lfd_policy_destroy(p);
  lfd_config_destroy(cfg);
  lfd_dataset_destroy(unbounded);
  lfd_dataset_destroy(bounded);
  lfd_dataset_destroy(recorded);
}

}  // namespace
