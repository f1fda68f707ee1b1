#include "file_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lfd/lfd.h"
#include "lfd/lfd_mujoco.h"
#include "mujoco/mj_test_util.h"

namespace {

class FileEnvTest : public ::testing::Test {
 protected:
  void SetUp() override { path_ = lfd_mujoco_test::write_temp(lfd_mujoco_test::kCartXml); }
  void TearDown() override {
    lfd_env_destroy(env_);
    std::remove(path_.c_str());
  }
  std::string path_;
  lfd_env* env_ = nullptr;
};

TEST_F(FileEnvTest, InfoFieldsAndBounds) {
  ASSERT_EQ(lfd_mujoco_env_create_from_file(path_.c_str(), lfd_mujoco_test::kCartMapping,
                                            nullptr, &env_),
            LFD_OK)
      << lfd_last_error();
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env_, &info), LFD_OK);
  EXPECT_EQ(info.obs_dim, 10u);
  EXPECT_EQ(info.act_dim, 1u);
  EXPECT_EQ(info.horizon, 200u);
  EXPECT_EQ(info.num_fields, 6u);
  EXPECT_EQ(info.state_dim, 5u);
  EXPECT_EQ(info.has_bounds, 1u);
  EXPECT_EQ(std::string(info.name).find("mujoco:file:lfd_mj_"), 0u) << info.name;
  char name[LFD_NAME_MAX];
  uint32_t off = 0, size = 0;
  ASSERT_EQ(lfd_env_field(env_, 5, name, &off, &size), LFD_OK);
  EXPECT_STREQ(name, "sens");
  EXPECT_EQ(off, 9u);
  EXPECT_EQ(size, 1u);
  float lo = 0, hi = 0;
  ASSERT_EQ(lfd_env_action_bounds(env_, &lo, &hi), LFD_OK);
  EXPECT_EQ(lo, -1.0f);
  EXPECT_EQ(hi, 1.0f);
}

TEST_F(FileEnvTest, EpisodeRunsAndEndsByTerminationOrHorizon) {
  lfd_config* cfg = nullptr;
  ASSERT_EQ(lfd_config_create(&cfg), LFD_OK);
  ASSERT_EQ(lfd_config_set(cfg, "horizon", "30"), LFD_OK);
  ASSERT_EQ(lfd_config_set(cfg, "reset_noise", "0.01"), LFD_OK);
  ASSERT_EQ(lfd_config_set(cfg, "name", "cart_test"), LFD_OK);
  ASSERT_EQ(lfd_mujoco_env_create_from_file(path_.c_str(), lfd_mujoco_test::kCartMapping, cfg,
                                            &env_),
            LFD_OK)
      << lfd_last_error();
  lfd_config_destroy(cfg);
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env_, &info), LFD_OK);
  EXPECT_STREQ(info.name, "cart_test");
  float obs[10], r;
  uint32_t flags = 0;
  ASSERT_EQ(lfd_env_reset(env_, 3, obs), LFD_OK) << lfd_last_error();
  int steps = 0;
  while (flags == 0 && steps < 100) {
    const float act[1] = {steps % 2 ? 1.0f : -1.0f};
    ASSERT_EQ(lfd_env_step(env_, act, obs, &r, &flags), LFD_OK) << lfd_last_error();
    EXPECT_TRUE(std::isfinite(r));
    ++steps;
  }
  EXPECT_LE(steps, 30);
  EXPECT_NE(flags, 0u);
  if (steps == 30) {
    EXPECT_NE(flags & LFD_END_TRUNCATED, 0u);
  }
}

TEST_F(FileEnvTest, NanActionRefused) {
  ASSERT_EQ(lfd_mujoco_env_create_from_file(path_.c_str(), lfd_mujoco_test::kCartMapping,
                                            nullptr, &env_),
            LFD_OK);
  float obs[10], r;
  uint32_t flags;
  ASSERT_EQ(lfd_env_reset(env_, 1, obs), LFD_OK);
  const float bad[1] = {NAN};
  EXPECT_EQ(lfd_env_step(env_, bad, obs, &r, &flags), LFD_E_NUMERIC);
  const float ok[1] = {0.0f};
  EXPECT_EQ(lfd_env_step(env_, ok, obs, &r, &flags), LFD_OK) << lfd_last_error();
}

TEST_F(FileEnvTest, StateAccessThroughLiblfd) {
  ASSERT_EQ(lfd_mujoco_env_create_from_file(path_.c_str(), lfd_mujoco_test::kCartMapping,
                                            nullptr, &env_),
            LFD_OK);
  float obs[10], o1[10], o2[10], r;
  uint32_t flags;
  ASSERT_EQ(lfd_env_reset(env_, 1, obs), LFD_OK);
  const float act[1] = {0.7f};
  ASSERT_EQ(lfd_env_step(env_, act, obs, &r, &flags), LFD_OK);
  double state[5];
  ASSERT_EQ(lfd_env_get_state(env_, state), LFD_OK) << lfd_last_error();
  ASSERT_EQ(lfd_env_step(env_, act, o1, &r, &flags), LFD_OK);
  ASSERT_EQ(lfd_env_set_state(env_, state, obs), LFD_OK) << lfd_last_error();
  ASSERT_EQ(lfd_env_step(env_, act, o2, &r, &flags), LFD_OK);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(o1[i], o2[i]) << i;
}

TEST_F(FileEnvTest, Errors) {
  // Missing file.
  EXPECT_EQ(lfd_mujoco_env_create_from_file("/nonexistent/m.xml", lfd_mujoco_test::kCartMapping,
                                            nullptr, &env_),
            LFD_E_IO);
  EXPECT_NE(std::string(lfd_last_error()).find("/nonexistent/m.xml"), std::string::npos);
  // Broken MJCF: MuJoCo's message, and the process is still here.
  const std::string broken = lfd_mujoco_test::write_temp(
      "<mujoco><worldbody><body><joint type='hinge'/><geom size='x'/></body></worldbody>"
      "</mujoco>");
  EXPECT_EQ(lfd_mujoco_env_create_from_file(broken.c_str(), lfd_mujoco_test::kCartMapping,
                                            nullptr, &env_),
            LFD_E_FORMAT);
  const std::string msg = lfd_last_error();
  EXPECT_NE(msg.find("MuJoCo refused"), std::string::npos) << msg;
  EXPECT_NE(msg.find("size"), std::string::npos) << msg;
  std::remove(broken.c_str());
  // Bad mapping, naming the line and the name.
  EXPECT_EQ(lfd_mujoco_env_create_from_file(path_.c_str(), "obs a qpos slider\naction pusher\n",
                                            nullptr, &env_),
            LFD_E_FORMAT);
  EXPECT_NE(std::string(lfd_last_error()).find("line 2"), std::string::npos);
  EXPECT_NE(std::string(lfd_last_error()).find("pusher"), std::string::npos);
  // Unknown option.
  lfd_config* cfg = nullptr;
  ASSERT_EQ(lfd_config_create(&cfg), LFD_OK);
  ASSERT_EQ(lfd_config_set(cfg, "frameskip", "2"), LFD_OK);
  EXPECT_EQ(lfd_mujoco_env_create_from_file(path_.c_str(), lfd_mujoco_test::kCartMapping, cfg,
                                            &env_),
            LFD_E_CONFIG);
  EXPECT_NE(std::string(lfd_last_error()).find("frame_skip"), std::string::npos)
      << lfd_last_error();
  lfd_config_destroy(cfg);
  EXPECT_EQ(lfd_mujoco_env_create_from_file(nullptr, "x", nullptr, &env_),
            LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(env_, nullptr);
}

void control_error(const mjModel*, mjData*) { mju_error("injected failure in mjcb_control"); }

TEST_F(FileEnvTest, InjectedMuJoCoErrorIsAnErrorNotAnExit) {
  ASSERT_EQ(lfd_mujoco_env_create_from_file(path_.c_str(), lfd_mujoco_test::kCartMapping,
                                            nullptr, &env_),
            LFD_OK);
  float obs[10], r;
  uint32_t flags;
  ASSERT_EQ(lfd_env_reset(env_, 1, obs), LFD_OK);
  const float act[1] = {0.0f};
  mjcb_control = control_error;
  const lfd_status rc = lfd_env_step(env_, act, obs, &r, &flags);
  mjcb_control = nullptr;
  EXPECT_EQ(rc, LFD_E_CALLBACK);
  EXPECT_NE(std::string(lfd_last_error()).find("injected failure"), std::string::npos)
      << lfd_last_error();
  // Issue 18, finding 4: the episode is over; stepping on is LFD_E_STATE until a reset.
  EXPECT_EQ(lfd_env_step(env_, act, obs, &r, &flags), LFD_E_STATE);
  EXPECT_NE(std::string(lfd_last_error()).find("last step failed; call reset"),
            std::string::npos)
      << lfd_last_error();
  ASSERT_EQ(lfd_env_reset(env_, 1, obs), LFD_OK) << lfd_last_error();
  EXPECT_EQ(lfd_env_step(env_, act, obs, &r, &flags), LFD_OK) << lfd_last_error();
}

TEST_F(FileEnvTest, HugeStateEndsTruncatedWithSimFailure) {
  ASSERT_EQ(lfd_mujoco_env_create_from_file(path_.c_str(), lfd_mujoco_test::kCartMapping,
                                            nullptr, &env_),
            LFD_OK);
  float obs[10], r;
  uint32_t flags = 0;
  ASSERT_EQ(lfd_env_reset(env_, 1, obs), LFD_OK);
  double state[5];
  ASSERT_EQ(lfd_env_get_state(env_, state), LFD_OK);
  state[4] = 1e15;  // hinge velocity: MuJoCo's own bad-state reset
  ASSERT_EQ(lfd_env_set_state(env_, state, obs), LFD_OK) << lfd_last_error();
  const float act[1] = {0.0f};
  ASSERT_EQ(lfd_env_step(env_, act, obs, &r, &flags), LFD_OK) << lfd_last_error();
  EXPECT_EQ(flags, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
  EXPECT_EQ(r, 0.0f);
  EXPECT_EQ(lfd_env_step(env_, act, obs, &r, &flags), LFD_E_STATE);
}

}  // namespace

namespace {

// The complete example of docs/envs/mujoco.md, run on its model.
TEST(FileEnvDoc, CompleteExampleOfTheDocsWorks) {
  std::ifstream doc(std::string(LFD_TEST_DATA_DIR) + "/../../docs/envs/mujoco.md");
  ASSERT_TRUE(doc.good());
  std::stringstream all;
  all << doc.rdbuf();
  const std::string text = all.str();
  const size_t sec = text.find("### Complete example");
  ASSERT_NE(sec, std::string::npos);
  const size_t open = text.find("```\n", sec);
  const size_t close = text.find("```", open + 4);
  ASSERT_NE(close, std::string::npos);
  const std::string mapping = text.substr(open + 4, close - open - 4);
  const std::string model = std::string(LFD_TEST_DATA_DIR) + "/mujoco/hopper_goal.xml";
  lfd_env* env = nullptr;
  ASSERT_EQ(lfd_mujoco_env_create_from_file(model.c_str(), mapping.c_str(), nullptr, &env),
            LFD_OK)
      << lfd_last_error();
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  EXPECT_EQ(info.obs_dim, 5u + 6u + 2u + 2u);
  EXPECT_EQ(info.act_dim, 3u);
  EXPECT_EQ(info.horizon, 1000u);
  std::vector<float> obs(info.obs_dim);
  float r = 0;
  uint32_t flags = 0;
  ASSERT_EQ(lfd_env_reset(env, 1, obs.data()), LFD_OK);
  const float act[3] = {0.2f, -0.3f, 0.1f};
  int steps = 0;
  while (flags == 0 && steps < 300) {
    ASSERT_EQ(lfd_env_step(env, act, obs.data(), &r, &flags), LFD_OK) << lfd_last_error();
    ++steps;
  }
  EXPECT_EQ(flags & LFD_END_SIM_FAILURE, 0u);
  lfd_env_destroy(env);
}

}  // namespace
