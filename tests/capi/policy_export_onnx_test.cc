// lfd_policy_export_onnx and lfd_policy_export_onnx_memory (experimental)
// through the C API: what they write and every input they refuse. The
// graph's parity with lfd_policy_act is tests/python/test_onnx.py (OpenCV).
#define LFD_EXPERIMENTAL_API
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "capi/capi_test_util.h"

namespace {

std::string golden_policy() { return std::string(LFD_TEST_DATA_DIR) + "/golden_v1.lfdp"; }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

lfd_policy* load(const std::string& path) {
  lfd_policy* p = nullptr;
  EXPECT_EQ(lfd_policy_load(path.c_str(), &p), LFD_OK) << lfd_last_error();
  return p;
}

TEST(PolicyExportOnnx, FileAndMemoryHoldTheSameModel) {
  lfd_test::TempDir dir;
  lfd_policy* p = load(golden_policy());
  ASSERT_NE(p, nullptr);
  const std::string path = dir.file("golden.onnx");
  ASSERT_LFD_OK(lfd_policy_export_onnx(p, path.c_str()));
  const std::string file = slurp(path);
  ASSERT_GT(file.size(), 100u);
  EXPECT_EQ(static_cast<unsigned char>(file[0]), 0x08);  // ModelProto.ir_version = 7
  EXPECT_EQ(file[1], 7);

  size_t size = 0;
  ASSERT_LFD_OK(lfd_policy_export_onnx_memory(p, nullptr, 0, &size));  // size query
  EXPECT_EQ(size, file.size());
  std::vector<char> small(size - 1), buf(size);
  size_t got = 0;
  EXPECT_LFD_ERR(lfd_policy_export_onnx_memory(p, small.data(), small.size(), &got),
                 LFD_E_BUFFER_TOO_SMALL, "");
  EXPECT_EQ(got, size);
  ASSERT_LFD_OK(lfd_policy_export_onnx_memory(p, buf.data(), buf.size(), &got));
  EXPECT_EQ(std::string(buf.data(), got), file);
  EXPECT_LFD_OK(lfd_policy_destroy(p));
}

TEST(PolicyExportOnnx, BadArgumentsAreNamedAndWriteNothing) {
  lfd_test::TempDir dir;
  lfd_policy* p = load(golden_policy());
  ASSERT_NE(p, nullptr);
  const std::string path = dir.file("out.onnx");
  EXPECT_LFD_ERR(lfd_policy_export_onnx(nullptr, path.c_str()), LFD_E_INVALID_HANDLE, "policy");
  EXPECT_LFD_ERR(lfd_policy_export_onnx(p, nullptr), LFD_E_INVALID_ARGUMENT, "'path' is NULL");
  EXPECT_LFD_ERR(lfd_policy_export_onnx(p, ""), LFD_E_INVALID_ARGUMENT, "'path' is empty");
  const std::string missing = dir.file("no_such_dir/out.onnx");
  EXPECT_LFD_ERR(lfd_policy_export_onnx(p, missing.c_str()), LFD_E_IO, missing);
  EXPECT_LFD_ERR(lfd_policy_export_onnx(p, dir.path().c_str()), LFD_E_IO, dir.path());
  EXPECT_FALSE(std::ifstream(path).good());
  size_t size = 0;
  EXPECT_LFD_ERR(lfd_policy_export_onnx_memory(nullptr, nullptr, 0, &size), LFD_E_INVALID_HANDLE,
                 "policy");
  EXPECT_LFD_ERR(lfd_policy_export_onnx_memory(p, nullptr, 0, nullptr), LFD_E_INVALID_ARGUMENT,
                 "size_out");
  EXPECT_LFD_OK(lfd_policy_destroy(p));
  EXPECT_LFD_ERR(lfd_policy_export_onnx(p, path.c_str()), LFD_E_INVALID_HANDLE, "policy");
}

TEST(PolicyExportOnnx, AnExistingFileIsReplacedWhole) {
  lfd_test::TempDir dir;
  lfd_policy* p = load(golden_policy());
  ASSERT_NE(p, nullptr);
  const std::string path = dir.file("model.onnx");
  { std::ofstream(path) << "previous content"; }
  ASSERT_LFD_OK(lfd_policy_export_onnx(p, path.c_str()));  // replaces it
  EXPECT_NE(slurp(path), "previous content");
  EXPECT_LFD_OK(lfd_policy_destroy(p));
}

TEST(PolicyExportOnnx, VinsShootingPolicyIsRefusedNamingItsKind) {
  lfd_test::TempDir dir;
  lfd_dataset* demos = lfd_test::point_reach_demos(4, 0.2f);
  ASSERT_NE(demos, nullptr) << lfd_last_error();
  lfd_config* cfg = nullptr;
  ASSERT_LFD_OK(lfd_config_create(&cfg));
  for (const auto& kv : std::vector<std::pair<const char*, const char*>>{{"value_hidden", "8"},
                                                                         {"model_hidden", "8"},
                                                                         {"steps", "20"},
                                                                         {"bc_steps", "20"},
                                                                         {"k", "4"}})
    ASSERT_LFD_OK(lfd_config_set(cfg, kv.first, kv.second));
  lfd_learner* learner = nullptr;
  ASSERT_LFD_OK(lfd_learner_create("vins", cfg, &learner));
  ASSERT_LFD_OK(lfd_learner_add_demonstrations(learner, demos));
  ASSERT_LFD_OK(lfd_learner_train(learner, 0, nullptr, nullptr));
  lfd_policy* p = nullptr;
  ASSERT_LFD_OK(lfd_learner_export_policy(learner, &p));
  const std::string path = dir.file("vins.onnx"), kept = dir.file("kept.onnx");
  EXPECT_LFD_ERR(lfd_policy_export_onnx(p, path.c_str()), LFD_E_UNSUPPORTED,
                 "policy kind 'vins_shoot' (algorithm 'vins'");
  EXPECT_NE(std::string(lfd_last_error()).find("lfd_policy_export_onnx"), std::string::npos)
      << lfd_last_error();
  EXPECT_FALSE(std::ifstream(path).good());
  { std::ofstream(kept) << "previous content"; }
  EXPECT_EQ(lfd_policy_export_onnx(p, kept.c_str()), LFD_E_UNSUPPORTED);
  EXPECT_EQ(slurp(kept), "previous content");  // a refusal leaves the file as it was
  size_t size = 0;
  EXPECT_LFD_ERR(lfd_policy_export_onnx_memory(p, nullptr, 0, &size), LFD_E_UNSUPPORTED,
                 "vins_shoot");
  EXPECT_LFD_OK(lfd_policy_destroy(p));
  EXPECT_LFD_OK(lfd_learner_destroy(learner));
  EXPECT_LFD_OK(lfd_config_destroy(cfg));
  EXPECT_LFD_OK(lfd_dataset_destroy(demos));
}

}  // namespace
