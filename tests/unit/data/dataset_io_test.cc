#include "data/fb.h"  // first: disables FlatBuffers' asserts

#include "data/dataset_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>

#include "data/atomic_file.h"
#include "data/envelope.h"
#include "schemas/dataset_generated.h"
#include "schemas/policy_generated.h"
#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;
using test::expect_same_dataset;
using test::make_dataset;
using test::TempDir;

Dataset round_trip(const Dataset& ds) {
  const auto img = serialize_dataset(ds);
  return parse_dataset(img.data(), img.size());
}

TEST(DatasetIo, RoundTripIsBitExact) {
  Dataset ds = make_dataset(5);
  // Values whose bits a text round trip would lose.
  Episode ep = ds.episodes()[0];
  ep.obs[0] = 1e-38f;  // subnormal-adjacent
  ep.obs[1] = -0.0f;
  ep.rew[0] = 3.4028235e38f;
  ep.rew[1] = -3.4028235e38f;
  ep.quality_level = -1;
  ep.end_flags = LFD_END_SIM_FAILURE;
  ds.add_episode(ep);
  const Dataset back = round_trip(ds);
  expect_same_dataset(ds, back);
  EXPECT_TRUE(std::signbit(back.episodes()[5].obs[1]));
  EXPECT_EQ(dataset_digest(ds), dataset_digest(back));
}

TEST(DatasetIo, RoundTripDiscreteUnboundedAndEmpty) {
  expect_same_dataset(make_dataset(3, 2, true), round_trip(make_dataset(3, 2, true)));
  Dataset unbounded(4, ActionSpace::box(1, {-INFINITY}, {INFINITY}));
  expect_same_dataset(unbounded, round_trip(unbounded));
  Dataset bare(1, ActionSpace::box(1));
  const Dataset back = round_trip(bare);
  EXPECT_TRUE(back.episodes().empty());
  EXPECT_TRUE(back.action_space().low.empty());
  EXPECT_TRUE(back.fields().empty());
}

TEST(DatasetIo, SerializeRefusesInvalidDataset) {
  Dataset ds = make_dataset(1);
  ds.fields().push_back({"bad", 2, 9});
  expect_error(LFD_E_INVALID_ARGUMENT, "cannot save an invalid dataset",
               [&] { serialize_dataset(ds); });
}

TEST(DatasetIo, OpenEpisodeIsNotSaved) {
  Dataset ds = make_dataset(2);
  ds.begin_episode(0);
  const float obs[3] = {1, 2, 3}, act[2] = {0, 0};
  ds.add_step(obs, act, 1);
  const Dataset back = round_trip(ds);
  EXPECT_EQ(back.episodes().size(), 2u);
  EXPECT_FALSE(back.has_open_episode());
}

TEST(DatasetIo, SaveAndLoadFile) {
  TempDir dir;
  const Dataset ds = make_dataset(4);
  save_dataset(ds, dir.file("d.lfdd"));
  expect_same_dataset(ds, load_dataset(dir.file("d.lfdd")));
  expect_error(LFD_E_IO, "cannot open", [&] { load_dataset(dir.file("missing.lfdd")); });
}

TEST(DatasetIo, LoadErrorsNameThePath) {
  TempDir dir;
  const std::string path = dir.file("bad.lfdd");
  const uint8_t junk[40] = {1, 2, 3};
  write_file_atomic(path, junk, sizeof junk);
  expect_error(LFD_E_FORMAT, "'" + path + "': not an lfd file", [&] { load_dataset(path); });
}

TEST(DatasetIo, DigestIsContentHash) {
  const Dataset a = make_dataset(3);
  Dataset b = make_dataset(3);
  EXPECT_EQ(dataset_digest(a), dataset_digest(b));
  EXPECT_EQ(dataset_digest(a).size(), 16u);
  b.metadata()["seed"] = "43";
  EXPECT_NE(dataset_digest(a), dataset_digest(b));
  Dataset c = make_dataset(3);
  Episode ep = c.episodes()[0];
  Dataset d(3, c.action_space());
  d.fields() = c.fields();
  d.metadata() = c.metadata();
  ep.obs[4] = std::nextafter(ep.obs[4], 10.0f);  // one ulp
  d.add_episode(ep);
  d.add_episode(c.episodes()[1]);
  d.add_episode(c.episodes()[2]);
  EXPECT_NE(dataset_digest(c), dataset_digest(d));
}

// ---- Sharding, with an artificially small shard limit.

class DatasetShards : public ::testing::Test {
 protected:
  void SetUp() override { testing::set_dataset_shard_bytes(4000); }
  void TearDown() override { testing::set_dataset_shard_bytes(0); }
  TempDir dir_;
};

TEST_F(DatasetShards, SplitsAndLoadsBack) {
  const Dataset ds = make_dataset(12, 20);  // ~420 bytes per episode
  const std::string path = dir_.file("big.lfdd");
  save_dataset(ds, path);
  struct stat st {};
  uint32_t count = 0;
  while (stat(dataset_shard_path(path, count).c_str(), &st) == 0) ++count;
  EXPECT_GE(count, 3u);
  for (uint32_t k = 0; k < count; ++k) {
    const auto bytes = read_file(dataset_shard_path(path, k));
    DatasetShardInfo info;
    const Dataset part = parse_dataset_shard(bytes.data(), bytes.size(), &info);
    EXPECT_EQ(info.index, k);
    EXPECT_EQ(info.count, count);
    EXPECT_EQ(info.total_episodes, 12u);
    EXPECT_EQ(info.set_id, dataset_hash(ds));
    EXPECT_GE(part.episodes().size(), 1u);
    EXPECT_EQ(part.metadata(), ds.metadata());
    if (k == 1)
      expect_error(LFD_E_FORMAT, "shard 1 of", [&] { parse_dataset(bytes.data(), bytes.size()); });
  }
  expect_same_dataset(ds, load_dataset(path));
  expect_error(LFD_E_FORMAT, "is shard 1", [&] { load_dataset(dataset_shard_path(path, 1)); });
  EXPECT_EQ(serialize_dataset_shards(ds, 4000).size(), count);
  EXPECT_EQ(serialize_dataset_shards(ds, 0).size(), 1u);  // 0 = the 1.5 GiB default
}

TEST_F(DatasetShards, MissingOrForeignShardIsRejected) {
  const std::string path = dir_.file("s.lfdd");
  save_dataset(make_dataset(12, 20), path);
  const std::string other = dir_.file("other.lfdd");
  Dataset different = make_dataset(12, 20);
  different.metadata()["seed"] = "7";
  save_dataset(different, other);

  const auto shard1 = read_file(dataset_shard_path(path, 1));
  const auto foreign = read_file(dataset_shard_path(other, 1));
  write_file_atomic(dataset_shard_path(path, 1), foreign.data(), foreign.size());
  expect_error(LFD_E_FORMAT, "belongs to another save", [&] { load_dataset(path); });
  write_file_atomic(dataset_shard_path(path, 1), shard1.data(), shard1.size() - 1);
  expect_error(LFD_E_FORMAT, "truncated", [&] { load_dataset(path); });
  ASSERT_EQ(std::remove(dataset_shard_path(path, 1).c_str()), 0);
  expect_error(LFD_E_FORMAT, "is unreadable", [&] { load_dataset(path); });
}

TEST_F(DatasetShards, EpisodeLargerThanShardIsRefused) {
  expect_error(LFD_E_UNSUPPORTED, "more than one shard holds",
               [&] { save_dataset(make_dataset(2, 200), dir_.file("x.lfdd")); });
}

// ---- Hand-built FlatBuffers inside a valid envelope.

struct RawEpisode {
  int32_t level = 0;
  std::vector<float> obs{0, 0, 0, 1, 1, 1}, act{0.5f, -0.5f}, rew{1.0f};
  uint32_t flags = LFD_END_SUCCESS;
  bool success = true;
  double ret = 1.0;
  bool omit_obs = false, omit_rew = false;
};

struct RawDataset {
  uint32_t format_version = 1, obs_dim = 3;
  uint8_t kind = 0;
  uint32_t dim = 2, n = 0;
  bool omit_space = false;
  std::vector<std::pair<std::string, std::string>> metadata{{"task", "raw"}};
  std::vector<ObsField> fields{{"pos", 0, 2}};
  std::vector<RawEpisode> episodes{RawEpisode()};
  uint32_t shard_index = 0, shard_count = 1;
  int64_t total = -1;  // -1: the number of episodes
  uint32_t envelope_version = 1;
};

std::vector<uint8_t> build(const RawDataset& r) {
  flatbuffers::FlatBufferBuilder b;
  std::vector<flatbuffers::Offset<fb::Episode>> eps;
  for (const auto& e : r.episodes) {
    const auto obs = e.omit_obs ? 0 : b.CreateVector(e.obs);
    const auto act = b.CreateVector(e.act);
    const auto rew = e.omit_rew ? 0 : b.CreateVector(e.rew);
    eps.push_back(fb::CreateEpisode(b, e.level, obs, act, rew, e.flags, e.success, e.ret,
                                    b.CreateString("raw")));
  }
  const auto ev = b.CreateVector(eps);
  std::vector<flatbuffers::Offset<fb::ObsField>> fv;
  for (const auto& f : r.fields)
    fv.push_back(fb::CreateObsField(b, b.CreateString(f.name), f.offset, f.size));
  const auto fvo = b.CreateVector(fv);
  std::vector<flatbuffers::Offset<fb::KeyValue>> mv;
  for (const auto& kv : r.metadata)
    mv.push_back(fb::CreateKeyValue(b, b.CreateString(kv.first), b.CreateString(kv.second)));
  const auto mvo = b.CreateVector(mv);
  const auto space =
      r.omit_space ? 0 : fb::CreateActionSpace(b, static_cast<fb::SpaceKind>(r.kind), r.dim, r.n);
  const uint64_t total = r.total < 0 ? r.episodes.size() : static_cast<uint64_t>(r.total);
  b.Finish(fb::CreateDataset(b, r.format_version, r.obs_dim, space, fvo, ev, mvo, r.shard_index,
                             r.shard_count, 0, total),
           fb::DatasetIdentifier());
  return seal_envelope(kKindDataset, r.envelope_version, b.GetBufferPointer(), b.GetSize());
}

void expect_bad(const RawDataset& r, const std::string& part) {
  const auto img = build(r);
  expect_error(LFD_E_FORMAT, part, [&] { parse_dataset(img.data(), img.size()); });
}

TEST(DatasetIoMalformed, BaselineRawDatasetIsValid) {
  const auto img = build(RawDataset());
  const Dataset ds = parse_dataset(img.data(), img.size());
  EXPECT_EQ(ds.episodes().size(), 1u);
  EXPECT_EQ(ds.metadata().at("task"), "raw");
}

TEST(DatasetIoMalformed, AbsentOptionalFieldsTakeDefaults) {
  flatbuffers::FlatBufferBuilder b;
  const auto space = fb::CreateActionSpace(b, fb::SpaceKind::Box, 2);
  fb::DatasetBuilder t(b);
  t.add_format_version(1);
  t.add_obs_dim(4);
  t.add_action_space(space);
  b.Finish(t.Finish(), fb::DatasetIdentifier());
  const auto img = seal_envelope(kKindDataset, 1, b.GetBufferPointer(), b.GetSize());
  DatasetShardInfo info;
  const Dataset ds = parse_dataset_shard(img.data(), img.size(), &info);
  EXPECT_EQ(ds.obs_dim(), 4u);
  EXPECT_EQ(ds.act_dim(), 2u);
  EXPECT_TRUE(ds.episodes().empty() && ds.fields().empty() && ds.metadata().empty());
  EXPECT_TRUE(ds.action_space().low.empty());
  EXPECT_EQ(info.count, 1u);
  EXPECT_EQ(info.index, 0u);
}

TEST(DatasetIoMalformed, WrongDims) {
  RawDataset r;
  r.episodes[0].obs.pop_back();
  expect_bad(r, "observation values, expected (1 steps + 1) * 3 = 6");
  r = RawDataset();
  r.episodes[0].act.push_back(0);
  expect_bad(r, "3 action values");
  r = RawDataset();
  r.obs_dim = 0xFFFFFFFFu;
  expect_bad(r, "obs_dim is 4294967295");
  r = RawDataset();
  r.fields = {{"pos", 2, 2}};
  expect_bad(r, "field 'pos' covers [2, 4)");
  r = RawDataset();
  r.dim = 0;
  expect_bad(r, "0 dimensions");
}

TEST(DatasetIoMalformed, CountsThatOverflow32Bits) {
  // (T + 1) * obs_dim = 65537 * 65536 wraps to 65536 in 32 bits, which is the
  // length of obs: only a 64-bit check rejects it.
  RawDataset r;
  r.obs_dim = 65536;
  r.dim = 1;
  r.fields.clear();
  RawEpisode& e = r.episodes[0];
  e.obs.assign(65536, 0.0f);
  e.act.assign(65536, 0.0f);
  e.rew.assign(65536, 0.0f);
  e.ret = 0;
  expect_bad(r, "expected (65536 steps + 1) * 65536 = 4295032832");
}

TEST(DatasetIoMalformed, NonFiniteValues) {
  RawDataset r;
  r.episodes[0].rew = {NAN};
  expect_bad(r, "NaN or infinite reward");
  r = RawDataset();
  r.episodes[0].obs[2] = INFINITY;
  expect_bad(r, "NaN or infinite observation");
  r = RawDataset();
  r.episodes[0].act[0] = NAN;
  expect_bad(r, "NaN or infinite action");
}

TEST(DatasetIoMalformed, BadEnumsAndFlags) {
  RawDataset r;
  r.kind = 5;
  expect_bad(r, "kind 5 is unknown");
  r = RawDataset();
  r.kind = 1;
  r.dim = 1;
  r.n = 4;
  r.episodes[0].act = {4.0f};
  expect_bad(r, "integer index in 0..3");
  r = RawDataset();
  r.episodes[0].flags = 0x80 | LFD_END_SUCCESS;
  expect_bad(r, "unknown end flag bits 0x80");
  r = RawDataset();
  r.episodes[0].level = 5000;
  expect_bad(r, "quality level 5000");
}

TEST(DatasetIoMalformed, MissingRequiredFields) {
  RawDataset r;
  r.omit_space = true;
  expect_bad(r, "required field 'action_space' is missing");
  r = RawDataset();
  r.episodes[0].omit_rew = true;
  expect_bad(r, "episode 0: required field 'rew' is missing");
  r = RawDataset();
  r.episodes[0].omit_obs = true;
  expect_bad(r, "required field 'obs' is missing");
  r = RawDataset();
  r.format_version = 0;
  expect_bad(r, "required field 'format_version' is missing");
  r = RawDataset();
  r.obs_dim = 0;
  expect_bad(r, "required field 'obs_dim' is missing");
  r = RawDataset();
  r.episodes[0].rew.clear();
  r.episodes[0].act.clear();
  r.episodes[0].obs.resize(3);
  r.episodes[0].ret = 0;
  expect_bad(r, "no steps");
}

TEST(DatasetIoMalformed, InconsistentRedundantFields) {
  RawDataset r;
  r.episodes[0].success = false;
  expect_bad(r, "'success' is 0 but end_flags 0x4 say 1");
  r = RawDataset();
  r.episodes[0].ret = 2.0;
  expect_bad(r, "'episode_return' is 2 but its rewards sum to 1");
  r = RawDataset();
  r.metadata.push_back({"task", "again"});
  expect_bad(r, "the key 'task' twice");
  r = RawDataset();
  r.metadata.push_back({"k", std::string("a\0b", 3)});
  expect_bad(r, "not valid UTF-8");
}

TEST(DatasetIoMalformed, ShardFieldsAndVersions) {
  RawDataset r;
  r.shard_index = 2;
  r.shard_count = 2;
  expect_bad(r, "shard_index 2 is not below shard_count 2");
  r = RawDataset();
  r.shard_count = 0;
  expect_bad(r, "shard_count 0");
  r = RawDataset();
  r.total = 3;
  expect_bad(r, "total_episodes is 3 but the file holds 1");
  r = RawDataset();
  r.shard_count = 2;
  expect_bad(r, "shard 0 of 2");
  r = RawDataset();
  r.format_version = 3;
  expect_bad(r, "format_version 3 is newer");
  r = RawDataset();
  r.envelope_version = 3;
  expect_bad(r, "format version 3 is not supported");
}

TEST(DatasetIoMalformed, NotADatasetFlatBuffer) {
  std::vector<uint8_t> junk(64);
  for (size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<uint8_t>(i * 73 + 5);
  auto img = seal_envelope(kKindDataset, 1, junk.data(), junk.size());
  expect_error(LFD_E_FORMAT, "fails verification", [&] { parse_dataset(img.data(), img.size()); });
  // A valid policy FlatBuffer carries the wrong identifier.
  flatbuffers::FlatBufferBuilder b;
  b.Finish(fb::CreatePolicy(b, 1), fb::PolicyIdentifier());
  img = seal_envelope(kKindDataset, 1, b.GetBufferPointer(), b.GetSize());
  expect_error(LFD_E_FORMAT, "fails verification", [&] { parse_dataset(img.data(), img.size()); });
  img = seal_envelope(kKindDataset, 1, nullptr, 0);
  expect_error(LFD_E_FORMAT, "fails verification", [&] { parse_dataset(img.data(), img.size()); });
}

TEST(DatasetIoMalformed, OutOfBoundsOffsetIsCaughtByVerifier) {
  auto img = build(RawDataset());
  // Point the root offset past the end, then reseal so only the Verifier
  // stands in the way.
  std::vector<uint8_t> payload(img.begin() + kEnvelopeHeaderBytes, img.end());
  payload[0] = 0xF0;
  payload[1] = 0xFF;
  img = seal_envelope(kKindDataset, 1, payload.data(), payload.size());
  expect_error(LFD_E_FORMAT, "fails verification", [&] { parse_dataset(img.data(), img.size()); });
}

}  // namespace
}  // namespace lfd
