// Tests of the value-network fit (sdk/rl/critic_fit.h).
#include "rl/critic_fit.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace lfd::rl {
namespace {

using lfd::testing::code_of;

nn::Mlp make_vf(uint32_t in, std::vector<uint32_t> hidden, uint64_t seed) {
  Rng rng(seed);
  nn::MlpSpec s;
  s.input_dim = in;
  s.hidden = std::move(hidden);
  s.output_dim = 1;
  return nn::Mlp(s, rng);
}

nn::Matrix random_obs(uint32_t rows, Eigen::Index n, Rng& rng) {
  nn::Matrix x(rows, n);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.normal());
  return x;
}

double variance(const nn::RowVector& t) {
  const double m = t.cast<double>().mean();
  return (t.cast<double>().array() - m).square().mean();
}

TEST(CriticFit, GradientMatchesFiniteDifferences) {
  nn::Mlp vf = make_vf(3, {8, 8}, 1);
  Rng rng(2);
  const nn::Matrix x = random_obs(3, 20, rng);
  nn::RowVector t(20);
  for (Eigen::Index i = 0; i < 20; ++i) t[i] = static_cast<float>(rng.normal());
  const float l2 = 0.05f;  // large enough that the penalty's share is visible
  nn::Vector g;
  critic_loss(vf, x, t, l2, &g);
  ASSERT_EQ(static_cast<size_t>(g.size()), vf.num_params());
  double max_err = 0, max_num = 0, max_err_no_l2 = 0;
  nn::Vector g0;
  critic_loss(vf, x, t, 0.0f, &g0);
  const double h = 1e-3;
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    const float save = vf.params()[i];
    vf.params()[i] = static_cast<float>(save + h);
    const double fp = critic_loss(vf, x, t, l2, nullptr);
    vf.params()[i] = static_cast<float>(save - h);
    const double fm = critic_loss(vf, x, t, l2, nullptr);
    vf.params()[i] = save;
    const double num = (fp - fm) / (2 * h);
    max_err = std::max(max_err, std::abs(num - g[i]));
    max_err_no_l2 = std::max(max_err_no_l2, std::abs(num - g0[i]));
    max_num = std::max(max_num, std::abs(num));
  }
  EXPECT_LT(max_err / max_num, 1e-2);
  // Dropping the penalty's gradient is detected (the check can fail).
  EXPECT_GT(max_err_no_l2 / max_num, 5e-2);
}

TEST(CriticFit, PenaltyCoversWeightsNotBiases) {
  nn::Mlp vf = make_vf(2, {4}, 3);
  Rng rng(4);
  const nn::Matrix x = random_obs(2, 5, rng);
  const nn::RowVector t = nn::RowVector::Zero(5);
  double mse;
  const double l = critic_loss(vf, x, t, 0.5f, nullptr, &mse);
  double w2 = 0;
  for (size_t k = 0; k < vf.num_layers(); ++k) w2 += vf.weight(k).squaredNorm();
  EXPECT_NEAR(l, mse + 0.5 * w2, 1e-5 * l);
  // Biases: changing one moves only the MSE part.
  vf.params()[static_cast<Eigen::Index>(vf.layers()[0].b)] += 1.0f;
  double mse2;
  const double l2v = critic_loss(vf, x, t, 0.5f, nullptr, &mse2);
  EXPECT_NEAR(l2v - mse2, 0.5 * w2, 1e-5 * w2);
}

TEST(CriticFit, LbfgsFitsALinearFunction) {
  // V(s) = a's + c on 256 states: 25 L-BFGS iterations (the default) get
  // the MSE well below 1 % of the targets' variance.
  nn::Mlp vf = make_vf(4, {32, 32}, 5);
  Rng rng(6);
  const nn::Matrix x = random_obs(4, 256, rng);
  const Eigen::Vector4f a(1.5f, -2.0f, 0.5f, 3.0f);
  nn::RowVector t = a.transpose() * x;
  t.array() += 2.0f;
  CriticFitOptions o;
  o.l2 = 1e-5f;
  const CriticFitStats st = fit_critic(vf, x, t, o);
  EXPECT_LT(st.loss_after, st.loss_before);
  EXPECT_LT(st.mse_after, 0.01 * variance(t)) << "variance " << variance(t);
  EXPECT_LE(st.iterations, 25);
  EXPECT_GE(st.iterations, 5);
  // It generalises (the fit is the function, not the sample).
  const nn::Matrix xt = random_obs(4, 64, rng);
  nn::RowVector tt = a.transpose() * xt;
  tt.array() += 2.0f;
  double mse_test;
  critic_loss(vf, xt, tt, 0.0f, nullptr, &mse_test);
  EXPECT_LT(mse_test, 0.05 * variance(tt));
}

TEST(CriticFit, LbfgsDecreasesTheLossOnNoisyTargetsAndIsDeterministic) {
  Rng rng(7);
  const nn::Matrix x = random_obs(3, 100, rng);
  nn::RowVector t(100);
  for (Eigen::Index i = 0; i < 100; ++i)
    t[i] = static_cast<float>(50.0 + 20.0 * std::sin(x(0, i)) + rng.normal());
  nn::Mlp a = make_vf(3, {16}, 8), b = make_vf(3, {16}, 8);
  const CriticFitStats sa = fit_critic(a, x, t, CriticFitOptions());
  const CriticFitStats sb = fit_critic(b, x, t, CriticFitOptions());
  EXPECT_LT(sa.loss_after, 0.2 * sa.loss_before);
  EXPECT_EQ(a.params(), b.params());
  EXPECT_EQ(sa.loss_after, sb.loss_after);
}

TEST(CriticFit, AdamDecreasesTheLossAndFitsALinearFunction) {
  nn::Mlp vf = make_vf(2, {32}, 9);
  Rng rng(10);
  const nn::Matrix x = random_obs(2, 128, rng);
  nn::RowVector t = 2.0f * x.row(0) - x.row(1);
  nn::Adam::Options ao;
  nn::Adam adam(vf.num_params(), ao);
  CriticFitOptions o;
  o.method = CriticMethod::kAdam;
  o.epochs = 60;
  o.minibatch = 32;
  o.lr = 3e-3f;
  o.l2 = 0.0f;
  Rng order(11);
  const CriticFitStats st = fit_critic(vf, x, t, o, &adam, &order);
  EXPECT_EQ(st.iterations, 60 * 4);
  EXPECT_EQ(adam.t(), 240u);
  EXPECT_LT(st.loss_after, 0.5 * st.loss_before);
  EXPECT_LT(st.mse_after, 0.02 * variance(t));
}

TEST(CriticFit, BufferOverloadUsesReturnsAndChecksShapes) {
  Rng rng(12);
  ActorCriticSpec spec;
  spec.obs_dim = 2;
  spec.act_space = ActionSpace::box(1, {-1.0f}, {1.0f});
  spec.hidden = {8};
  ActorCritic ac(spec, rng);
  RolloutBuffer buf;
  buf.steps = 10;
  buf.envs = 2;
  buf.obs = random_obs(2, 20, rng);
  EXPECT_EQ(code_of([&] { fit_critic(ac, buf, CriticFitOptions()); }), LFD_E_DIMENSION);
  buf.ret.assign(20, 3.0f);
  const CriticFitStats st = fit_critic(ac, buf, CriticFitOptions());
  EXPECT_LT(st.mse_after, 0.05 * 9.0);
  nn::RowVector v;
  ac.value(buf.obs, &v);
  EXPECT_NEAR(v.mean(), 3.0f, 0.3f);
}

TEST(CriticFit, RejectsBadInputAndLeavesTheNetworkOnNumericFailure) {
  nn::Mlp vf = make_vf(2, {4}, 13);
  Rng rng(14);
  const nn::Matrix x = random_obs(2, 6, rng);
  nn::RowVector t = nn::RowVector::Zero(6);
  EXPECT_EQ(code_of([&] { critic_loss(vf, x, nn::RowVector::Zero(5), 0.0f, nullptr); }),
            LFD_E_DIMENSION);
  EXPECT_EQ(code_of([&] { critic_loss(vf, random_obs(3, 6, rng), t, 0.0f, nullptr); }),
            LFD_E_DIMENSION);
  EXPECT_EQ(code_of([&] { critic_loss(vf, x, t, -1.0f, nullptr); }), LFD_E_INVALID_ARGUMENT);
  CriticFitOptions o;
  o.method = CriticMethod::kAdam;
  EXPECT_EQ(code_of([&] { fit_critic(vf, x, t, o); }), LFD_E_INVALID_ARGUMENT);  // no Adam
  o = CriticFitOptions();
  o.lbfgs_iters = 0;
  EXPECT_EQ(code_of([&] { fit_critic(vf, x, t, o); }), LFD_E_INVALID_ARGUMENT);
  const nn::Vector before = vf.params();
  t[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(code_of([&] { fit_critic(vf, x, t, CriticFitOptions()); }), LFD_E_NUMERIC);
  EXPECT_EQ(vf.params(), before);
}

}  // namespace
}  // namespace lfd::rl
