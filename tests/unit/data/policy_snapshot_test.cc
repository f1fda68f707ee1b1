#include "data/policy_snapshot.h"

#include <gtest/gtest.h>

#include <cmath>

#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;
using test::make_layer;
using test::make_policy;

TEST(PolicySnapshot, FindNetwork) {
  const PolicySnapshot p = make_policy();
  ASSERT_NE(p.find_network("pi"), nullptr);
  EXPECT_EQ(p.find_network("pi")->output_dim(), 2u);
  EXPECT_EQ(p.find_network("value")->output_dim(), 1u);
  EXPECT_EQ(p.find_network("nope"), nullptr);
}

TEST(PolicySnapshot, ValidPolicyPasses) { make_policy().validate(); }

TEST(PolicySnapshot, NeedsPiWithRightInput) {
  PolicySnapshot p = make_policy();
  p.networks.erase(p.networks.begin());
  expect_error(LFD_E_FORMAT, "no network named 'pi'", [&] { p.validate(); });
  p = make_policy();
  p.obs_dim = 4;
  p.obs_shift.clear();
  p.obs_scale.clear();
  expect_error(LFD_E_FORMAT, "takes 3 inputs, expected obs_dim 4", [&] { p.validate(); });
}

TEST(PolicySnapshot, HeadOutputSizes) {
  PolicySnapshot p = make_policy();
  p.head = HeadKind::kDeterministic;
  p.log_std.clear();
  p.validate();
  p.head = HeadKind::kGaussianStateStd;
  expect_error(LFD_E_FORMAT, "gaussian_state_std head over box(2) needs 4", [&] { p.validate(); });
  p.networks[0].layers[1] = make_layer(4, 4, Activation::kIdentity, false, 0.1f);
  p.validate();
  p = make_policy();
  p.log_std = {0.0f};
  expect_error(LFD_E_FORMAT, "log_std has 1 values, a gaussian head needs 2",
               [&] { p.validate(); });
  p.log_std = {0.0f, NAN};
  expect_error(LFD_E_FORMAT, "log_std has a NaN", [&] { p.validate(); });
  p = make_policy();
  p.head = HeadKind::kDeterministic;
  expect_error(LFD_E_FORMAT, "only a gaussian head has log_std", [&] { p.validate(); });
}

TEST(PolicySnapshot, CategoricalHead) {
  PolicySnapshot p = make_policy();
  p.act_space = ActionSpace::discrete(3);
  p.head = HeadKind::kCategorical;
  p.squash = Squash::kNone;
  p.log_std.clear();
  p.act_kind = LFD_ACT_ARGMAX;
  expect_error(LFD_E_FORMAT, "categorical head over discrete(3) needs 3", [&] { p.validate(); });
  p.networks[0].layers[1] = make_layer(4, 3, Activation::kIdentity, false, 0.1f);
  p.validate();
  p.act_kind = LFD_ACT_MEAN;
  expect_error(LFD_E_FORMAT, "use argmax", [&] { p.validate(); });
  p.act_kind = LFD_ACT_ARGMAX;
  p.head = HeadKind::kDeterministic;
  expect_error(LFD_E_FORMAT, "does not fit a discrete(3)", [&] { p.validate(); });
}

TEST(PolicySnapshot, EnumRanges) {
  PolicySnapshot p = make_policy();
  p.head = static_cast<HeadKind>(7);
  expect_error(LFD_E_FORMAT, "head kind 7 is unknown", [&] { p.validate(); });
  p = make_policy();
  p.squash = static_cast<Squash>(2);
  expect_error(LFD_E_FORMAT, "squash 2 is unknown", [&] { p.validate(); });
  p = make_policy();
  p.act_kind = 3;
  expect_error(LFD_E_FORMAT, "act kind 3 is unknown", [&] { p.validate(); });
  p = make_policy();
  p.networks[0].layers[0].activation = static_cast<Activation>(9);
  expect_error(LFD_E_FORMAT, "unknown activation 9", [&] { p.validate(); });
}

TEST(PolicySnapshot, TanhSquashNeedsFiniteBounds) {
  PolicySnapshot p = make_policy();
  p.act_space.high[1] = INFINITY;
  expect_error(LFD_E_FORMAT, "tanh squash needs finite action bounds", [&] { p.validate(); });
  p.squash = Squash::kNone;
  p.validate();
  p.act_space.low.clear();
  p.act_space.high.clear();
  p.validate();
}

TEST(PolicySnapshot, NormalizerAndFiniteness) {
  PolicySnapshot p = make_policy();
  p.obs_shift.push_back(0);
  expect_error(LFD_E_FORMAT, "obs_shift has 4 values, expected 3", [&] { p.validate(); });
  p = make_policy();
  p.obs_scale = {1, NAN, 1};
  expect_error(LFD_E_FORMAT, "normalizer has a NaN", [&] { p.validate(); });
  p = make_policy();
  p.obs_clip = 0;
  expect_error(LFD_E_FORMAT, "obs_clip", [&] { p.validate(); });
  p = make_policy();
  p.obs_shift.clear();
  p.obs_scale.clear();
  p.validate();
  p.networks[1].layers[0].weight[0] = INFINITY;
  expect_error(LFD_E_FORMAT, "network 'value' layer 0 has a non-finite parameter",
               [&] { p.validate(); });
}

TEST(PolicySnapshot, NamesAndProcedure) {
  PolicySnapshot p = make_policy();
  p.algorithm = "";
  expect_error(LFD_E_FORMAT, "policy algorithm has 0 bytes", [&] { p.validate(); });
  p = make_policy();
  p.networks[1].name = "pi";
  expect_error(LFD_E_FORMAT, "two networks named 'pi'", [&] { p.validate(); });
  p = make_policy();
  p.act_kind = LFD_ACT_PROCEDURE;
  expect_error(LFD_E_FORMAT, "procedure name has 0 bytes", [&] { p.validate(); });
  p.procedure = "vins_shoot";
  p.procedure_params["samples"] = 64;
  p.validate();
  p.procedure_params["sigma"] = NAN;
  expect_error(LFD_E_FORMAT, "parameter 'sigma' is not finite", [&] { p.validate(); });
  p = make_policy();
  p.format_version = 2;
  expect_error(LFD_E_FORMAT, "format version 2", [&] { p.validate(); });
  p = make_policy();
  p.fields.push_back({"x", 2, 2});
  expect_error(LFD_E_FORMAT, "field 'x' covers", [&] { p.validate(); });
}

}  // namespace
}  // namespace lfd
