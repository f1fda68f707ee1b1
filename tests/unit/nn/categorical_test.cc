#include "nn/categorical.h"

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

TEST(Categorical, SoftmaxIsStableAndNormalised) {
  Matrix z(3, 2);
  z << 1000, -1000, 1001, -1001, 999, -999;
  Matrix p, lp;
  softmax(z, &p);
  log_softmax(z, &lp);
  EXPECT_TRUE(p.allFinite());
  EXPECT_TRUE(lp.allFinite());
  EXPECT_NEAR(p.col(0).sum(), 1.0f, 1e-6);
  EXPECT_NEAR(p(1, 0), std::exp(1.0) / (std::exp(0.0) + std::exp(1.0) + std::exp(-1.0)), 1e-6);
  EXPECT_NEAR(lp(1, 1), std::log(p(1, 1)), 1e-4);
}

TEST(Categorical, EntropyOfUniformIsLogN) {
  const Matrix z = Matrix::Zero(4, 3);
  const RowVector h = categorical_entropy(z);
  for (Eigen::Index j = 0; j < 3; ++j) EXPECT_NEAR(h(j), std::log(4.0f), 1e-6);
}

TEST(Categorical, XentGradientMatchesFiniteDifferences) {
  Rng rng(5);
  Matrix z = random_matrix(4, 6, rng, -2, 2);
  const std::vector<int32_t> labels = {0, 3, 1, 1, 2, 3};
  Vector w(6);
  w << 1, 0.5f, 2, 0, 1, 3;
  const Vector* no_weights = nullptr;
  for (const Vector* wp : {no_weights, static_cast<const Vector*>(&w)}) {
    for (float coef : {0.0f, 0.3f}) {
      Matrix g;
      categorical_xent(z, labels, wp, coef, &g);
      auto f = [&] { return static_cast<double>(categorical_xent(z, labels, wp, coef, nullptr)); };
      EXPECT_LT(fd_rel_error(z.data(), z.size(), f, g.data()), kFdTol) << coef;
      EXPECT_GT(fd_rel_error_of_wrong(z.data(), z.size(), f, g.data()), kFdTol);
    }
  }
}

TEST(Categorical, XentValueAndStats) {
  Matrix z(2, 1);
  z << 0, 0;
  CategoricalStats st;
  const float loss = categorical_xent(z, {1}, nullptr, 0.5f, nullptr, &st);
  EXPECT_NEAR(st.xent, std::log(2.0f), 1e-6);
  EXPECT_NEAR(st.entropy, std::log(2.0f), 1e-6);
  EXPECT_NEAR(loss, 0.5f * std::log(2.0f), 1e-6);
}

TEST(Categorical, LogProbAndItsBackward) {
  Rng rng(6);
  Matrix z = random_matrix(3, 4, rng, -2, 2);
  const std::vector<int32_t> a = {2, 0, 1, 2};
  Matrix lp;
  log_softmax(z, &lp);
  const RowVector l = categorical_log_prob(z, a);
  EXPECT_NEAR(l(0), lp(2, 0), 1e-6);
  RowVector up(4);
  up << 0.5f, -1.0f, 2.0f, 0.25f;
  Matrix g;
  categorical_log_prob_backward(z, a, up, &g);
  auto f = [&] { return static_cast<double>(categorical_log_prob(z, a).dot(up)); };
  EXPECT_LT(fd_rel_error(z.data(), z.size(), f, g.data()), kFdTol);
  EXPECT_GT(fd_rel_error_of_wrong(z.data(), z.size(), f, g.data()), kFdTol);
}

TEST(Categorical, KlGradientsMatchFiniteDifferences) {
  Rng rng(8);
  Matrix zp = random_matrix(5, 3, rng, -2, 2), zq = random_matrix(5, 3, rng, -2, 2);
  Vector w(3);
  w << 1, 2, 0.5f;
  EXPECT_NEAR(categorical_kl(zp, zp, nullptr, nullptr), 0.0f, 1e-6);
  EXPECT_GT(categorical_kl(zp, zq, nullptr, nullptr), 0.0f);
  const Vector* no_weights = nullptr;
  for (const Vector* wp : {no_weights, static_cast<const Vector*>(&w)}) {
    Matrix gq, gp;
    categorical_kl(zp, zq, wp, &gq, &gp);
    auto f = [&] { return static_cast<double>(categorical_kl(zp, zq, wp, nullptr)); };
    EXPECT_LT(fd_rel_error(zq.data(), zq.size(), f, gq.data()), kFdTol);
    EXPECT_GT(fd_rel_error_of_wrong(zq.data(), zq.size(), f, gq.data()), kFdTol);
    EXPECT_LT(fd_rel_error(zp.data(), zp.size(), f, gp.data()), kFdTol);
    EXPECT_GT(fd_rel_error_of_wrong(zp.data(), zp.size(), f, gp.data()), kFdTol);
  }
}

TEST(Categorical, SampleFollowsTheProbabilitiesAndModeIsArgmax) {
  Matrix z(3, 4000);
  for (Eigen::Index j = 0; j < z.cols(); ++j)
    z.col(j) << std::log(0.2f), std::log(0.5f), std::log(0.3f);
  Rng rng(3);
  std::vector<int32_t> a;
  categorical_sample(z, rng, &a);
  int counts[3] = {0, 0, 0};
  for (int32_t k : a) ++counts[k];
  EXPECT_NEAR(counts[0] / 4000.0, 0.2, 0.03);
  EXPECT_NEAR(counts[1] / 4000.0, 0.5, 0.03);
  std::vector<int32_t> m;
  categorical_mode(z.leftCols(2), &m);
  EXPECT_EQ(m, (std::vector<int32_t>{1, 1}));
  Rng again(3);
  std::vector<int32_t> b;
  categorical_sample(z, again, &b);
  EXPECT_EQ(a, b);
}

TEST(Categorical, RejectsBadLabels) {
  const Matrix z = Matrix::Zero(3, 2);
  auto code_of = [&](const std::vector<int32_t>& l) {
    try {
      categorical_xent(z, l, nullptr, 0.0f, nullptr);
    } catch (const Error& e) {
      return e.code();
    }
    return LFD_OK;
  };
  EXPECT_EQ(code_of({0}), LFD_E_DIMENSION);
  EXPECT_EQ(code_of({0, 3}), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(code_of({0, -1}), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(code_of({0, 2}), LFD_OK);
}

}  // namespace
}  // namespace lfd::nn
