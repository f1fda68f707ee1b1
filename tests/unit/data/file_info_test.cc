#include "data/file_info.h"

#include <gtest/gtest.h>

#include "data/checkpoint_io.h"
#include "data/dataset_io.h"
#include "data/policy_io.h"
#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(FileInfo, DescribesDatasetPerLevel) {
  const Dataset ds = test::make_dataset(4);
  const auto img = serialize_dataset(ds);
  const std::string s = describe_bytes(img.data(), img.size());
  EXPECT_TRUE(has(s, "dataset file (LFDD), format version 2")) << s;
  EXPECT_TRUE(has(s, "observations: 3 values; fields: pos[0..2), goal[2..3)")) << s;
  EXPECT_TRUE(has(s, "actions: box(2) bounds [-1, 1] [-2, 2]")) << s;
  EXPECT_TRUE(has(s, "task = unit")) << s;
  EXPECT_TRUE(has(s, "episodes: 4, steps: 16")) << s;
  EXPECT_TRUE(has(s, "digest " + dataset_digest(ds))) << s;
  // Level 0: episodes 0 and 2, one success (episode 0).
  EXPECT_TRUE(has(s, "      0         2         8")) << s;
  EXPECT_TRUE(has(s, "50.0%")) << s;
}

TEST(FileInfo, DescribesPolicy) {
  const auto img = serialize_policy(test::make_policy());
  const std::string s = describe_bytes(img.data(), img.size());
  EXPECT_TRUE(has(s, "policy file (LFDP)")) << s;
  EXPECT_TRUE(has(s, "algorithm: bc")) << s;
  EXPECT_TRUE(has(s, "normalized (clip 5)")) << s;
  EXPECT_TRUE(has(s, "head: gaussian, tanh squash; act: mean")) << s;
  EXPECT_TRUE(has(s, "pi: 3 -> 4 tanh+ln -> 2 identity  (34 parameters)")) << s;
  EXPECT_TRUE(has(s, "value: 3 -> 1 relu  (4 parameters)")) << s;
  EXPECT_TRUE(has(s, "networks: 2, 38 parameters")) << s;
}

TEST(FileInfo, DescribesCheckpointAndShardedFile) {
  LearnerState st;
  st.algorithm = "vins";
  st.networks = test::make_policy().networks;
  st.datasets.push_back(test::make_dataset(2));
  const auto img = serialize_checkpoint(st);
  const std::string s = describe_bytes(img.data(), img.size());
  EXPECT_TRUE(has(s, "checkpoint file (LFDC)")) << s;
  EXPECT_TRUE(has(s, "dataset 0: 2 episodes, 8 steps")) << s;

  test::TempDir dir;
  testing::set_dataset_shard_bytes(4000);
  save_dataset(test::make_dataset(12, 20), dir.file("s.lfdd"));
  testing::set_dataset_shard_bytes(0);
  const std::string d = describe_file(dir.file("s.lfdd"));
  EXPECT_TRUE(has(d, "shards:")) << d;
  EXPECT_TRUE(has(d, "episodes: 12, steps: 240")) << d;
}

TEST(FileInfo, Errors) {
  const uint8_t junk[64] = {};
  expect_error(LFD_E_FORMAT, "not an lfd file", [&] { describe_bytes(junk, sizeof junk); });
  expect_error(LFD_E_IO, "cannot open", [] { describe_file("/nonexistent/x.lfdd"); });
}

}  // namespace
}  // namespace lfd
