// Golden files: format version 1 (tests/data/golden_v1.lfdd, .lfdp, lfd 1.0)
// and the dataset's format version 2 (golden_v2.lfdd, lfd 1.2: observation
// bounds and the env spec).
//
// THESE FILES MUST NEVER BE REGENERATED. They are what those versions wrote;
// every later lfd must load them with exactly this content. If a test here
// fails, the loader broke compatibility: fix the loader, not the files. A new
// format version gets new files (golden_vN.*) next to these.
//
// The generator is the DISABLED_ test at the end (see tests/data/README.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "data/atomic_file.h"
#include "data/crc32c.h"
#include "data/dataset_io.h"
#include "data/envelope.h"
#include "data/file_info.h"
#include "data/policy_io.h"
#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;

const std::string kDatasetPath = std::string(LFD_TEST_DATA_DIR) + "/golden_v1.lfdd";
const std::string kPolicyPath = std::string(LFD_TEST_DATA_DIR) + "/golden_v1.lfdp";
const std::string kDatasetV2Path = std::string(LFD_TEST_DATA_DIR) + "/golden_v2.lfdd";

// The content of golden_v1.lfdd, as literals.
Dataset golden_dataset() {
  Dataset ds(3, ActionSpace::box(2, {-1.0f, -1.0f}, {1.0f, 1.0f}));
  ds.fields() = {{"pos", 0, 2}, {"goal", 2, 1}};
  ds.metadata() = {{"generator", "tests/unit/data/golden_test.cc"},
                   {"sdk_version", "1.0.0"},
                   {"seed", "7"},
                   {"task", "golden"}};
  Episode a;
  a.quality_level = 0;
  a.obs = {0.0f, 0.0f, 1.0f, 0.25f, 0.125f, 1.0f, 0.75f, 0.5f, 1.0f};
  a.act = {0.5f, 0.25f, 0.875f, 0.75f};
  a.rew = {-0.1f, 1.0f};
  a.end_flags = LFD_END_TERMINATED | LFD_END_SUCCESS;
  a.source = "expert";
  ds.add_episode(a);
  Episode b;
  b.quality_level = 0;
  b.obs = {0.1f, -0.2f, -1.0f, 0.2f, -0.4f, -1.0f, 0.3f, -0.6f, -1.0f, 0.4f, -0.8f, -1.0f};
  b.act = {0.1f, -0.2f, 0.1f, -0.2f, 0.1f, -0.2f};
  b.rew = {-0.5f, -0.25f, -0.125f};
  b.end_flags = LFD_END_TRUNCATED;
  b.source = "expert";
  ds.add_episode(b);
  Episode c;
  c.quality_level = 1;
  c.obs = {-0.3f, 0.3f, 0.5f, -0.33333334f, 0.6666667f, 0.5f, 3.0e-5f, -7.5e4f, 0.5f};
  c.act = {-1.0f, 1.0f, 0.0f, -0.0f};
  c.rew = {0.0f, -2.0f};
  c.end_flags = LFD_END_TERMINATED;
  c.source = "noisy expert noise=0.3";
  ds.add_episode(c);
  return ds;
}

// The digest of golden_dataset(); fixed forever (it is stored in snapshots).
const char kGoldenDatasetDigest[] = "57fef7a0f97bb077";

// The content of golden_v2.lfdd: the v1 content with what version 2 adds
// (observation bounds, one coordinate unbounded; the env spec).
Dataset golden_dataset_v2() {
  Dataset ds = golden_dataset();
  ds.set_observation_bounds({-1.0f, -INFINITY, 0.0f}, {1.0f, INFINITY, 1.0f});
  ds.set_env("builtin:point_reach?max_steps=3");
  ds.metadata()["sdk_version"] = "1.2.0";
  return ds;
}

// The content of golden_v1.lfdp, as literals.
PolicySnapshot golden_policy() {
  PolicySnapshot p;
  p.algorithm = "bc";
  p.obs_dim = 3;
  p.act_space = ActionSpace::box(2, {-1.0f, -1.0f}, {1.0f, 1.0f});
  p.fields = {{"pos", 0, 2}, {"goal", 2, 1}};
  p.obs_shift = {0.1f, 0.2f, 0.3f};
  p.obs_scale = {2.0f, 4.0f, 0.5f};
  p.obs_clip = 5.0f;
  NetworkData pi;
  pi.name = "pi";
  LayerData l0;
  l0.in = 3;
  l0.out = 4;
  l0.activation = Activation::kTanh;
  l0.layer_norm = true;
  l0.weight = {0.1f, -0.2f, 0.3f, -0.4f, 0.5f, -0.6f, 0.7f, -0.8f, 0.9f, -1.0f, 1.1f, -1.2f};
  l0.bias = {0.01f, 0.02f, -0.03f, 0.0f};
  l0.ln_gain = {1.0f, 1.5f, 0.5f, 2.0f};
  l0.ln_bias = {0.0f, -0.1f, 0.1f, 0.25f};
  LayerData l1;
  l1.in = 4;
  l1.out = 2;
  l1.activation = Activation::kIdentity;
  l1.weight = {0.25f, -0.5f, 0.75f, -1.0f, 1.25f, -1.5f, 1.75f, -2.0f};
  l1.bias = {0.125f, -0.125f};
  pi.layers = {l0, l1};
  p.networks = {pi};
  p.head = HeadKind::kGaussian;
  p.squash = Squash::kTanh;
  p.log_std = {-0.5f, -1.0f};
  p.act_kind = LFD_ACT_MEAN;
  p.metadata = {{"config", "epochs=10;hidden=4;loss=nll"},
                {"dataset_digest", kGoldenDatasetDigest},
                {"sdk_version", "1.0.0"}};
  return p;
}

// Sizes and CRC-32C of the shipped files: a regenerated file fails here.
constexpr size_t kDatasetBytes = 928;
constexpr uint32_t kDatasetCrc = 0x79267827;
constexpr size_t kPolicyBytes = 800;
constexpr uint32_t kPolicyCrc = 0x47029ea5;
constexpr size_t kDatasetV2Bytes = 1016;
constexpr uint32_t kDatasetV2Crc = 0xa75b3fc7;
const char kGoldenDatasetV2Digest[] = "7c221a14ddc2ef86";

TEST(Golden, FilesAreTheShippedBytes) {
  const auto d = read_file(kDatasetPath);
  EXPECT_EQ(d.size(), kDatasetBytes);
  EXPECT_EQ(crc32c(d.data(), d.size()), kDatasetCrc);
  const auto p = read_file(kPolicyPath);
  EXPECT_EQ(p.size(), kPolicyBytes);
  EXPECT_EQ(crc32c(p.data(), p.size()), kPolicyCrc);
  const auto d2 = read_file(kDatasetV2Path);
  EXPECT_EQ(d2.size(), kDatasetV2Bytes);
  EXPECT_EQ(crc32c(d2.data(), d2.size()), kDatasetV2Crc);
}

TEST(Golden, DatasetV2LoadsWithExactContent) {
  const Dataset ds = load_dataset(kDatasetV2Path);
  test::expect_same_dataset(golden_dataset_v2(), ds);
  EXPECT_EQ(ds.env(), "builtin:point_reach?max_steps=3");
  EXPECT_EQ(ds.obs_low()[1], -INFINITY);
  EXPECT_EQ(dataset_digest(ds), kGoldenDatasetV2Digest);
  const std::string d = describe_file(kDatasetV2Path);
  EXPECT_NE(d.find("dataset file (LFDD), format version 2"), std::string::npos) << d;
  EXPECT_NE(d.find("observations: 3 values bounds [-1, 1] [-inf, inf] [0, 1]"), std::string::npos)
      << d;
  EXPECT_NE(d.find("env: builtin:point_reach?max_steps=3"), std::string::npos) << d;
}

TEST(Golden, DatasetV1SavesAsV2WithItsDigestKept) {
  // A version-1 dataset has neither addition: its digest (stored in the
  // snapshots trained on it) is the same under version 2.
  const Dataset v1 = load_dataset(kDatasetPath);
  const auto img = serialize_dataset(v1);
  EXPECT_EQ(dataset_digest(parse_dataset(img.data(), img.size())), kGoldenDatasetDigest);
  EXPECT_NE(dataset_digest(golden_dataset_v2()), kGoldenDatasetDigest);
}

TEST(Golden, DatasetV1LoadsWithExactContent) {
  const Dataset ds = load_dataset(kDatasetPath);
  test::expect_same_dataset(golden_dataset(), ds);
  EXPECT_EQ(dataset_digest(ds), kGoldenDatasetDigest);
  const auto stats = ds.level_stats();
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[0].episodes, 2u);
  EXPECT_EQ(stats[0].steps, 5u);
  EXPECT_DOUBLE_EQ(stats[0].success_rate, 0.5);
  EXPECT_EQ(stats[1].level, 1);
}

TEST(Golden, PolicyV1LoadsWithExactContent) {
  const PolicySnapshot p = load_policy(kPolicyPath);
  const PolicySnapshot want = golden_policy();
  EXPECT_EQ(p.format_version, 1u);
  EXPECT_EQ(p.algorithm, want.algorithm);
  EXPECT_EQ(p.obs_dim, want.obs_dim);
  EXPECT_TRUE(p.act_space.compatible(want.act_space));
  EXPECT_TRUE(test::same_bits(p.act_space.low, want.act_space.low));
  EXPECT_TRUE(test::same_bits(p.act_space.high, want.act_space.high));
  EXPECT_EQ(p.fields, want.fields);
  EXPECT_TRUE(test::same_bits(p.obs_shift, want.obs_shift));
  EXPECT_TRUE(test::same_bits(p.obs_scale, want.obs_scale));
  EXPECT_EQ(p.obs_clip, want.obs_clip);
  ASSERT_EQ(p.networks.size(), 1u);
  test::expect_same_network(p.networks[0], want.networks[0]);
  EXPECT_EQ(p.networks[0].num_parameters(), 12u + 4 + 4 + 4 + 8 + 2);
  EXPECT_EQ(p.head, HeadKind::kGaussian);
  EXPECT_EQ(p.squash, Squash::kTanh);
  EXPECT_TRUE(test::same_bits(p.log_std, want.log_std));
  EXPECT_EQ(p.act_kind, static_cast<uint32_t>(LFD_ACT_MEAN));
  EXPECT_TRUE(p.procedure.empty());
  EXPECT_TRUE(p.procedure_params.empty());
  EXPECT_EQ(p.metadata, want.metadata);
}

TEST(Golden, DescribeFiles) {
  const std::string d = describe_file(kDatasetPath);
  EXPECT_NE(d.find("dataset file (LFDD), format version 1"), std::string::npos) << d;
  EXPECT_NE(d.find("episodes: 3, steps: 7"), std::string::npos) << d;
  const std::string p = describe_file(kPolicyPath);
  EXPECT_NE(p.find("policy file (LFDP), format version 1"), std::string::npos) << p;
  EXPECT_NE(p.find("pi: 3 -> 4 tanh+ln -> 2 identity  (34 parameters)"), std::string::npos) << p;
}

// Every shorter prefix and every single-bit flip must be LFD_E_FORMAT.
void expect_all_corruptions_rejected(const std::string& path, bool policy) {
  std::vector<uint8_t> bytes = read_file(path);
  ASSERT_GT(bytes.size(), 32u);
  auto parse = [policy](const std::vector<uint8_t>& b, size_t n) {
    if (policy)
      parse_policy(b.data(), n);
    else
      parse_dataset(b.data(), n);
  };
  parse(bytes, bytes.size());  // the intact file loads
  size_t rejected = 0;
  for (size_t n = 0; n < bytes.size(); ++n) {
    try {
      parse(bytes, n);
      ADD_FAILURE() << path << " truncated to " << n << " bytes was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), LFD_E_FORMAT) << e.what();
      ++rejected;
    }
  }
  for (size_t bit = 0; bit < bytes.size() * 8; ++bit) {
    bytes[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    try {
      parse(bytes, bytes.size());
      ADD_FAILURE() << path << " with bit " << bit << " flipped was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), LFD_E_FORMAT) << e.what();
      ++rejected;
    }
    bytes[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  }
  EXPECT_EQ(rejected, bytes.size() * 9);
}

TEST(Golden, EveryTruncationAndBitFlipOfTheDatasetIsRejected) {
  expect_all_corruptions_rejected(kDatasetPath, false);
  expect_all_corruptions_rejected(kDatasetV2Path, false);
}

TEST(Golden, EveryTruncationAndBitFlipOfThePolicyIsRejected) {
  expect_all_corruptions_rejected(kPolicyPath, true);
}

// Behind a valid envelope (checksums recomputed) corrupted payloads reach the
// Verifier and the meaning checks: each must load or be LFD_E_FORMAT, never
// crash or throw anything else. (Some flips, e.g. in a float, stay valid.)
void expect_resealed_flips_handled(const std::string& path, bool policy, uint32_t version) {
  const std::vector<uint8_t> file = read_file(path);
  std::vector<uint8_t> payload(file.begin() + kEnvelopeHeaderBytes, file.end());
  const char* kind = policy ? kKindPolicy : kKindDataset;
  size_t rejected = 0, tried = 0;
  // Every third bit: each byte, varying bit positions, a third of the time.
  for (size_t bit = 0; bit < payload.size() * 8; bit += 3, ++tried) {
    payload[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    const auto img = seal_envelope(kind, version, payload.data(), payload.size());
    try {
      if (policy)
        parse_policy(img.data(), img.size());
      else
        parse_dataset(img.data(), img.size());
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), LFD_E_FORMAT) << e.what();
      ++rejected;
    }
    payload[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  }
  // Most flips hit offsets, lengths, identifiers or checked values.
  EXPECT_GT(rejected, tried / 4);
}

TEST(Golden, ResealedPayloadBitFlipsAreHandled) {
  expect_resealed_flips_handled(kDatasetPath, false, 1);
  expect_resealed_flips_handled(kPolicyPath, true, 1);
  expect_resealed_flips_handled(kDatasetV2Path, false, 2);
}

// The generator of the current version's files (v1's were written by lfd
// 1.0 and are never written again). Run once per format version:
//   lfd_data_tests --gtest_also_run_disabled_tests --gtest_filter=Golden.DISABLED_WriteGoldenFiles
TEST(Golden, DISABLED_WriteGoldenFiles) {
  const Dataset ds = golden_dataset_v2();
  save_dataset(ds, kDatasetV2Path);
  std::printf("golden_v2.lfdd: digest %s\n", dataset_digest(ds).c_str());
}

}  // namespace
}  // namespace lfd
