#include "nn/losses.h"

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

// A loss's gradient against finite differences on random predictions and
// targets, without and with per-sample weights (one weight zero, whose
// sample must get no gradient); the check must also reject a wrong gradient.
template <typename Loss>
void expect_gradient_matches_fd(Loss loss, uint64_t seed) {
  Rng rng(seed);
  Matrix p = random_matrix(3, 5, rng);
  const Matrix t = random_matrix(3, 5, rng);
  Vector w(5);
  w << 0.5f, 2.0f, 0.0f, 1.0f, 3.0f;
  const Vector* no_weights = nullptr;
  for (const Vector* wp : {no_weights, static_cast<const Vector*>(&w)}) {
    Matrix g;
    loss(p, t, wp, &g);
    auto f = [&] { return static_cast<double>(loss(p, t, wp, nullptr)); };
    EXPECT_LT(fd_rel_error(p.data(), p.size(), f, g.data()), kFdTol);
    EXPECT_GT(fd_rel_error_of_wrong(p.data(), p.size(), f, g.data()), kFdTol);
    // A zero-weight sample gets no gradient.
    if (wp) {
      EXPECT_EQ(g.col(2).cwiseAbs().maxCoeff(), 0.0f);
    }
  }
}

TEST(MseLoss, ValueIsMeanOverDimsAndBatch) {
  Matrix p(2, 2), t(2, 2);
  p << 1, 2, 3, 4;
  t << 0, 0, 0, 0;
  // Samples (1,3) and (2,4): l = (1+9)/2 = 5 and (4+16)/2 = 10.
  EXPECT_FLOAT_EQ(mse_loss(p, t, nullptr, nullptr), 7.5f);
  Vector w(2);
  w << 3, 1;
  EXPECT_FLOAT_EQ(mse_loss(p, t, &w, nullptr), (3 * 5.0f + 10.0f) / 4.0f);
  Matrix g;
  mse_loss(p, t, nullptr, &g);
  EXPECT_FLOAT_EQ(g(1, 0), 2.0f * 3.0f / 2.0f / 2.0f);
}

TEST(MseLoss, GradientMatchesFiniteDifferences) {
  expect_gradient_matches_fd(mse_loss, 1);
}

TEST(MseLoss, UniformWeightsEqualNoWeights) {
  Rng rng(2);
  const Matrix p = random_matrix(2, 4, rng), t = random_matrix(2, 4, rng);
  const Vector w = Vector::Constant(4, 2.5f);
  Matrix g1, g2;
  EXPECT_NEAR(mse_loss(p, t, nullptr, &g1), mse_loss(p, t, &w, &g2), 1e-6);
  EXPECT_LT((g1 - g2).cwiseAbs().maxCoeff(), 1e-6f);
}

TEST(L2NormLoss, ValueIsMeanEuclideanDistanceNotMse) {
  Matrix p(2, 2), t(2, 2);
  p << 3, 0, 4, 1;
  t << 0, 0, 0, 0;
  // Samples (3,4) and (0,1): distances 5 and 1; the MSE would be (12.5 + 0.5) / 2.
  EXPECT_FLOAT_EQ(l2_norm_loss(p, t, nullptr, nullptr), 3.0f);
  EXPECT_FLOAT_EQ(mse_loss(p, t, nullptr, nullptr), 6.5f);
  Vector w(2);
  w << 1, 3;
  EXPECT_FLOAT_EQ(l2_norm_loss(p, t, &w, nullptr), (5.0f + 3.0f) / 4.0f);
  Matrix g;
  l2_norm_loss(p, p, nullptr, &g);  // zero distance: zero subgradient, no NaN
  EXPECT_EQ(g.cwiseAbs().maxCoeff(), 0.0f);
}

TEST(L2NormLoss, GradientMatchesFiniteDifferences) {
  expect_gradient_matches_fd(l2_norm_loss, 4);
  try {
    l2_norm_loss(Matrix::Zero(2, 3), Matrix::Zero(3, 2), nullptr, nullptr);
    FAIL() << "shape mismatch accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_DIMENSION);
  }
}

TEST(SampleScale, RejectsBadWeights) {
  auto code_of = [](const Vector& w, Eigen::Index b) {
    try {
      sample_scale(&w, b, "test");
    } catch (const Error& e) {
      return e.code();
    }
    return LFD_OK;
  };
  EXPECT_EQ(code_of(Vector::Ones(3), 4), LFD_E_DIMENSION);
  EXPECT_EQ(code_of(Vector::Zero(3), 3), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(code_of(-Vector::Ones(3), 3), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(code_of(Vector::Ones(3), 3), LFD_OK);
  try {
    mse_loss(Matrix::Zero(2, 3), Matrix::Zero(3, 2), nullptr, nullptr);
    FAIL() << "shape mismatch accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_DIMENSION);
  }
}

// POfD's discriminator loss: the value by hand, stable at large logits, and
// its gradient against finite differences.
TEST(LossesTest, BceWithLogitsByHandStableAndItsGradient) {
  Matrix z(1, 3);
  z << 0.0f, 2.0f, -1.0f;
  RowVector y(3);
  y << 1.0f, 0.0f, 1.0f;
  Matrix g;
  const double expected = (std::log(2.0) + std::log1p(std::exp(2.0)) + std::log1p(std::exp(1.0))) / 3;
  EXPECT_NEAR(bce_with_logits(z, y, nullptr, &g), expected, 1e-6);
  const float h = 1e-3f;
  for (Eigen::Index i = 0; i < 3; ++i) {
    Matrix zp = z, zm = z;
    zp(0, i) += h;
    zm(0, i) -= h;
    const double fd = (bce_with_logits(zp, y, nullptr, nullptr) -
                       bce_with_logits(zm, y, nullptr, nullptr)) / (2.0 * h);
    EXPECT_NEAR(g(0, i), fd, 1e-4) << i;
  }
  Matrix big(1, 2);
  big << 500.0f, -500.0f;
  RowVector yb(2);
  yb << 0.0f, 1.0f;
  EXPECT_NEAR(bce_with_logits(big, yb, nullptr, nullptr), 500.0, 1e-3);
  EXPECT_NEAR(softplus(-800.0), 0.0, 1e-300);
  EXPECT_THROW(bce_with_logits(Matrix(2, 3), y, nullptr, nullptr), Error);
}

}  // namespace
}  // namespace lfd::nn
