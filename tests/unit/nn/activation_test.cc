#include "nn/activation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fd_check.h"

namespace lfd::nn {
namespace {

using testing::fd_rel_error;
using testing::fd_rel_error_of_wrong;
using testing::kFdTol;

TEST(Activation, ForwardValues) {
  Eigen::MatrixXf y(1, 3);
  y << -1.0f, 0.0f, 0.5f;
  Eigen::MatrixXf t = y, r = y, i = y;
  activation_forward(Activation::kTanh, t);
  activation_forward(Activation::kRelu, r);
  activation_forward(Activation::kIdentity, i);
  EXPECT_NEAR(t(0, 2), std::tanh(0.5f), 1e-6);
  EXPECT_NEAR(t(0, 0), std::tanh(-1.0f), 1e-6);
  EXPECT_EQ(r(0, 0), 0.0f);
  EXPECT_EQ(r(0, 2), 0.5f);
  EXPECT_EQ(i, y);
  float raw[3] = {-1.0f, 0.0f, 0.5f};
  activation_forward(Activation::kTanh, raw, 3);
  EXPECT_NEAR(raw[2], t(0, 2), 1e-7);
  EXPECT_STREQ(activation_name(Activation::kRelu), "relu");
}

// Loss sum(c .* act(x)); gradient c .* act'(x) through activation_backward.
TEST(Activation, BackwardMatchesFiniteDifferences) {
  for (Activation a : {Activation::kIdentity, Activation::kTanh, Activation::kRelu}) {
    Rng rng(7);
    Eigen::MatrixXf x = testing::random_matrix(4, 5, rng, -2.0, 2.0);
    const Eigen::MatrixXf c = testing::random_matrix(4, 5, rng);
    // Keep relu inputs away from its kink.
    if (a == Activation::kRelu) x = (x.array().abs() < 0.05f).select(0.3f, x.array()).matrix();
    auto f = [&] {
      Eigen::MatrixXf y = x;
      activation_forward(a, y);
      return static_cast<double>(y.cwiseProduct(c).sum());
    };
    Eigen::MatrixXf y = x;
    activation_forward(a, y);
    Eigen::MatrixXf g = c;
    activation_backward(a, y, g);
    EXPECT_LT(fd_rel_error(x.data(), x.size(), f, g.data()), kFdTol) << activation_name(a);
    EXPECT_GT(fd_rel_error_of_wrong(x.data(), x.size(), f, g.data()), kFdTol);
  }
}

}  // namespace
}  // namespace lfd::nn
