// Calls that list what an object holds: fields, metadata keys, tasks, algorithms.
#include "capi/capi_test_util.h"

namespace {

TEST(Listing, DatasetFieldsAndMetadataKeys) {
  lfd_dataset* ds = lfd_test::point_reach_demos(1);
  ASSERT_NE(ds, nullptr);
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(ds, &info));
  ASSERT_EQ(info.num_fields, 3u);  // copied from the env by lfd_record
  char name[LFD_NAME_MAX];
  uint32_t off = 0, size = 0;
  ASSERT_LFD_OK(lfd_dataset_field(ds, 2, name, &off, &size));
  EXPECT_STREQ(name, "goal");
  EXPECT_EQ(off, 4u);
  EXPECT_EQ(size, 2u);
  EXPECT_LFD_ERR(lfd_dataset_field(ds, 3, name, &off, &size), LFD_E_INVALID_ARGUMENT, "3 fields");
  ASSERT_LFD_OK(lfd_dataset_set_metadata(ds, "aaa", "first"));
  std::vector<std::string> keys;
  char key[256];
  for (uint32_t i = 0;; ++i) {
    const lfd_status s = lfd_dataset_metadata_key(ds, i, key, sizeof key, nullptr);
    if (s == LFD_E_NOT_FOUND) break;
    ASSERT_LFD_OK(s);
    keys.push_back(key);
  }
  ASSERT_GE(keys.size(), 2u);
  EXPECT_EQ(keys.front(), "aaa");
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  lfd_dataset_destroy(ds);
}

TEST(Listing, TasksAndAlgorithms) {
  char buf[1024];
  size_t n = 0;
  ASSERT_LFD_OK(lfd_env_list(buf, sizeof buf, &n));
  EXPECT_EQ(std::string(buf).size(), n);
  EXPECT_NE(std::string(buf).find("builtin:point_reach"), std::string::npos);
  EXPECT_NE(std::string(buf).find("builtin:pendulum"), std::string::npos);
  char small[4];
  EXPECT_LFD_ERR(lfd_env_list(small, sizeof small, &n), LFD_E_INVALID_ARGUMENT, "too small");
  EXPECT_GT(n, 4u);  // the needed length is reported
  ASSERT_LFD_OK(lfd_learner_list(buf, sizeof buf, nullptr));
  EXPECT_NE(std::string(buf).find("bc"), std::string::npos);
}

TEST(Listing, PolicyMetadataKeys) {
  lfd_dataset* ds = lfd_test::point_reach_demos(2);
  lfd_policy* p = lfd_test::train_bc(ds, 3, "hidden=4");
  ASSERT_NE(p, nullptr);
  std::vector<std::string> keys;
  char key[256];
  for (uint32_t i = 0; lfd_policy_metadata_key(p, i, key, sizeof key, nullptr) == LFD_OK; ++i)
    keys.push_back(key);
  EXPECT_NE(std::find(keys.begin(), keys.end(), "config"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "dataset_digest"), keys.end());
  EXPECT_EQ(lfd_policy_metadata_key(p, static_cast<uint32_t>(keys.size()), key, sizeof key, nullptr),
            LFD_E_NOT_FOUND);
  lfd_policy_destroy(p);
  lfd_dataset_destroy(ds);
}

}  // namespace
