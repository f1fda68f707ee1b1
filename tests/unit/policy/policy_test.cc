#include "policy/policy.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/rng.h"

namespace lfd {
namespace {

PolicySnapshot snapshot(HeadKind head, Squash squash, uint32_t out_dim, ActionSpace as) {
  PolicySnapshot s;
  s.algorithm = "test";
  s.obs_dim = 3;
  s.act_space = as;
  Rng rng(1);
  nn::MlpSpec spec;
  spec.input_dim = 3;
  spec.hidden = {8};
  spec.output_dim = out_dim;
  nn::Mlp net(spec, rng);
  s.networks.push_back(net.to_data("pi"));
  s.head = head;
  s.squash = squash;
  if (head == HeadKind::kGaussian) s.log_std.assign(as.dim, -1.0f);
  s.act_kind = head == HeadKind::kCategorical ? LFD_ACT_ARGMAX : LFD_ACT_MEAN;
  return s;
}

TEST(PolicyTest, TanhSquashMapsTheMeanIntoTheBounds) {
  const ActionSpace as = ActionSpace::box(2, {-2, 0}, {2, 10});
  Policy p(snapshot(HeadKind::kDeterministic, Squash::kTanh, 2, as));
  const float out[2] = {0.0f, 100.0f};
  float act[2];
  p.output_to_action(out, act);
  EXPECT_NEAR(act[0], 0.0f, 1e-6);   // tanh(0) -> middle of [-2, 2]
  EXPECT_NEAR(act[1], 10.0f, 1e-4);  // saturates at the upper bound
}

TEST(PolicyTest, UnsquashedMeansAreClippedToTheBounds) {
  const ActionSpace as = ActionSpace::box(1, {-1}, {1});
  Policy p(snapshot(HeadKind::kGaussian, Squash::kNone, 1, as));
  const float out[1] = {5.0f};
  float act[1];
  p.output_to_action(out, act);
  EXPECT_EQ(act[0], 1.0f);
}

TEST(PolicyTest, CategoricalActsByArgmax) {
  Policy p(snapshot(HeadKind::kCategorical, Squash::kNone, 4, ActionSpace::discrete(4)));
  const float logits[4] = {0.1f, 3.0f, -1.0f, 2.9f};
  float act[1];
  p.output_to_action(logits, act);
  EXPECT_EQ(act[0], 1.0f);
}

TEST(PolicyTest, BatchActsLikeOneAtATimeAndNormalizes) {
  PolicySnapshot s = snapshot(HeadKind::kDeterministic, Squash::kNone, 2, ActionSpace::box(2));
  s.obs_shift = {1, 2, 3};
  s.obs_scale = {0.5f, 1, 2};
  Policy p(s);
  float norm[3];
  const float raw[3] = {3, 2, 100};
  p.normalize(raw, norm);
  EXPECT_EQ(norm[0], 1.0f);
  EXPECT_EQ(norm[1], 0.0f);
  EXPECT_EQ(norm[2], 10.0f);  // clipped at obs_clip
  std::vector<float> obs(3 * 20), one(2), many(2 * 20);
  for (size_t i = 0; i < obs.size(); ++i) obs[i] = std::sin(static_cast<float>(i));
  p.act_batch(20, obs.data(), many.data());
  for (int i = 0; i < 20; ++i) {
    p.act(obs.data() + 3 * i, one.data());
    EXPECT_NEAR(one[0], many[2 * i], 1e-5);
    EXPECT_NEAR(one[1], many[2 * i + 1], 1e-5);
  }
}

TEST(PolicyTest, SnapshotsWithoutPiOrWithAnUnknownProcedureAreRefused) {
  PolicySnapshot s = snapshot(HeadKind::kDeterministic, Squash::kNone, 2, ActionSpace::box(2));
  s.networks[0].name = "value";
  EXPECT_THROW(Policy{s}, Error);
  PolicySnapshot t = snapshot(HeadKind::kDeterministic, Squash::kNone, 2, ActionSpace::box(2));
  t.act_kind = LFD_ACT_PROCEDURE;
  t.procedure = "no_such_procedure";
  try {
    Policy q(t);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_FORMAT);
    EXPECT_NE(std::string(e.what()).find("no_such_procedure"), std::string::npos);
  }
}

}  // namespace
}  // namespace lfd
