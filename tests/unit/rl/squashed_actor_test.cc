// Tests of the tanh-squashed Gaussian actor (sdk/rl/squashed_actor.h).
#include "rl/squashed_actor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "unit/nn/fd_check.h"

namespace lfd::rl {
namespace {

using nn::testing::fd_rel_error;
using nn::testing::fd_rel_error_of_wrong;
using nn::testing::kFdTol;
using nn::testing::random_matrix;

SquashedGaussianActor small_actor(uint64_t seed) {
  SquashedActorSpec s;
  s.obs_dim = 3;
  s.act_dim = 2;
  s.hidden = {8};
  Rng rng(seed);
  return SquashedGaussianActor(s, rng);
}

TEST(SquashedActorTest, ActionsAreInsideTheUnitBoxAndModeIsTanhOfTheMean) {
  SquashedGaussianActor actor = small_actor(1);
  Rng rng(2);
  const nn::Matrix x = random_matrix(3, 50, rng, -3, 3);
  nn::Matrix a;
  nn::RowVector lp;
  actor.sample(x, rng, &a, &lp);
  EXPECT_LE(a.cwiseAbs().maxCoeff(), 1.0f);  // tanh may round to 1 in float
  EXPECT_TRUE(lp.allFinite());
  nn::Matrix m;
  actor.mode(x, &m);
  nn::GaussianParams p;
  actor.params(x, &p);
  EXPECT_TRUE(m.isApprox(nn::Matrix(p.mean.array().tanh().matrix())));
  EXPECT_GE(p.log_std.minCoeff(), -5.0f);
  EXPECT_LE(p.log_std.maxCoeff(), 2.0f);
}

// The reparameterized loss L = sum(c . a) + sum(d . log pi) through the whole
// actor: its parameter gradient against central differences.
TEST(SquashedActorTest, ReparameterizedGradientMatchesFiniteDifferences) {
  SquashedGaussianActor actor = small_actor(3);
  Rng data(4);
  const nn::Matrix x = random_matrix(3, 5, data);
  const nn::Matrix c = random_matrix(2, 5, data);
  nn::RowVector d(5);
  d << 0.3f, -0.7f, 1.0f, 0.1f, -0.2f;
  auto loss = [&](bool grad) {
    Rng noise(9);  // the same noise every time
    nn::Matrix a;
    nn::RowVector lp;
    actor.rsample(x, noise, &a, &lp);
    if (grad) {
      actor.net().zero_grad();
      actor.rsample_backward(c, d);
    }
    return static_cast<double>(a.cwiseProduct(c).sum() + lp.dot(d));
  };
  loss(true);
  const nn::Vector g = actor.net().grads();
  auto f = [&] { return loss(false); };
  float* p = actor.net().params().data();
  const size_t n = actor.net().num_params();
  EXPECT_LT(fd_rel_error(p, n, f, g.data()), kFdTol);
  EXPECT_GT(fd_rel_error_of_wrong(p, n, f, g.data()), kFdTol);
}

TEST(SquashedActorTest, LikelihoodGradientMatchesFiniteDifferencesAndPerDimSums) {
  SquashedGaussianActor actor = small_actor(5);
  Rng data(6);
  const nn::Matrix x = random_matrix(3, 4, data);
  const nn::Matrix a = random_matrix(2, 4, data, -0.95, 0.95);
  nn::RowVector d(4);
  d << 1.0f, -0.5f, 0.25f, 2.0f;
  nn::Matrix per_dim;
  const nn::RowVector lp = actor.log_prob(x, a, &per_dim);
  EXPECT_TRUE(lp.isApprox(per_dim.colwise().sum(), 1e-4f));
  actor.net().zero_grad();
  actor.log_prob_backward(d);
  const nn::Vector g = actor.net().grads();
  auto f = [&] { return static_cast<double>(actor.log_prob(x, a).dot(d)); };
  float* p = actor.net().params().data();
  EXPECT_LT(fd_rel_error(p, actor.net().num_params(), f, g.data()), kFdTol);
}

TEST(SquashedActorTest, UnitBoxMapsAreInverse) {
  nn::Matrix a(2, 3);
  a << -2, 0, 2, 0.5f, 1, 1.5f;
  const std::vector<float> lo = {-2, 0.5f}, hi = {2, 1.5f};
  nn::Matrix u = a;
  actions_to_unit(lo, hi, &u);
  EXPECT_FLOAT_EQ(u(0, 0), -1);
  EXPECT_FLOAT_EQ(u(0, 2), 1);
  EXPECT_FLOAT_EQ(u(1, 1), 0);
  actions_from_unit(lo, hi, &u);
  EXPECT_TRUE(u.isApprox(a));
}

}  // namespace
}  // namespace lfd::rl
