// lfd_env_create("mujoco:<task>") through liblfd's adapter loader, which
// finds build/lib/liblfd_mujoco.so beside liblfd.so.
#include <gtest/gtest.h>

#include <string>

#include "lfd/lfd.h"
#include "lfd/lfd_mujoco.h"

namespace {

// The first task of the suite, or "" when the suite has none yet.
std::string first_task() {
  lfd_env* env = nullptr;
  const lfd_status rc = lfd_mujoco_env_create("", nullptr, &env);
  EXPECT_EQ(rc, LFD_E_NOT_FOUND);
  const std::string msg = lfd_last_error();
  const size_t p = msg.find("mujoco:", msg.find("known tasks"));
  if (p == std::string::npos) return "";
  const size_t e = msg.find_first_of(", ", p);
  return msg.substr(p + 7, e == std::string::npos ? std::string::npos : e - p - 7);
}

TEST(Loader, MujocoSpecGoesThroughTheAdapterLibrary) {
  const std::string task = first_task();
  ASSERT_FALSE(task.empty()) << "the task suite has no task";
  lfd_env* loaded = nullptr;
  ASSERT_EQ(lfd_env_create(("mujoco:" + task).c_str(), nullptr, &loaded), LFD_OK)
      << lfd_last_error();
  lfd_env* direct = nullptr;
  ASSERT_EQ(lfd_mujoco_env_create(task.c_str(), nullptr, &direct), LFD_OK) << lfd_last_error();
  struct lfd_env_info a = LFD_ENV_INFO_INIT, b = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(loaded, &a), LFD_OK);
  ASSERT_EQ(lfd_env_info(direct, &b), LFD_OK);
  EXPECT_EQ(a.obs_dim, b.obs_dim);
  EXPECT_EQ(a.act_dim, b.act_dim);
  EXPECT_EQ(a.horizon, b.horizon);
  EXPECT_STREQ(a.name, b.name);
  std::vector<float> oa(a.obs_dim), ob(b.obs_dim);
  ASSERT_EQ(lfd_env_reset(loaded, 5, oa.data()), LFD_OK) << lfd_last_error();
  ASSERT_EQ(lfd_env_reset(direct, 5, ob.data()), LFD_OK) << lfd_last_error();
  EXPECT_EQ(oa, ob);
  lfd_env_destroy(loaded);
  lfd_env_destroy(direct);
}

TEST(Loader, UnknownTaskIsNotFound) {
  lfd_env* env = nullptr;
  const lfd_status rc = lfd_env_create("mujoco:no_such_task", nullptr, &env);
  EXPECT_EQ(rc, LFD_E_NOT_FOUND) << lfd_last_error();
  EXPECT_NE(std::string(lfd_last_error()).find("no_such_task"), std::string::npos);
}

}  // namespace
