#include "data/fb.h"  // first: disables FlatBuffers' asserts

#include "data/checkpoint_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "data/envelope.h"
#include "data/fb_convert.h"
#include "schemas/checkpoint_generated.h"
#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;
using test::TempDir;

LearnerState make_state() {
  LearnerState s;
  s.algorithm = "bc";
  s.config = {{"lr", "0.001"}, {"hidden", "64,64"}};
  s.networks = test::make_policy().networks;
  s.floats["adam.m.pi"] = {0.1f, -0.2f, NAN, INFINITY};
  s.floats["empty"] = {};
  s.doubles["best_loss"] = {INFINITY};
  s.doubles["norm.mean"] = {1.0 / 3.0, -2.5};
  s.u64s["rng"] = {0xFFFFFFFFFFFFFFFFull, 1, 0x123456789ABCDEF0ull, 42};
  s.u64s["step"] = {1000};
  s.strings["phase"] = "offline";
  s.datasets.push_back(test::make_dataset(3));
  s.datasets.push_back(test::make_dataset(2, 3, true));
  return s;
}

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

TEST(CheckpointIo, RoundTripIsBitExact) {
  const LearnerState s = make_state();
  const auto img = serialize_checkpoint(s);
  const LearnerState b = parse_checkpoint(img.data(), img.size());
  EXPECT_EQ(b.format_version, 1u);
  EXPECT_EQ(b.algorithm, s.algorithm);
  EXPECT_EQ(b.config, s.config);
  ASSERT_EQ(b.networks.size(), s.networks.size());
  for (size_t i = 0; i < s.networks.size(); ++i)
    test::expect_same_network(s.networks[i], b.networks[i]);
  ASSERT_EQ(b.floats.size(), s.floats.size());
  for (const auto& kv : s.floats)
    EXPECT_TRUE(same_bits(kv.second, b.floats.at(kv.first))) << kv.first;
  ASSERT_EQ(b.doubles.size(), s.doubles.size());
  for (const auto& kv : s.doubles)
    EXPECT_TRUE(same_bits(kv.second, b.doubles.at(kv.first))) << kv.first;
  EXPECT_EQ(b.u64s, s.u64s);
  EXPECT_EQ(b.strings, s.strings);
  ASSERT_EQ(b.datasets.size(), 2u);
  test::expect_same_dataset(s.datasets[0], b.datasets[0]);
  test::expect_same_dataset(s.datasets[1], b.datasets[1]);
  // Serialization is deterministic.
  EXPECT_EQ(serialize_checkpoint(b), img);
}

TEST(CheckpointIo, SaveLoadAndEmptyState) {
  TempDir dir;
  LearnerState s;
  s.algorithm = "ppo";
  save_checkpoint(s, dir.file("c.lfdc"));
  const LearnerState b = load_checkpoint(dir.file("c.lfdc"));
  EXPECT_EQ(b.algorithm, "ppo");
  EXPECT_TRUE(b.networks.empty() && b.datasets.empty() && b.floats.empty());
}

TEST(CheckpointIo, InvalidStatesAreRefused) {
  LearnerState s = make_state();
  s.algorithm.clear();
  expect_error(LFD_E_INVALID_ARGUMENT, "checkpoint algorithm", [&] { serialize_checkpoint(s); });
  s = make_state();
  s.networks[1].name = "pi";
  expect_error(LFD_E_INVALID_ARGUMENT, "two networks named 'pi'", [&] { serialize_checkpoint(s); });
  s = make_state();
  s.networks[0].layers[0].bias.pop_back();
  expect_error(LFD_E_INVALID_ARGUMENT, "biases", [&] { serialize_checkpoint(s); });
  s = make_state();
  s.floats[""] = {1};
  expect_error(LFD_E_INVALID_ARGUMENT, "slot key", [&] { serialize_checkpoint(s); });
}

// Hand-built checkpoints inside a valid envelope.
TEST(CheckpointIoMalformed, RejectsBadContent) {
  using namespace internal;
  auto image = [](auto&& fill) {
    FlatBufferBuilder b;
    fill(b);
    return seal_envelope(kKindCheckpoint, 1, b.GetBufferPointer(), b.GetSize());
  };
  auto bad = [](const std::vector<uint8_t>& img, const std::string& part) {
    expect_error(LFD_E_FORMAT, part, [&] { parse_checkpoint(img.data(), img.size()); });
  };
  bad(image([](FlatBufferBuilder& b) {
        b.Finish(fb::CreateCheckpoint(b, 1), fb::CheckpointIdentifier());
      }),
      "required field checkpoint 'algorithm' is missing");
  bad(image([](FlatBufferBuilder& b) {
        b.Finish(fb::CreateCheckpoint(b, 0, b.CreateString("bc")), fb::CheckpointIdentifier());
      }),
      "'format_version' is missing");
  bad(image([](FlatBufferBuilder& b) {
        const auto alg = b.CreateString("bc");
        std::vector<Offset<fb::FloatSlot>> v;
        v.push_back(
            fb::CreateFloatSlot(b, b.CreateString("m"), b.CreateVector(std::vector<float>{1})));
        v.push_back(
            fb::CreateFloatSlot(b, b.CreateString("m"), b.CreateVector(std::vector<float>{2})));
        const auto floats = b.CreateVector(v);
        b.Finish(fb::CreateCheckpoint(b, 1, alg, 0, 0, floats), fb::CheckpointIdentifier());
      }),
      "float slot 'm' is given twice");
  bad(image([](FlatBufferBuilder& b) {
        const auto alg = b.CreateString("bc");
        std::vector<NetworkData> nets = test::make_policy().networks;
        nets[0].layers[0].weight[0] = NAN;
        const auto n = write_networks(b, nets);
        b.Finish(fb::CreateCheckpoint(b, 1, alg, 0, n), fb::CheckpointIdentifier());
      }),
      "non-finite parameter");
  bad(image([](FlatBufferBuilder& b) {
        const auto alg = b.CreateString("bc");
        const Dataset ds = test::make_dataset(1);
        ShardInfo s;
        s.total_episodes = 5;  // but one episode is stored
        std::vector<Offset<fb::Dataset>> v{write_dataset(b, ds, 0, 1, s)};
        const auto dsv = b.CreateVector(v);
        b.Finish(fb::CreateCheckpoint(b, 1, alg, 0, 0, 0, 0, 0, 0, dsv),
                 fb::CheckpointIdentifier());
      }),
      "checkpoint dataset 0: total_episodes is 5");
}

}  // namespace
}  // namespace lfd
