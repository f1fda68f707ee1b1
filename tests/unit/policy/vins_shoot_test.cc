#include "policy/vins_shoot.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace lfd {
namespace {

// Linear nets without hidden layers, weights set by hand.
nn::Mlp linear(uint32_t in, uint32_t out, const std::vector<float>& params) {
  nn::MlpSpec spec;
  spec.input_dim = in;
  spec.output_dim = out;
  Rng rng(1);
  nn::Mlp m(spec, rng);
  EXPECT_EQ(m.num_params(), params.size());
  for (size_t i = 0; i < params.size(); ++i) m.params()[static_cast<Eigen::Index>(i)] = params[i];
  return m;
}

VinsShootParams one_d_params() {
  VinsShootParams p;
  p.k = 256;
  p.alpha = 0.5f;
  p.seed = 7;
  p.model_idx = {1};  // the model sees and predicts obs[1]
  p.value_pos = {0};  // the value sees the model's only coordinate
  return p;
}

TEST(VinsShootTest, PicksTheCandidateWhosePredictedStateHasTheHighestValue) {
  // Model: delta = a (input [x, a], W = [0, 1]); value V(x) = -x: the best
  // candidate is the most negative action.
  const nn::Mlp model = linear(2, 1, {0.0f, 1.0f, 0.0f});
  const nn::Mlp value = linear(1, 1, {-1.0f, 0.0f});
  const ActionSpace as = ActionSpace::box(1, {-1.0f}, {1.0f});
  VinsShootParams p = one_d_params();
  const float obs[2] = {5.0f, 0.3f}, base = 0.2f;
  float a;
  vins_shoot(p, value, model, as, obs, 2, &base, &a);
  // With 256 draws the minimum of 0.2 + 0.5 U[-1, 1] is close to -0.3.
  EXPECT_LT(a, -0.28f);
  EXPECT_GE(a, -0.3f);
  // Clipping: candidates around 0.9 with alpha 0.5 cannot exceed the bound.
  const nn::Mlp up = linear(1, 1, {1.0f, 0.0f});
  const float high = 0.9f;
  vins_shoot(p, up, model, as, obs, 2, &high, &a);
  EXPECT_EQ(a, 1.0f);
  // Option zero ignores the base.
  p.zero_base = true;
  vins_shoot(p, value, model, as, obs, 2, &high, &a);
  EXPECT_LT(a, -0.48f);
}

TEST(VinsShootTest, SameObservationSameActionAndParamsRoundTrip) {
  const nn::Mlp model = linear(2, 1, {0.0f, 1.0f, 0.0f});
  const nn::Mlp value = linear(1, 1, {-1.0f, 0.0f});
  const ActionSpace as = ActionSpace::box(1, {-1.0f}, {1.0f});
  VinsShootParams p = one_d_params();
  p.k = 4;
  const float obs[2] = {0.1f, 0.2f}, base = 0.0f;
  float a1, a2;
  vins_shoot(p, value, model, as, obs, 2, &base, &a1);
  vins_shoot(p, value, model, as, obs, 2, &base, &a2);
  EXPECT_EQ(a1, a2);

  std::map<std::string, double> m;
  p.to_params(&m);
  const VinsShootParams q = VinsShootParams::from_params(m, 2);
  EXPECT_EQ(q.k, p.k);
  EXPECT_EQ(q.alpha, p.alpha);
  EXPECT_EQ(q.seed, p.seed);
  EXPECT_EQ(q.zero_base, p.zero_base);
  EXPECT_EQ(q.model_idx, p.model_idx);
  EXPECT_EQ(q.value_pos, p.value_pos);
  // An index past the observation, or a missing entry, is a format error.
  try {
    VinsShootParams::from_params(m, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_FORMAT);
  }
  m.erase("alpha");
  try {
    VinsShootParams::from_params(m, 2);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_FORMAT);
    EXPECT_NE(std::string(e.what()).find("alpha"), std::string::npos);
  }
}

}  // namespace
}  // namespace lfd
