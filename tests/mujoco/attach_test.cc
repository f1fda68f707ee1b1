#include "attach.h"

#include <gtest/gtest.h>

#include <string>

#include "lfd/lfd.h"
#include "lfd/lfd_mujoco.h"
#include "mujoco/mj_test_util.h"

namespace {

TEST(Attach, HostKeepsItsModelAndDataAfterDestroy) {
  mjModel* m = lfd_mujoco_test::load_text(lfd_mujoco_test::kCartXml);
  ASSERT_NE(m, nullptr);
  mjData* d = mj_makeData(m);
  // The host has stepped a bit already.
  for (int i = 0; i < 5; ++i) mj_step(m, d);
  mjtNum* const qpos = d->qpos;
  mjtNum* const ctrl = d->ctrl;
  lfd_env* env = nullptr;
  ASSERT_EQ(lfd_mujoco_env_attach(m, d, lfd_mujoco_test::kCartMapping, nullptr, &env), LFD_OK)
      << lfd_last_error();
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  EXPECT_STREQ(info.name, "mujoco:attached");
  float obs[10], r;
  uint32_t flags;
  ASSERT_EQ(lfd_env_reset(env, 1, obs), LFD_OK) << lfd_last_error();
  EXPECT_EQ(d->time, 0.0);  // reset acted on the host's data
  const float act[1] = {0.75f};
  ASSERT_EQ(lfd_env_step(env, act, obs, &r, &flags), LFD_OK) << lfd_last_error();
  EXPECT_EQ(d->ctrl[0], 0.75);
  EXPECT_NEAR(d->time, 0.02, 1e-12);  // frame_skip 2 from the mapping
  ASSERT_EQ(lfd_env_destroy(env), LFD_OK);
  // Not freed, not reallocated: the host goes on with the same pointers.
  EXPECT_EQ(d->qpos, qpos);
  EXPECT_EQ(d->ctrl, ctrl);
  for (int i = 0; i < 20; ++i) mj_step(m, d);
  EXPECT_NEAR(d->time, 0.22, 1e-9);
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(Attach, Errors) {
  mjModel* m = lfd_mujoco_test::load_text(lfd_mujoco_test::kCartXml);
  ASSERT_NE(m, nullptr);
  mjData* d = mj_makeData(m);
  lfd_env* env = nullptr;
  EXPECT_EQ(lfd_mujoco_env_attach(nullptr, d, "x", nullptr, &env), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(lfd_mujoco_env_attach(m, nullptr, "x", nullptr, &env), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(lfd_mujoco_env_attach(m, d, nullptr, nullptr, &env), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(lfd_mujoco_env_attach(m, d, "obs x pos body:nobody\naction push\n", nullptr, &env),
            LFD_E_FORMAT);
  EXPECT_NE(std::string(lfd_last_error()).find("nobody"), std::string::npos);
  EXPECT_EQ(env, nullptr);
  // The failed attach freed nothing of the host's.
  mj_step(m, d);
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace
