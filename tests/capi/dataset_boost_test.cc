// lfd_dataset_boost (experimental) through the C API: what it changes and
// every input it refuses without changing the dataset.
#define LFD_EXPERIMENTAL_API
#include <string>

#include "capi/capi_test_util.h"

namespace {

uint64_t episodes_of(const lfd_dataset* ds) {
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  EXPECT_EQ(lfd_dataset_info(ds, &info), LFD_OK);
  return info.episodes;
}

double mean_return_of(const lfd_dataset* ds) {
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  EXPECT_EQ(lfd_dataset_info(ds, &info), LFD_OK);
  return info.mean_return;
}

TEST(DatasetBoost, ExpertRolloutsReplaceNoisyOnesAndBadInputChangesNothing) {
  lfd_env* env = nullptr;
  ASSERT_EQ(lfd_env_create("builtin:point_reach", nullptr, &env), LFD_OK);
  lfd_dataset* ds = nullptr;
  ASSERT_EQ(lfd_dataset_create_for_env(env, &ds), LFD_OK);
  lfd_record_options ro = LFD_RECORD_OPTIONS_INIT;
  ro.episodes = 8;
  ro.noise = 1.0f;
  ASSERT_EQ(lfd_record(env, nullptr, &ro, ds, nullptr, nullptr), LFD_OK) << lfd_last_error();
  const double before = mean_return_of(ds);

  lfd_boost_options o = LFD_BOOST_OPTIONS_INIT;
  lfd_boost_result r{};
  r.struct_size = sizeof r;
  // Refused, nothing changed.
  EXPECT_EQ(lfd_dataset_boost(ds, nullptr, env, nullptr, &r, nullptr, nullptr),
            LFD_E_INVALID_ARGUMENT);
  lfd_boost_options bad = o;
  bad.by = 9;
  EXPECT_EQ(lfd_dataset_boost(ds, nullptr, env, &bad, &r, nullptr, nullptr),
            LFD_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(lfd_last_error()).find("options->by"), std::string::npos)
      << lfd_last_error();
  bad = o;
  bad.cell = 0;
  EXPECT_EQ(lfd_dataset_boost(ds, nullptr, env, &bad, &r, nullptr, nullptr),
            LFD_E_INVALID_ARGUMENT);
  lfd_env* other = nullptr;
  ASSERT_EQ(lfd_env_create("builtin:pendulum", nullptr, &other), LFD_OK);
  EXPECT_EQ(lfd_dataset_boost(ds, nullptr, other, &o, &r, nullptr, nullptr), LFD_E_DIMENSION);
  lfd_env_destroy(other);
  EXPECT_EQ(lfd_dataset_boost(nullptr, nullptr, env, &o, &r, nullptr, nullptr),
            LFD_E_INVALID_HANDLE);
  EXPECT_EQ(episodes_of(ds), 8u);
  EXPECT_EQ(mean_return_of(ds), before);

  // The expert from the same starts: better where the noise slowed it.
  ASSERT_EQ(lfd_dataset_boost(ds, nullptr, env, &o, &r, nullptr, nullptr), LFD_OK)
      << lfd_last_error();
  EXPECT_EQ(r.candidates, 8u);
  EXPECT_GT(r.replaced, 0u);
  EXPECT_EQ(r.replaced + r.added + r.rejected, 8u);
  EXPECT_EQ(episodes_of(ds), 8u);
  EXPECT_GT(mean_return_of(ds), before);

  // An open episode is refused.
  ASSERT_EQ(lfd_dataset_begin_episode(ds, 0), LFD_OK);
  EXPECT_EQ(lfd_dataset_boost(ds, nullptr, env, &o, nullptr, nullptr, nullptr), LFD_E_STATE);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

}  // namespace
