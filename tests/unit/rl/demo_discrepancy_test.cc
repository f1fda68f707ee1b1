// The demonstration discrepancy of soft expert guidance (rl/demo_discrepancy.h):
// the MMD^2 estimator by hand and its unbiasedness, and both gradients
// against finite differences.
#include "rl/demo_discrepancy.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "nn/mlp.h"

namespace lfd::rl {
namespace {

TEST(DemoDiscrepancy, Mmd2EqualsAHandComputation) {
  Eigen::MatrixXd X(1, 2), Y(1, 2);
  X << 0, 1;
  Y << 0, 2;
  // k(0,1) = e^-0.5, k(0,2) = e^-2, k(1,2) = e^-0.5, k(0,0) = 1, sigma = 1.
  const double xx = std::exp(-0.5), yy = std::exp(-2.0);
  const double xy = 0.5 * (1 + std::exp(-2.0) + 2 * std::exp(-0.5));
  EXPECT_NEAR(mmd2_unbiased(X, Y, 1.0), xx + yy - xy, 1e-12);
  // Bandwidth 2: distances scaled by 1/4.
  const double xx2 = std::exp(-0.125), yy2 = std::exp(-0.5);
  const double xy2 = 0.5 * (1 + std::exp(-0.5) + 2 * std::exp(-0.125));
  EXPECT_NEAR(mmd2_unbiased(X, Y, 2.0), xx2 + yy2 - xy2, 1e-12);
  EXPECT_THROW(mmd2_unbiased(X.leftCols(1), Y, 1.0), Error);
  EXPECT_THROW(mmd2_unbiased(X, Y, 0.0), Error);
}

TEST(DemoDiscrepancy, Mmd2IsUnbiasedAndSeesADifference) {
  Rng rng(3);
  const int draws = 4000, n = 5;
  double sum = 0, sum2 = 0, shifted = 0;
  for (int t = 0; t < draws; ++t) {
    Eigen::MatrixXd X(2, n), Y(2, n);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < n; ++j) {
        X(i, j) = rng.normal();
        Y(i, j) = rng.normal();
      }
    const double v = mmd2_unbiased(X, Y, 1.0);
    sum += v;
    sum2 += v * v;
    Y.row(0).array() += 1.5;
    shifted += mmd2_unbiased(X, Y, 1.0);
  }
  const double mean = sum / draws;
  const double se = std::sqrt((sum2 / draws - mean * mean) / draws);
  EXPECT_LT(std::fabs(mean), 4 * se) << mean << " +- " << se;
  EXPECT_GT(shifted / draws, 0.1);
}

TEST(DemoDiscrepancy, Mmd2GradientMatchesFiniteDifferences) {
  Rng rng(4);
  Eigen::MatrixXd X(3, 6), Y(3, 7);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 6; ++j) X(i, j) = rng.normal();
    for (int j = 0; j < 7; ++j) Y(i, j) = rng.normal() + 0.3;
  }
  Eigen::MatrixXd g;
  mmd2_unbiased(X, Y, 1.3, &g);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 6; ++j) {
      Eigen::MatrixXd a = X, b = X;
      a(i, j) += h;
      b(i, j) -= h;
      const double fd = (mmd2_unbiased(a, Y, 1.3) - mmd2_unbiased(b, Y, 1.3)) / (2 * h);
      EXPECT_NEAR(g(i, j), fd, 1e-7) << i << "," << j;
    }
}

// b = dD/dtheta through the policy network, both discrepancies.
TEST(DemoDiscrepancy, PolicyGradientMatchesFiniteDifferences) {
  Rng rng(6);
  const int od = 3, ad = 2, n = 20;
  nn::MlpSpec spec;
  spec.input_dim = od;
  spec.hidden = {8};
  spec.output_dim = ad;
  nn::Mlp net(spec, rng);
  nn::Vector log_std = nn::Vector::Constant(ad, -0.5f);
  PolicyRef p;
  p.net = &net;
  p.log_std = &log_std;
  p.head.gaussian.act_dim = ad;
  nn::Matrix obs(od, n), act(ad, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < od; ++i) obs(i, j) = static_cast<float>(rng.normal());
    for (int i = 0; i < ad; ++i) act(i, j) = static_cast<float>(0.5 * rng.normal());
  }
  for (DiscrepancyKind kind : {DiscrepancyKind::kL2, DiscrepancyKind::kMmd}) {
    DiscrepancyOptions o;
    o.kind = kind;
    o.bandwidth = 0.7;
    DemoDiscrepancy d(o, obs, act);
    nn::Vector g;
    const double v0 = d.evaluate(p, &g);
    if (kind == DiscrepancyKind::kL2) {
      EXPECT_GT(v0, 0.0);
    }
    EXPECT_TRUE(std::isfinite(v0));
    ASSERT_EQ(static_cast<size_t>(g.size()), policy_num_params(p));
    EXPECT_EQ(g.tail(ad).norm(), 0.0f);  // D does not depend on the log-std
    const nn::Vector theta0 = policy_get_params(p);
    nn::Vector dir(theta0.size());
    for (Eigen::Index i = 0; i < dir.size(); ++i) dir[i] = static_cast<float>(rng.normal());
    const float h = 1e-3f;
    policy_set_params(p, theta0 + h * dir);
    const double up = d.evaluate(p);
    policy_set_params(p, theta0 - h * dir);
    const double dn = d.evaluate(p);
    policy_set_params(p, theta0);
    const double fd = (up - dn) / (2.0 * h), an = static_cast<double>(g.dot(dir));
    EXPECT_NEAR(fd, an, 2e-2 * std::fabs(an) + 1e-4) << (kind == DiscrepancyKind::kL2 ? "l2" : "mmd");
  }
  // The median heuristic: the median distance between the demonstrated
  // (s, a) pairs.
  {
    nn::Matrix s3(1, 3), a3(1, 3);
    s3 << 0, 0, 0;
    a3 << 0, 1, 3;  // distances 1, 2, 3: median 2
    DiscrepancyOptions m;
    m.bandwidth = 0;
    EXPECT_DOUBLE_EQ(DemoDiscrepancy(m, s3, a3).bandwidth(), 2.0);
  }
  // Subsampling draws a subset of the given size.
  DiscrepancyOptions o;
  o.samples = 7;
  DemoDiscrepancy sub(o, obs, act);
  Rng r(1);
  sub.resample(r);
  EXPECT_GT(sub.evaluate(p), -1.0);
  EXPECT_THROW(DemoDiscrepancy(o, obs.leftCols(1), act.leftCols(1)), Error);
  EXPECT_THROW(parse_discrepancy("kl"), Error);
}

}  // namespace
}  // namespace lfd::rl
