// lfd_record through the C API: the versioned options struct and epsilon-random actions.
#include <cmath>
#include <cstddef>
#include <cstring>

#include "capi/capi_test_util.h"

namespace {

// Records `episodes` episodes of point_reach's expert with `o` and returns all actions.
std::vector<float> record_actions(lfd_record_options o) {
  lfd_env* env = nullptr;
  lfd_dataset* ds = nullptr;
  std::vector<float> acts;
  if (lfd_env_create("builtin:point_reach", nullptr, &env) != LFD_OK) return acts;
  if (lfd_dataset_create(6, 2, &ds) != LFD_OK) return acts;
  const lfd_status s = lfd_record(env, nullptr, &o, ds, nullptr, nullptr);
  EXPECT_EQ(s, LFD_OK) << lfd_last_error();
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  EXPECT_EQ(lfd_dataset_info(ds, &info), LFD_OK);
  for (uint64_t i = 0; i < info.episodes; ++i) {
    lfd_episode_info ei = LFD_EPISODE_INFO_INIT;
    EXPECT_EQ(lfd_dataset_episode_info(ds, i, &ei), LFD_OK);
    std::vector<float> a(ei.steps * 2u);
    EXPECT_EQ(lfd_dataset_episode_data(ds, i, nullptr, a.data(), nullptr), LFD_OK);
    acts.insert(acts.end(), a.begin(), a.end());
  }
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
  return acts;
}

TEST(Record, VersionOneSizedOptionsAreAcceptedAndGetNoRandomActions) {
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  EXPECT_EQ(o.random_prob, 0.0f);
  o.episodes = 2;
  o.seed = 3;
  const std::vector<float> plain = record_actions(o);
  ASSERT_FALSE(plain.empty());

  // A 1.0 caller's struct ends before random_prob; whatever lies beyond it
  // (here 1.0) must not be read.
  lfd_record_options old = o;
  old.struct_size = static_cast<uint32_t>(offsetof(lfd_record_options, random_prob));
  old.random_prob = 1.0f;
  EXPECT_EQ(record_actions(old), plain);

  // With the full size the same bytes mean epsilon = 1.
  lfd_record_options full = o;
  full.random_prob = 1.0f;
  EXPECT_NE(record_actions(full), plain);
}

TEST(Record, TooSmallOptionsAndBadRandomProbAreRefused) {
  lfd_env* env = nullptr;
  lfd_dataset* ds = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &env));
  ASSERT_LFD_OK(lfd_dataset_create(6, 2, &ds));
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = 1;
  o.struct_size = static_cast<uint32_t>(offsetof(lfd_record_options, max_attempts));
  EXPECT_LFD_ERR(lfd_record(env, nullptr, &o, ds, nullptr, nullptr), LFD_E_INVALID_ARGUMENT,
                 "struct_size");
  o.struct_size = sizeof o;
  o.random_prob = 2.0f;
  EXPECT_LFD_ERR(lfd_record(env, nullptr, &o, ds, nullptr, nullptr), LFD_E_INVALID_ARGUMENT,
                 "random_prob");
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(ds, &info));
  EXPECT_EQ(info.episodes, 0u);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

// Issue 18, finding 7: episodes that end in a simulation failure are dropped
// and retried; when the attempts run out, the message says so (not "success",
// which was not asked for), and the count of attempts is 64-bit (finding 6).
int32_t nan_reset(uint64_t, float* obs, void*) {
  obs[0] = 0.0f;
  return 0;
}
int32_t nan_step(const float*, float* obs, float* reward, uint32_t* flags, void* user) {
  int* steps = static_cast<int*>(user);
  obs[0] = ++*steps % 3 == 0 ? NAN : 0.5f;  // every episode's third step blows up
  *reward = 1.0f;
  *flags = 0;
  return 0;
}

TEST(Record, SimulationFailuresAreCountedInTheMessageWhenAttemptsRunOut) {
  lfd_env_callbacks cb =
      lfd_test::box_env_callbacks(1, 1, 10, /*bounded=*/true, nullptr, nan_reset, nan_step);
  int steps = 0;
  lfd_env* env = nullptr;
  lfd_dataset* ds = nullptr;
  ASSERT_LFD_OK(lfd_env_create_callbacks(&cb, &steps, &env));
  ASSERT_LFD_OK(lfd_dataset_create(1, 1, &ds));
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = 2;
  o.max_attempts = 3;
  o.random_prob = 1.0f;  // no policy or expert needed
  const lfd_status s = lfd_record(env, nullptr, &o, ds, nullptr, nullptr);
  EXPECT_EQ(s, LFD_E_NOT_FOUND);
  const std::string msg = lfd_last_error();
  EXPECT_NE(msg.find("kept only 0 of 2 requested episodes after 3 attempts"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("3 ended in a simulation failure"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("success"), std::string::npos) << msg;
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(ds, &info));
  EXPECT_EQ(info.episodes, 0u);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

}  // namespace
