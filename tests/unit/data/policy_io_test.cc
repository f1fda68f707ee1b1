#include "data/fb.h"  // first: disables FlatBuffers' asserts

#include "data/policy_io.h"

#include <gtest/gtest.h>

#include <cmath>

#include "data/envelope.h"
#include "data/fb_convert.h"
#include "schemas/policy_generated.h"
#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;
using test::make_layer;
using test::make_policy;
using test::same_bits;
using test::TempDir;

void expect_same_policy(const PolicySnapshot& a, const PolicySnapshot& b) {
  EXPECT_EQ(a.format_version, b.format_version);
  EXPECT_EQ(a.algorithm, b.algorithm);
  EXPECT_EQ(a.obs_dim, b.obs_dim);
  EXPECT_TRUE(a.act_space.compatible(b.act_space));
  EXPECT_TRUE(same_bits(a.act_space.low, b.act_space.low));
  EXPECT_TRUE(same_bits(a.act_space.high, b.act_space.high));
  EXPECT_EQ(a.fields, b.fields);
  EXPECT_TRUE(same_bits(a.obs_shift, b.obs_shift));
  EXPECT_TRUE(same_bits(a.obs_scale, b.obs_scale));
  EXPECT_EQ(std::memcmp(&a.obs_clip, &b.obs_clip, sizeof(float)), 0);
  ASSERT_EQ(a.networks.size(), b.networks.size());
  for (size_t i = 0; i < a.networks.size(); ++i)
    test::expect_same_network(a.networks[i], b.networks[i]);
  EXPECT_EQ(a.head, b.head);
  EXPECT_EQ(a.squash, b.squash);
  EXPECT_TRUE(same_bits(a.log_std, b.log_std));
  EXPECT_EQ(a.act_kind, b.act_kind);
  EXPECT_EQ(a.procedure, b.procedure);
  EXPECT_EQ(a.procedure_params, b.procedure_params);
  EXPECT_EQ(a.metadata, b.metadata);
}

PolicySnapshot round_trip(const PolicySnapshot& p) {
  const auto img = serialize_policy(p);
  return parse_policy(img.data(), img.size());
}

TEST(PolicyIo, RoundTripIsBitExact) {
  PolicySnapshot p = make_policy();
  p.networks[0].layers[0].weight[3] = -0.0f;
  p.networks[0].layers[0].weight[4] = 1.17549435e-38f;
  p.obs_clip = 3.3f;
  const PolicySnapshot back = round_trip(p);
  expect_same_policy(p, back);
  EXPECT_TRUE(std::signbit(back.networks[0].layers[0].weight[3]));
}

TEST(PolicyIo, RoundTripVariants) {
  PolicySnapshot p = make_policy();
  p.act_space = ActionSpace::discrete(3);
  p.head = HeadKind::kCategorical;
  p.squash = Squash::kNone;
  p.log_std.clear();
  p.act_kind = LFD_ACT_ARGMAX;
  p.networks[0].layers[1] = make_layer(4, 3, Activation::kRelu, true, 0.4f);
  p.obs_shift.clear();
  p.obs_scale.clear();
  p.fields.clear();
  p.metadata.clear();
  expect_same_policy(p, round_trip(p));

  PolicySnapshot q = make_policy();
  q.act_kind = LFD_ACT_PROCEDURE;
  q.procedure = "vins_shoot";
  q.procedure_params = {{"samples", 64}, {"sigma", 0.1}};
  q.head = HeadKind::kGaussianStateStd;
  q.log_std.clear();
  q.networks[0].layers[1] = make_layer(4, 4, Activation::kIdentity, false, 0.4f);
  expect_same_policy(q, round_trip(q));
}

TEST(PolicyIo, SaveAndLoad) {
  TempDir dir;
  const PolicySnapshot p = make_policy();
  save_policy(p, dir.file("p.lfdp"));
  expect_same_policy(p, load_policy(dir.file("p.lfdp")));
  expect_error(LFD_E_IO, "cannot open", [&] { load_policy(dir.file("none.lfdp")); });
}

TEST(PolicyIo, SerializeRefusesInvalidPolicy) {
  PolicySnapshot p = make_policy();
  p.networks.clear();
  expect_error(LFD_E_INVALID_ARGUMENT,
               "cannot save an invalid policy: policy has no network named 'pi'",
               [&] { serialize_policy(p); });
}

TEST(PolicyIo, DatasetFileIsNotAPolicy) {
  std::vector<uint8_t> payload(100, 0);
  const auto img = seal_envelope(kKindDataset, 1, payload.data(), payload.size());
  expect_error(LFD_E_FORMAT, "this is a dataset file (LFDD), expected a policy file (LFDP)",
               [&] { parse_policy(img.data(), img.size()); });
}

// ---- Hand-built FlatBuffers inside a valid envelope: the snapshot is written
// without validation, with options to leave fields out or store raw enums.

struct Raw {
  PolicySnapshot p = make_policy();
  bool omit_algorithm = false, omit_space = false, omit_networks = false;
  int head = -1, squash = -1;  // raw enum values when >= 0
  int activation = -1;         // raw value for pi layer 0
  bool duplicate_param = false;
};

std::vector<uint8_t> build(const Raw& r) {
  using namespace internal;
  const PolicySnapshot& p = r.p;
  FlatBufferBuilder b;
  const auto algorithm = r.omit_algorithm ? 0 : b.CreateString(p.algorithm);
  const auto space = r.omit_space ? 0 : write_action_space(b, p.act_space);
  const auto fields = write_fields(b, p.fields);
  const auto shift = b.CreateVector(p.obs_shift);
  const auto scale = b.CreateVector(p.obs_scale);
  Offset<Vector<Offset<fb::Network>>> nets = 0;
  if (!r.omit_networks) {
    std::vector<NetworkData> n = p.networks;
    nets = write_networks(b, n);
  }
  const auto log_std = b.CreateVector(p.log_std);
  const auto procedure = b.CreateString(p.procedure);
  std::vector<Offset<fb::NamedDouble>> params;
  for (const auto& kv : p.procedure_params)
    params.push_back(fb::CreateNamedDouble(b, b.CreateString(kv.first), kv.second));
  if (r.duplicate_param) params.push_back(fb::CreateNamedDouble(b, b.CreateString("a"), 1));
  if (r.duplicate_param) params.push_back(fb::CreateNamedDouble(b, b.CreateString("a"), 2));
  const auto pv = b.CreateVector(params);
  const auto md = write_key_values(b, p.metadata);
  const auto head = static_cast<fb::HeadKind>(r.head >= 0 ? r.head : static_cast<int>(p.head));
  const auto squash =
      static_cast<fb::Squash>(r.squash >= 0 ? r.squash : static_cast<int>(p.squash));
  b.Finish(fb::CreatePolicy(b, p.format_version, algorithm, p.obs_dim, space, fields, shift, scale,
                            p.obs_clip, nets, head, squash, log_std, p.act_kind, procedure, pv, md),
           fb::PolicyIdentifier());
  return seal_envelope(kKindPolicy, 1, b.GetBufferPointer(), b.GetSize());
}

void expect_bad(const Raw& r, const std::string& part) {
  const auto img = build(r);
  expect_error(LFD_E_FORMAT, part, [&] { parse_policy(img.data(), img.size()); });
}

TEST(PolicyIoMalformed, BaselineIsValid) {
  const auto img = build(Raw());
  expect_same_policy(make_policy(), parse_policy(img.data(), img.size()));
}

TEST(PolicyIoMalformed, AbsentOptionalFieldsTakeDefaults) {
  using namespace internal;
  FlatBufferBuilder b;
  const auto alg = b.CreateString("bc");
  const auto space = write_action_space(b, ActionSpace::box(2));
  NetworkData pi;
  pi.name = "pi";
  pi.layers.push_back(make_layer(3, 2, Activation::kIdentity, false, 0.5f));
  const auto nets = write_networks(b, {pi});
  fb::PolicyBuilder t(b);
  t.add_format_version(1);
  t.add_algorithm(alg);
  t.add_obs_dim(3);
  t.add_action_space(space);
  t.add_networks(nets);
  b.Finish(t.Finish(), fb::PolicyIdentifier());
  const auto img = seal_envelope(kKindPolicy, 1, b.GetBufferPointer(), b.GetSize());
  const PolicySnapshot p = parse_policy(img.data(), img.size());
  EXPECT_EQ(p.obs_clip, 10.0f);
  EXPECT_TRUE(p.obs_shift.empty() && p.obs_scale.empty() && p.log_std.empty());
  EXPECT_EQ(p.head, HeadKind::kDeterministic);
  EXPECT_EQ(p.squash, Squash::kNone);
  EXPECT_EQ(p.act_kind, static_cast<uint32_t>(LFD_ACT_MEAN));
  EXPECT_TRUE(p.fields.empty() && p.metadata.empty() && p.procedure.empty());
}

TEST(PolicyIoMalformed, WrongDims) {
  Raw r;
  r.p.networks[0].layers[1] = make_layer(4, 3, Activation::kIdentity, false, 0.1f);
  expect_bad(r, "network 'pi' gives 3 outputs, a gaussian head over box(2) needs 2");
  r = Raw();
  r.p.networks[0].layers[0].weight.pop_back();
  expect_bad(r, "layer 0 has 11 weights and 4 biases, expected 12 and 4");
  r = Raw();
  r.p.networks[0].layers[1].in = 5;
  expect_bad(r, "layer 1 takes 5 inputs but layer 0 gives 4");
  r = Raw();
  r.p.networks[0].layers[0].ln_gain.pop_back();
  expect_bad(r, "layer-norm gains");
  r = Raw();
  r.p.obs_shift.pop_back();
  expect_bad(r, "obs_shift has 2 values, expected 3");
  r = Raw();
  r.p.obs_dim = 5;
  r.p.obs_shift.clear();
  r.p.obs_scale.clear();
  expect_bad(r, "takes 3 inputs, expected obs_dim 5");
  r = Raw();
  r.p.networks[0].layers[0].in = 0xFFFFFFFFu;
  expect_bad(r, "has shape 4x4294967295");
}

TEST(PolicyIoMalformed, NonFinite) {
  Raw r;
  r.p.networks[0].layers[0].weight[5] = NAN;
  expect_bad(r, "network 'pi' layer 0 has a non-finite parameter");
  r = Raw();
  r.p.networks[1].layers[0].bias[0] = -INFINITY;
  expect_bad(r, "network 'value' layer 0 has a non-finite parameter");
  r = Raw();
  r.p.log_std[0] = NAN;
  expect_bad(r, "log_std has a NaN");
  r = Raw();
  r.p.obs_clip = NAN;
  expect_bad(r, "obs_clip");
}

TEST(PolicyIoMalformed, BadEnums) {
  Raw r;
  r.head = 200;
  expect_bad(r, "head kind 200 is unknown");
  r = Raw();
  r.squash = 3;
  expect_bad(r, "squash 3 is unknown");
  r = Raw();
  r.p.act_kind = 77;
  expect_bad(r, "act kind 77 is unknown");
  r = Raw();
  r.p.networks[0].layers[0].activation = static_cast<Activation>(3);
  expect_bad(r, "unknown activation 3");
  r = Raw();
  r.p.act_space.kind = 2;
  expect_bad(r, "kind 2 is unknown");
}

TEST(PolicyIoMalformed, MissingPieces) {
  Raw r;
  r.p.networks.erase(r.p.networks.begin());
  expect_bad(r, "no network named 'pi'");
  r = Raw();
  r.omit_networks = true;
  expect_bad(r, "required field 'networks' is missing");
  r = Raw();
  r.omit_algorithm = true;
  expect_bad(r, "required field policy 'algorithm' is missing");
  r = Raw();
  r.omit_space = true;
  expect_bad(r, "required field 'action_space' is missing");
  r = Raw();
  r.p.format_version = 0;
  expect_bad(r, "required field 'format_version' is missing");
  r = Raw();
  r.p.networks[0].layers.clear();
  expect_bad(r, "network 'pi' has no 'layers'");
  r = Raw();
  r.p.networks[1].name = "pi";
  expect_bad(r, "two networks named 'pi'");
  r = Raw();
  r.duplicate_param = true;
  expect_bad(r, "parameter 'a' is given twice");
  r = Raw();
  r.p.act_space.high[0] = INFINITY;
  expect_bad(r, "tanh squash needs finite action bounds");
}

}  // namespace
}  // namespace lfd
