// Files through the public API: golden files load forever, corruption is
// LFD_E_FORMAT, a failed save leaves the old file byte-identical.
#include <sys/stat.h>

#include "capi/capi_test_util.h"

using lfd_test::point_reach_demos;
using lfd_test::read_all;
using lfd_test::TempDir;

namespace {

const std::string kGoldenDataset = std::string(LFD_TEST_DATA_DIR) + "/golden_v1.lfdd";
const std::string kGoldenPolicy = std::string(LFD_TEST_DATA_DIR) + "/golden_v1.lfdp";

TEST(Files, GoldenFilesLoad) {
  lfd_dataset* ds = nullptr;
  ASSERT_LFD_OK(lfd_dataset_load(kGoldenDataset.c_str(), &ds));
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(ds, &info));
  EXPECT_GT(info.episodes, 0u);
  EXPECT_GE(info.num_levels, 2u);
  lfd_dataset_destroy(ds);
  lfd_policy* p = nullptr;
  ASSERT_LFD_OK(lfd_policy_load(kGoldenPolicy.c_str(), &p));
  struct lfd_policy_info pi = LFD_POLICY_INFO_INIT;
  ASSERT_LFD_OK(lfd_policy_info(p, &pi));
  std::vector<float> obs(pi.obs_dim, 0.25f), act(pi.act_dim);
  EXPECT_LFD_OK(lfd_policy_act(p, obs.data(), act.data()));
  lfd_policy_destroy(p);
}

// A sample of corruptions through the C API (the exhaustive sweep over every
// truncation and bit flip runs in tests/unit/data).
TEST(Files, CorruptImagesAreFormatErrors) {
  for (const std::string& path : {kGoldenDataset, kGoldenPolicy}) {
    const std::vector<unsigned char> good = read_all(path);
    ASSERT_FALSE(good.empty()) << path;
    const bool is_dataset = path == kGoldenDataset;
    for (size_t cut : {size_t{0}, size_t{3}, good.size() / 2, good.size() - 1}) {
      lfd_dataset* d = nullptr;
      lfd_policy* p = nullptr;
      const lfd_status s = is_dataset ? lfd_dataset_load_memory(good.data(), cut, &d)
                                      : lfd_policy_load_memory(good.data(), cut, &p);
      EXPECT_EQ(s, LFD_E_FORMAT) << path << " cut at " << cut;
      EXPECT_EQ(d, nullptr);
      EXPECT_EQ(p, nullptr);
    }
    for (size_t bit = 0; bit < good.size() * 8; bit += 97) {
      std::vector<unsigned char> bad = good;
      bad[bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
      lfd_dataset* d = nullptr;
      lfd_policy* p = nullptr;
      const lfd_status s = is_dataset ? lfd_dataset_load_memory(bad.data(), bad.size(), &d)
                                      : lfd_policy_load_memory(bad.data(), bad.size(), &p);
      EXPECT_EQ(s, LFD_E_FORMAT) << path << " bit " << bit;
    }
    // The wrong kind of file is refused too.
    lfd_dataset* d = nullptr;
    lfd_policy* p = nullptr;
    EXPECT_EQ(is_dataset ? lfd_policy_load_memory(good.data(), good.size(), &p)
                         : lfd_dataset_load_memory(good.data(), good.size(), &d),
              LFD_E_FORMAT);
  }
}

TEST(Files, SaveLoadRoundTripAndFailedSaveLeavesOldFile) {
  TempDir dir;
  lfd_dataset* ds = point_reach_demos(4, 0.1f, 1);
  lfd_dataset_set_metadata(ds, "note", "first");
  const std::string path = dir.file("demos.lfdd");
  ASSERT_LFD_OK(lfd_dataset_save(ds, path.c_str()));
  const std::vector<unsigned char> first = read_all(path);
  lfd_dataset* back = nullptr;
  ASSERT_LFD_OK(lfd_dataset_load(path.c_str(), &back));
  char note[16];
  ASSERT_LFD_OK(lfd_dataset_get_metadata(back, "note", note, sizeof note, nullptr));
  EXPECT_STREQ(note, "first");
  lfd_dataset_destroy(back);

  // Make the directory unwritable: the save fails, the old file survives.
  if (geteuid() != 0) {
    chmod(dir.path().c_str(), 0500);
    lfd_dataset_set_metadata(ds, "note", "second");
    EXPECT_LFD_ERR(lfd_dataset_save(ds, path.c_str()), LFD_E_IO, dir.path());
    chmod(dir.path().c_str(), 0700);
    EXPECT_EQ(read_all(path), first);
  }
  // A path whose directory does not exist.
  EXPECT_LFD_ERR(lfd_dataset_save(ds, dir.file("no/such/dir/x.lfdd").c_str()), LFD_E_IO,
                 "no/such/dir");
  // Saving over a directory fails and leaves it alone.
  EXPECT_EQ(lfd_dataset_save(ds, dir.path().c_str()), LFD_E_IO);
  EXPECT_EQ(read_all(path), first);
  lfd_dataset_destroy(ds);
}

TEST(Files, MissingFileIsAnIoErrorNamingThePath) {
  lfd_dataset* d = nullptr;
  EXPECT_LFD_ERR(lfd_dataset_load("/nonexistent/demos.lfdd", &d), LFD_E_IO,
                 "/nonexistent/demos.lfdd");
  lfd_policy* p = nullptr;
  EXPECT_LFD_ERR(lfd_policy_load("/nonexistent/p.lfdp", &p), LFD_E_IO, "/nonexistent/p.lfdp");
}

TEST(Files, SavedPolicyActsExactlyLikeTheOriginal) {
  TempDir dir;
  lfd_dataset* ds = point_reach_demos(5);
  lfd_policy* p = lfd_test::train_bc(ds, 50, "hidden=16,16");
  ASSERT_NE(p, nullptr);
  ASSERT_LFD_OK(lfd_policy_save(p, dir.file("p.lfdp").c_str()));
  lfd_policy* q = nullptr;
  ASSERT_LFD_OK(lfd_policy_load(dir.file("p.lfdp").c_str(), &q));
  float obs[6] = {0.3f, -0.4f, 0.1f, 0.0f, -0.5f, 0.6f}, a[2], b[2];
  ASSERT_LFD_OK(lfd_policy_act(p, obs, a));
  ASSERT_LFD_OK(lfd_policy_act(q, obs, b));
  EXPECT_EQ(a[0], b[0]);
  EXPECT_EQ(a[1], b[1]);
  lfd_policy_destroy(p);
  lfd_policy_destroy(q);
  lfd_dataset_destroy(ds);
}

}  // namespace
