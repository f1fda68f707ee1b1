#include "attach.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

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

// Issue 20: goals of an attached env drawn at each reset from the seed (the
// same seed, the same goal), set by the host with lfd_mujoco_env_set_goal,
// and held success; the recorder takes the host's goal too.
TEST(Attach, GoalsDrawnAtResetAndSetByTheHost) {
  mjModel* m = lfd_mujoco_test::load_text(lfd_mujoco_test::kCartXml);
  ASSERT_NE(m, nullptr);
  mjData* d = mj_makeData(m);
  const char* mapping =
      "goal x uniform -1 1\n"
      "obs q qpos slider\n"
      "obs goal pos goal:x\n"
      "action push\n"
      "success distance body:cart goal:x x below 0.5\n"
      "success_hold 2\n"
      "horizon 20\n";
  lfd_env* env = nullptr;
  ASSERT_EQ(lfd_mujoco_env_attach(m, d, mapping, nullptr, &env), LFD_OK) << lfd_last_error();
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  const uint32_t base = 1 + m->nq + m->nv + m->na;
  EXPECT_EQ(info.state_dim, base + 1 + 1);  // streak, goal
  float a[2], b[2], c[2];
  ASSERT_EQ(lfd_env_reset(env, 1, a), LFD_OK);
  ASSERT_EQ(lfd_env_reset(env, 2, b), LFD_OK);
  ASSERT_EQ(lfd_env_reset(env, 1, c), LFD_OK);
  EXPECT_EQ(a[1], c[1]);
  EXPECT_NE(a[1], b[1]);
  EXPECT_LE(std::fabs(a[1]), 1.0f);
  // The host's goal, on the cart: success on the second step, not the first.
  const double on[1] = {0.0}, bad[1] = {NAN};
  float obs[2], r;
  uint32_t flags = 0;
  ASSERT_EQ(lfd_mujoco_env_set_goal(env, "x", on, 1, obs), LFD_OK) << lfd_last_error();
  EXPECT_EQ(obs[1], 0.0f);
  EXPECT_EQ(lfd_mujoco_env_set_goal(env, "x", bad, 1, obs), LFD_E_NUMERIC);
  EXPECT_EQ(lfd_mujoco_env_set_goal(env, "y", on, 1, obs), LFD_E_NOT_FOUND);
  EXPECT_EQ(lfd_mujoco_env_set_goal(env, "x", on, 2, obs), LFD_E_DIMENSION);
  EXPECT_EQ(lfd_mujoco_env_set_goal(nullptr, "x", on, 1, obs), LFD_E_INVALID_HANDLE);
  const float zero[1] = {0};
  ASSERT_EQ(lfd_env_step(env, zero, obs, &r, &flags), LFD_OK);
  EXPECT_EQ(flags, 0u);
  ASSERT_EQ(lfd_env_step(env, zero, obs, &r, &flags), LFD_OK);
  EXPECT_EQ(flags, LFD_END_SUCCESS | LFD_END_TERMINATED);
  lfd_env* task = nullptr;
  ASSERT_EQ(lfd_env_create("builtin:point_reach", nullptr, &task), LFD_OK);
  EXPECT_EQ(lfd_mujoco_env_set_goal(task, "x", on, 1, obs), LFD_E_UNSUPPORTED);
  EXPECT_NE(std::string(lfd_last_error()).find("lfd_mujoco_env_attach"), std::string::npos);
  lfd_env_destroy(task);
  // lfd_record without a policy: an attached world has no expert; the
  // message points at the recorder, the way a host records its own loop.
  lfd_dataset* none = nullptr;
  ASSERT_EQ(lfd_dataset_create_for_env(env, &none), LFD_OK);
  lfd_record_options ro = LFD_RECORD_OPTIONS_INIT;
  ro.episodes = 1;
  EXPECT_EQ(lfd_record(env, nullptr, &ro, none, nullptr, nullptr), LFD_E_UNSUPPORTED);
  EXPECT_NE(std::string(lfd_last_error()).find("lfd_mujoco_recorder_"), std::string::npos)
      << lfd_last_error();
  lfd_dataset_destroy(none);
  ASSERT_EQ(lfd_env_destroy(env), LFD_OK);

  // The recorder: the host's goal is observed and judged.
  lfd_dataset* ds = nullptr;
  ASSERT_EQ(lfd_dataset_create(2, 1, &ds), LFD_OK);
  lfd_mujoco_recorder* rec = nullptr;
  ASSERT_EQ(lfd_mujoco_recorder_create(m, d, mapping, nullptr, ds, &rec), LFD_OK)
      << lfd_last_error();
  const double far[1] = {0.9};
  ASSERT_EQ(lfd_mujoco_recorder_set_goal(rec, "x", far, 1), LFD_OK);
  EXPECT_EQ(lfd_mujoco_recorder_set_goal(rec, "x", far, 3), LFD_E_DIMENSION);
  mj_resetData(m, d);
  mj_forward(m, d);
  ASSERT_EQ(lfd_mujoco_recorder_begin(rec, 0), LFD_OK);
  for (int k = 0; k < 3; ++k) {
    mj_step(m, d);
    ASSERT_EQ(lfd_mujoco_recorder_step(rec, zero, nullptr, &flags), LFD_OK);
    EXPECT_EQ(flags, 0u);  // the cart at 0 is 0.9 away
  }
  ASSERT_EQ(lfd_mujoco_recorder_set_goal(rec, "x", on, 1), LFD_OK);
  mj_step(m, d);
  ASSERT_EQ(lfd_mujoco_recorder_step(rec, zero, nullptr, &flags), LFD_OK);
  EXPECT_EQ(flags, 0u);
  mj_step(m, d);
  ASSERT_EQ(lfd_mujoco_recorder_step(rec, zero, nullptr, &flags), LFD_OK);
  EXPECT_EQ(flags, LFD_END_SUCCESS | LFD_END_TERMINATED);
  lfd_episode_info ei = LFD_EPISODE_INFO_INIT;
  ASSERT_EQ(lfd_dataset_episode_info(ds, 0, &ei), LFD_OK);
  std::vector<float> o((ei.steps + 1) * 2);
  ASSERT_EQ(lfd_dataset_episode_data(ds, 0, o.data(), nullptr, nullptr), LFD_OK);
  EXPECT_FLOAT_EQ(o[1], 0.9f);            // observed at the start
  EXPECT_EQ(o[o.size() - 1], 0.0f);       // and after the host changed it
  EXPECT_EQ(lfd_mujoco_recorder_destroy(rec), LFD_OK);
  lfd_dataset_destroy(ds);
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace
