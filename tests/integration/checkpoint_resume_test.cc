// A learner saved at step k and resumed gives the same policy, bit for bit,
// as one that never stopped.
#include "capi/capi_test_util.h"

using lfd_test::point_reach_demos;
using lfd_test::TempDir;

namespace {

std::vector<char> policy_of(lfd_learner* l) {
  lfd_policy* p = nullptr;
  EXPECT_EQ(lfd_learner_export_policy(l, &p), LFD_OK) << lfd_last_error();
  size_t n = 0;
  lfd_policy_save_memory(p, nullptr, 0, &n);
  std::vector<char> buf(n);
  EXPECT_EQ(lfd_policy_save_memory(p, buf.data(), n, &n), LFD_OK);
  lfd_policy_destroy(p);
  return buf;
}

lfd_learner* make(const lfd_dataset* ds, const char* config) {
  lfd_config* cfg;
  lfd_config_create(&cfg);
  lfd_config_parse(cfg, config);
  lfd_learner* l = nullptr;
  EXPECT_EQ(lfd_learner_create("bc", cfg, &l), LFD_OK) << lfd_last_error();
  lfd_config_destroy(cfg);
  EXPECT_EQ(lfd_learner_add_demonstrations(l, ds), LFD_OK);
  return l;
}

void resume_matches(const char* config) {
  TempDir dir;
  lfd_dataset* ds = point_reach_demos(12, 0.2f);
  lfd_learner* straight = make(ds, config);
  ASSERT_LFD_OK(lfd_learner_train(straight, 157, nullptr, nullptr));
  const std::vector<char> expected = policy_of(straight);

  // Stop mid-epoch at a step count that is not a multiple of anything.
  lfd_learner* first = make(ds, config);
  ASSERT_LFD_OK(lfd_learner_train(first, 61, nullptr, nullptr));
  ASSERT_LFD_OK(lfd_learner_save_checkpoint(first, dir.file("run.lfdc").c_str()));
  lfd_learner_destroy(first);
  lfd_learner* resumed = nullptr;
  ASSERT_LFD_OK(lfd_learner_load_checkpoint(dir.file("run.lfdc").c_str(), &resumed));
  ASSERT_LFD_OK(lfd_learner_train(resumed, 96, nullptr, nullptr));
  EXPECT_EQ(policy_of(resumed), expected);

  lfd_learner_destroy(resumed);
  lfd_learner_destroy(straight);
  lfd_dataset_destroy(ds);
}

TEST(Checkpoint, BcMseResumesBitIdentically) { resume_matches("seed=4;hidden=16,16;batch_size=32"); }

TEST(Checkpoint, BcGaussianNllResumesBitIdentically) {
  resume_matches("seed=2;hidden=16;batch_size=40;loss=gaussian_nll;layer_norm=true");
}

TEST(Checkpoint, CorruptCheckpointIsAFormatError) {
  TempDir dir;
  const std::string path = dir.file("bad.lfdc");
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fputs("not a checkpoint at all", f);
  std::fclose(f);
  lfd_learner* l = nullptr;
  EXPECT_LFD_ERR(lfd_learner_load_checkpoint(path.c_str(), &l), LFD_E_FORMAT, "");
  EXPECT_EQ(l, nullptr);
  EXPECT_LFD_ERR(lfd_learner_load_checkpoint(dir.file("missing.lfdc").c_str(), &l), LFD_E_IO,
                 "missing.lfdc");
}

}  // namespace
