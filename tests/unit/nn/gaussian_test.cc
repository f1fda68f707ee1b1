#include "nn/gaussian.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "fd_check.h"

namespace lfd::nn {
namespace {

using testing::fd_rel_error;
using testing::fd_rel_error_of_wrong;
using testing::kFdTol;
using testing::random_matrix;

constexpr float kLog2Pi = 1.8378770664f;

GaussianParams random_params(Eigen::Index a, Eigen::Index b, Rng& rng) {
  GaussianParams p;
  p.mean = random_matrix(a, b, rng, -1, 1);
  p.log_std = random_matrix(a, b, rng, -1, 0.5);
  return p;
}

TEST(Gaussian, LogProbEntropyAndKlValues) {
  GaussianParams p;
  p.mean = Matrix::Zero(1, 1);
  p.log_std = Matrix::Zero(1, 1);
  EXPECT_NEAR(gaussian_log_prob(p, Matrix::Zero(1, 1), false)(0), -0.5f * kLog2Pi, 1e-6);
  EXPECT_NEAR(gaussian_log_prob(p, Matrix::Ones(1, 1), false)(0), -0.5f - 0.5f * kLog2Pi, 1e-6);
  EXPECT_NEAR(gaussian_entropy(p)(0), 0.5f * (1.0f + kLog2Pi), 1e-6);
  // tanh: log p(a) = log N(atanh a) - log(1 - a^2 + 1e-6).
  const float a = 0.5f, u = std::atanh(a);
  EXPECT_NEAR(gaussian_log_prob(p, Matrix::Constant(1, 1, a), true)(0),
              -0.5f * u * u - 0.5f * kLog2Pi - std::log(1 - a * a + 1e-6f), 1e-5);
  EXPECT_NEAR(gaussian_log_prob_u(p, Matrix::Constant(1, 1, u), true)(0),
              gaussian_log_prob(p, Matrix::Constant(1, 1, a), true)(0), 1e-5);
  // KL(N(0,1) || N(1, e^2)) = 1 + (1 + 1) / (2 e^2) - 1/2.
  GaussianParams q;
  q.mean = Matrix::Ones(1, 1);
  q.log_std = Matrix::Ones(1, 1);
  EXPECT_NEAR(gaussian_kl(p, q, nullptr, nullptr), 0.5f + 1.0f / std::exp(2.0f), 1e-6);
  EXPECT_NEAR(gaussian_kl(q, q, nullptr, nullptr), 0.0f, 1e-7);
}

struct NllCase {
  bool state_dependent, tanh, weighted;
  float entropy_coef;
};

class GaussianNll : public ::testing::TestWithParam<NllCase> {};

TEST_P(GaussianNll, GradientsMatchFiniteDifferences) {
  const NllCase c = GetParam();
  GaussianSpec s;
  s.act_dim = 2;
  s.state_dependent_std = c.state_dependent;
  s.tanh_squash = c.tanh;
  const Eigen::Index b = 5;
  Rng rng(21);
  Matrix out = random_matrix(s.net_output_dim(), b, rng, -1, 1);
  Vector free_log_std = random_matrix(2, 1, rng, -0.8, 0.3);
  const Matrix actions = random_matrix(2, b, rng, c.tanh ? -0.9 : -2.0, c.tanh ? 0.9 : 2.0);
  Vector w(b);
  w << 1, 0.2f, 3, 0, 1.5f;
  const Vector* wp = c.weighted ? &w : nullptr;
  Matrix g_out;
  Vector g_ls;
  const Vector* fls = c.state_dependent ? nullptr : &free_log_std;
  gaussian_nll_loss(s, out, fls, actions, wp, c.entropy_coef, &g_out, &g_ls);
  auto f = [&] {
    return static_cast<double>(
        gaussian_nll_loss(s, out, fls, actions, wp, c.entropy_coef, nullptr, nullptr));
  };
  EXPECT_LT(fd_rel_error(out.data(), out.size(), f, g_out.data()), kFdTol);
  EXPECT_GT(fd_rel_error_of_wrong(out.data(), out.size(), f, g_out.data()), kFdTol);
  if (!c.state_dependent) {
    ASSERT_EQ(g_ls.size(), 2);
    EXPECT_LT(fd_rel_error(free_log_std.data(), 2, f, g_ls.data()), kFdTol);
    EXPECT_GT(fd_rel_error_of_wrong(free_log_std.data(), 2, f, g_ls.data()), kFdTol);
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, GaussianNll,
                         ::testing::Values(NllCase{false, false, false, 0.0f},
                                           NllCase{false, false, true, 0.1f},
                                           NllCase{true, false, false, 0.0f},
                                           NllCase{true, false, true, 0.05f},
                                           NllCase{false, true, false, 0.0f},
                                           NllCase{false, true, true, 0.1f},
                                           NllCase{true, true, false, 0.0f},
                                           NllCase{true, true, true, 0.2f}));

TEST(Gaussian, NllIsMinusMeanLogProbAndStatsAddUp) {
  Rng rng(2);
  const GaussianParams p = random_params(3, 4, rng);
  const Matrix a = random_matrix(3, 4, rng, -0.9, 0.9);
  for (bool tanh : {false, true}) {
    GaussianStats st;
    const float loss = gaussian_nll(p, a, tanh, nullptr, 0.25f, nullptr, &st);
    EXPECT_NEAR(st.nll, -gaussian_log_prob(p, a, tanh).mean(), 1e-5);
    EXPECT_NEAR(st.entropy, gaussian_entropy(p).mean(), 1e-5);
    EXPECT_NEAR(loss, st.nll - 0.25f * st.entropy, 1e-5);
  }
}

TEST(Gaussian, ClampedLogStdGetsNoGradient) {
  GaussianSpec s;
  s.act_dim = 1;
  s.state_dependent_std = true;
  s.log_std_min = -5.0f;
  s.log_std_max = 1.0f;
  Matrix out(2, 3);
  out << 0.1f, 0.2f, 0.3f,  //
      3.0f, -7.0f, 0.0f;    // above max, below min, inside
  Matrix g;
  gaussian_nll_loss(s, out, nullptr, Matrix::Constant(1, 3, 0.5f), nullptr, 0.0f, &g, nullptr);
  EXPECT_EQ(g(1, 0), 0.0f);
  EXPECT_EQ(g(1, 1), 0.0f);
  EXPECT_NE(g(1, 2), 0.0f);
  GaussianParams p;
  gaussian_params(s, out, nullptr, &p);
  EXPECT_EQ(p.log_std(0, 0), 1.0f);
  EXPECT_EQ(p.log_std(0, 1), -5.0f);
  // Free log_std clamps too.
  GaussianSpec f;
  f.act_dim = 1;
  f.log_std_max = 1.0f;
  Vector ls = Vector::Constant(1, 2.0f);
  Vector gls;
  gaussian_nll_loss(f, out.topRows(1), &ls, Matrix::Zero(1, 3), nullptr, 0.0f, nullptr, &gls);
  EXPECT_EQ(gls(0), 0.0f);
}

TEST(Gaussian, LogProbBackwardMatchesFiniteDifferences) {
  Rng rng(4);
  GaussianParams p = random_params(2, 3, rng);
  RowVector up(3);
  up << 1.0f, -0.5f, 2.0f;
  for (bool tanh : {false, true}) {
    const Matrix a = random_matrix(2, 3, rng, -0.9, 0.9);
    GaussianParams g;
    gaussian_log_prob_backward(p, a, tanh, up, &g);
    auto f = [&] { return static_cast<double>(gaussian_log_prob(p, a, tanh).dot(up)); };
    EXPECT_LT(fd_rel_error(p.mean.data(), p.mean.size(), f, g.mean.data()), kFdTol);
    EXPECT_LT(fd_rel_error(p.log_std.data(), p.log_std.size(), f, g.log_std.data()), kFdTol);
    EXPECT_GT(fd_rel_error_of_wrong(p.log_std.data(), p.log_std.size(), f, g.log_std.data()),
              kFdTol);
  }
}

TEST(Gaussian, ReparameterizedSampleGradientsMatchFiniteDifferences) {
  Rng rng(11);
  GaussianParams p = random_params(3, 4, rng);
  const Matrix eps = random_matrix(3, 4, rng, -1.5, 1.5);
  const Matrix c = random_matrix(3, 4, rng, -1, 1);  // dL/da of a linear loss
  RowVector d(4);
  d << 0.5f, -1.0f, 0.25f, 2.0f;  // dL/dlogp
  for (bool tanh : {false, true}) {
    Matrix a;
    RowVector lp;
    gaussian_rsample(p, eps, tanh, &a, &lp);
    // The log-density agrees with the closed form at the sampled actions.
    const RowVector direct = gaussian_log_prob(p, a, tanh);
    for (Eigen::Index j = 0; j < 4; ++j) EXPECT_NEAR(lp[j], direct[j], 2e-3) << j;
    GaussianParams g;
    gaussian_rsample_backward(p, eps, tanh, a, c, d, &g);
    auto f = [&] {
      Matrix a2;
      RowVector lp2;
      gaussian_rsample(p, eps, tanh, &a2, &lp2);
      return static_cast<double>(a2.cwiseProduct(c).sum() + lp2.dot(d));
    };
    EXPECT_LT(fd_rel_error(p.mean.data(), p.mean.size(), f, g.mean.data()), kFdTol);
    EXPECT_LT(fd_rel_error(p.log_std.data(), p.log_std.size(), f, g.log_std.data()), kFdTol);
    EXPECT_GT(fd_rel_error_of_wrong(p.mean.data(), p.mean.size(), f, g.mean.data()), kFdTol);
  }
}

TEST(Gaussian, TanhBoundedLogStdIsSmoothAndInRange) {
  GaussianSpec s;
  s.act_dim = 2;
  s.state_dependent_std = true;
  s.tanh_log_std = true;
  s.log_std_min = -5;
  s.log_std_max = 2;
  Rng rng(2);
  Matrix out = random_matrix(4, 3, rng, -3, 3);
  out(2, 0) = 40;  // saturates at the top
  GaussianParams p;
  gaussian_params(s, out, nullptr, &p);
  EXPECT_NEAR(p.log_std(0, 0), 2.0f, 1e-5);
  EXPECT_GE(p.log_std.minCoeff(), -5.0f);
  EXPECT_LE(p.log_std.maxCoeff(), 2.0f);
  // d/dx of sum(log_std) through the tanh map.
  GaussianParams up;
  up.mean = Matrix::Zero(2, 3);
  up.log_std = Matrix::Ones(2, 3);
  Matrix g;
  gaussian_backward(s, out, nullptr, up, &g, nullptr);
  auto f = [&] {
    GaussianParams q;
    gaussian_params(s, out, nullptr, &q);
    return static_cast<double>(q.log_std.sum());
  };
  EXPECT_LT(fd_rel_error(out.data(), out.size(), f, g.data()), kFdTol);
}

TEST(Gaussian, KlGradientsMatchFiniteDifferences) {
  Rng rng(6);
  GaussianParams p = random_params(3, 4, rng), q = random_params(3, 4, rng);
  Vector w(4);
  w << 1, 0, 2, 0.5f;
  const Vector* no_weights = nullptr;
  for (const Vector* wp : {no_weights, static_cast<const Vector*>(&w)}) {
    GaussianParams gq, gp;
    gaussian_kl(p, q, wp, &gq, &gp);
    auto f = [&] { return static_cast<double>(gaussian_kl(p, q, wp, nullptr)); };
    EXPECT_LT(fd_rel_error(q.mean.data(), q.mean.size(), f, gq.mean.data()), kFdTol);
    EXPECT_LT(fd_rel_error(q.log_std.data(), q.log_std.size(), f, gq.log_std.data()), kFdTol);
    EXPECT_LT(fd_rel_error(p.mean.data(), p.mean.size(), f, gp.mean.data()), kFdTol);
    EXPECT_LT(fd_rel_error(p.log_std.data(), p.log_std.size(), f, gp.log_std.data()), kFdTol);
    EXPECT_GT(fd_rel_error_of_wrong(q.mean.data(), q.mean.size(), f, gq.mean.data()), kFdTol);
    EXPECT_GT(fd_rel_error_of_wrong(p.log_std.data(), p.log_std.size(), f, gp.log_std.data()),
              kFdTol);
  }
  const RowVector per = gaussian_kl_per_sample(p, q);
  EXPECT_NEAR(gaussian_kl(p, q, nullptr, nullptr), per.mean(), 1e-6);
  EXPECT_GT(per.minCoeff(), 0.0f);
}

TEST(Gaussian, SamplingHasTheRightMomentsAndIsDeterministic) {
  GaussianParams p;
  p.mean = Matrix::Constant(1, 20000, 0.5f);
  p.log_std = Matrix::Constant(1, 20000, std::log(0.2f));
  Rng rng(9);
  Matrix a, u;
  gaussian_sample(p, false, rng, &a, &u);
  EXPECT_NEAR(a.mean(), 0.5f, 0.01f);
  const float var = (a.array() - a.mean()).square().mean();
  EXPECT_NEAR(std::sqrt(var), 0.2f, 0.01f);
  EXPECT_EQ(a, u);
  Rng again(9);
  Matrix b, ub;
  gaussian_sample(p, true, again, &b, &ub);
  EXPECT_EQ(ub, u);
  EXPECT_LT((b - u.array().tanh().matrix()).cwiseAbs().maxCoeff(), 1e-6f);
  Matrix m;
  gaussian_mode(p, true, &m);
  EXPECT_NEAR(m(0, 0), std::tanh(0.5f), 1e-6);
}

TEST(Gaussian, RejectsBadShapes) {
  GaussianSpec s;
  s.act_dim = 2;
  GaussianParams p;
  auto code_of = [](auto&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      return e.code();
    }
    return LFD_OK;
  };
  const Vector ls = Vector::Zero(2);
  EXPECT_EQ(code_of([&] { gaussian_params(s, Matrix::Zero(3, 2), &ls, &p); }), LFD_E_DIMENSION);
  EXPECT_EQ(code_of([&] { gaussian_params(s, Matrix::Zero(2, 2), nullptr, &p); }),
            LFD_E_DIMENSION);
  gaussian_params(s, Matrix::Zero(2, 2), &ls, &p);
  EXPECT_EQ(code_of([&] { gaussian_nll(p, Matrix::Zero(2, 3), false, nullptr, 0, nullptr); }),
            LFD_E_DIMENSION);
}

}  // namespace
}  // namespace lfd::nn
