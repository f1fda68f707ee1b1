// lfd_record through the C API: the versioned options struct and epsilon-random actions.
#include <cstddef>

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

}  // namespace
