// Regression (issue 11): BC trained on mujoco:push demonstrations recorded
// into a plain dataset returned |a| up to 5.1 for bounds +-1, because the
// dataset did not know the env's bounds. lfd_record now gives it them, and
// the policy stays inside, on the states it visits and far from them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lfd/lfd.h"

namespace {

#define ASSERT_LFD_OK(expr) ASSERT_EQ((expr), LFD_OK) << lfd_last_error()

TEST(PushBoundedBc, BcOnRecordedPushDemosStaysWithinTheActionBounds) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("mujoco:push", nullptr, &env));
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_LFD_OK(lfd_env_info(env, &info));
  lfd_dataset* ds = nullptr;
  ASSERT_LFD_OK(lfd_dataset_create(info.obs_dim, info.act_dim, &ds));  // as a newcomer does
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = 10;
  o.noise = 0.3f;
  ASSERT_LFD_OK(lfd_record(env, nullptr, &o, ds, nullptr, nullptr));

  lfd_config* cfg = nullptr;
  ASSERT_LFD_OK(lfd_config_create(&cfg));
  ASSERT_LFD_OK(lfd_config_parse(cfg, "seed=3;hidden=64,64;steps=1500"));
  lfd_learner* bc = nullptr;
  ASSERT_LFD_OK(lfd_learner_create("bc", cfg, &bc));
  ASSERT_LFD_OK(lfd_learner_add_demonstrations(bc, ds));
  ASSERT_LFD_OK(lfd_learner_train(bc, 0, nullptr, nullptr));
  lfd_policy* p = nullptr;
  ASSERT_LFD_OK(lfd_learner_export_policy(bc, &p));

  std::vector<float> lo(info.act_dim), hi(info.act_dim);
  ASSERT_LFD_OK(lfd_env_action_bounds(env, lo.data(), hi.data()));
  std::vector<float> obs(info.obs_dim), act(info.act_dim), far(info.obs_dim);
  float worst = 0;
  auto check = [&](const std::vector<float>& x) {
    ASSERT_LFD_OK(lfd_policy_act(p, x.data(), act.data()));
    for (uint32_t i = 0; i < info.act_dim; ++i) {
      EXPECT_GE(act[i], lo[i]);
      EXPECT_LE(act[i], hi[i]);
      worst = std::max(worst, std::fabs(act[i]));
    }
  };
  for (uint64_t seed = 100; seed < 103; ++seed) {
    ASSERT_LFD_OK(lfd_env_reset(env, seed, obs.data()));
    for (int t = 0; t < 50; ++t) {
      check(obs);
      // Far from the demonstrations: every coordinate pushed out by 10 units.
      for (uint32_t i = 0; i < info.obs_dim; ++i) far[i] = obs[i] + (i % 2 ? 10.0f : -10.0f);
      check(far);
      float r = 0;
      uint32_t flags = 0;
      ASSERT_LFD_OK(lfd_env_step(env, act.data(), obs.data(), &r, &flags));
      if (flags) break;
    }
  }
  EXPECT_LE(worst, 1.0f);
  lfd_policy_destroy(p);
  lfd_learner_destroy(bc);
  lfd_config_destroy(cfg);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

}  // namespace
