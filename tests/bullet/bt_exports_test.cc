// liblfd_bullet's exported calls and the loader path, through liblfd's
// public API only.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "lfd/lfd.h"
#include "lfd/lfd_bullet.h"

namespace {

TEST(Exports, CreateEveryTaskWithConfig) {
  for (const char* task : {"cartpole", "cartpole_swingup", "reacher", "push"}) {
    lfd_env* env = nullptr;
    ASSERT_EQ(lfd_bullet_env_create(task, nullptr, &env), LFD_OK) << lfd_last_error();
    struct lfd_env_info info = LFD_ENV_INFO_INIT;
    ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
    EXPECT_EQ(std::string(info.name), std::string("bullet:") + task);
    EXPECT_EQ(info.has_expert, 1u);
    EXPECT_EQ(info.has_bounds, 1u);
    EXPECT_GT(info.state_dim, 0u);
    EXPECT_GT(info.num_fields, 0u);
    EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
  }
  lfd_config* cfg = nullptr;
  ASSERT_EQ(lfd_config_create(&cfg), LFD_OK);
  ASSERT_EQ(lfd_config_set(cfg, "horizon", "10"), LFD_OK);
  lfd_env* env = nullptr;
  ASSERT_EQ(lfd_bullet_env_create("push", cfg, &env), LFD_OK) << lfd_last_error();
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  EXPECT_EQ(info.horizon, 10u);
  lfd_env_destroy(env);
  // Options after '?' win over the config's.
  ASSERT_EQ(lfd_bullet_env_create("push?horizon=20&reward=dense", cfg, &env), LFD_OK)
      << lfd_last_error();
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  EXPECT_EQ(info.horizon, 20u);
  EXPECT_STREQ(info.name, "bullet:push?horizon=20&reward=dense");
  lfd_env_destroy(env);
  EXPECT_EQ(lfd_bullet_env_create("push?horizon", nullptr, &env), LFD_E_INVALID_ARGUMENT);
  ASSERT_EQ(lfd_config_set(cfg, "reward", "bogus"), LFD_OK);
  EXPECT_EQ(lfd_bullet_env_create("push", cfg, &env), LFD_E_CONFIG);
  EXPECT_NE(std::string(lfd_last_error()).find("sparse"), std::string::npos);
  lfd_config_destroy(cfg);
  EXPECT_EQ(lfd_bullet_env_create("hopper", nullptr, &env), LFD_E_NOT_FOUND);
  EXPECT_NE(std::string(lfd_last_error()).find("bullet:reacher"), std::string::npos);
  EXPECT_EQ(lfd_bullet_env_create(nullptr, nullptr, &env), LFD_E_INVALID_ARGUMENT);
}

// liblfd refuses a NaN or infinite action (and a NULL one) before the
// adapter sees it; the episode goes on afterwards. lfd_env_step has no
// size argument, so a wrongly sized array cannot be told apart.
TEST(Exports, BadActionsAreRefused) {
  lfd_env* env = nullptr;
  ASSERT_EQ(lfd_bullet_env_create("reacher", nullptr, &env), LFD_OK);
  float obs[10], r;
  uint32_t flags;
  ASSERT_EQ(lfd_env_reset(env, 1, obs), LFD_OK);
  const float nan_act[2] = {0, std::numeric_limits<float>::quiet_NaN()};
  EXPECT_EQ(lfd_env_step(env, nan_act, obs, &r, &flags), LFD_E_NUMERIC);
  const float inf_act[2] = {std::numeric_limits<float>::infinity(), 0};
  EXPECT_EQ(lfd_env_step(env, inf_act, obs, &r, &flags), LFD_E_NUMERIC);
  EXPECT_EQ(lfd_env_step(env, nullptr, obs, &r, &flags), LFD_E_INVALID_ARGUMENT);
  const float big[2] = {50, -50};  // clipped to the bounds, not refused
  EXPECT_EQ(lfd_env_step(env, big, obs, &r, &flags), LFD_OK);
  EXPECT_NEAR(r, -std::hypot(obs[8], obs[9]) - 2.0, 1e-5);
  lfd_env_destroy(env);
}

TEST(Exports, StateAndExpertThroughTheApi) {
  lfd_env* env = nullptr;
  ASSERT_EQ(lfd_bullet_env_create("cartpole", nullptr, &env), LFD_OK);
  float obs[4], act[1], r;
  uint32_t flags = 0;
  ASSERT_EQ(lfd_env_reset(env, 4, obs), LFD_OK);
  double state[5];
  ASSERT_EQ(lfd_env_get_state(env, state), LFD_OK);
  state[3] = 1e9;  // the pole's angular velocity: a runaway
  ASSERT_EQ(lfd_env_set_state(env, state, obs), LFD_OK);
  ASSERT_EQ(lfd_env_expert_act(env, obs, act), LFD_OK);
  ASSERT_EQ(lfd_env_step(env, act, obs, &r, &flags), LFD_OK);
  EXPECT_EQ(flags, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
  state[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(lfd_env_set_state(env, state, obs), LFD_E_NUMERIC);
  int steps = 0;
  ASSERT_EQ(lfd_env_reset(env, 4, obs), LFD_OK);
  for (flags = 0; flags == 0; ++steps) {
    ASSERT_EQ(lfd_env_expert_act(env, obs, act), LFD_OK);
    ASSERT_EQ(lfd_env_step(env, act, obs, &r, &flags), LFD_OK);
  }
  EXPECT_EQ(steps, 500);
  EXPECT_EQ(flags, LFD_END_TRUNCATED | LFD_END_SUCCESS);
  lfd_env_destroy(env);
}

// Through the loader: liblfd finds liblfd_bullet.so beside itself.
TEST(Exports, LoaderFindsTheAdapter) {
  lfd_env* env = nullptr;
  ASSERT_EQ(lfd_env_create("bullet:cartpole?force=5", nullptr, &env), LFD_OK) << lfd_last_error();
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  EXPECT_EQ(info.obs_dim, 4u);
  EXPECT_EQ(info.horizon, 500u);
  EXPECT_STREQ(info.name, "bullet:cartpole?force=5");
  float obs[4], r;
  uint32_t flags;
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  const float a = 0.5f;
  EXPECT_EQ(lfd_env_step(env, &a, obs, &r, &flags), LFD_OK);
  EXPECT_EQ(r, 1.0f);
  lfd_env_destroy(env);
  char buf[2048];
  size_t len = 0;
  ASSERT_EQ(lfd_env_describe("bullet:push", buf, sizeof buf, &len), LFD_OK) << lfd_last_error();
  EXPECT_NE(std::string(buf).find("reward=sparse"), std::string::npos) << buf;
  ASSERT_EQ(lfd_env_list(buf, sizeof buf, &len), LFD_OK);
  EXPECT_NE(std::string(buf).find("bullet:cartpole_swingup"), std::string::npos) << buf;
  EXPECT_EQ(lfd_env_create("bullet:nope", nullptr, &env), LFD_E_NOT_FOUND);
}

}  // namespace
