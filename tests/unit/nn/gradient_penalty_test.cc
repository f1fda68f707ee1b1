// Tests of the input-gradient penalty (sdk/nn/gradient_penalty.h).
#include "nn/gradient_penalty.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fd_check.h"

namespace lfd::nn {
namespace {

using testing::fd_rel_error;
using testing::fd_rel_error_of_wrong;
using testing::kFdTol;
using testing::random_matrix;

// The penalty computed directly: input gradients by backward, then phi.
double direct_penalty(Mlp& net, const Matrix& x, float coef, bool one_centred,
                      float (*outer)(float), float (*outer_grad)(float)) {
  const Matrix& o = net.forward(x);
  Matrix d(1, x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) d(0, j) = outer_grad ? outer_grad(o(0, j)) : 1.0f;
  (void)outer;
  Matrix g;
  const Vector saved = net.grads();
  net.backward(d, &g);
  net.grads() = saved;
  double p = 0;
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const double z = g.col(j).norm();
    p += one_centred ? (z - 1) * (z - 1) : z * z;
  }
  return coef * p / static_cast<double>(x.cols());
}

float softplus_grad(float o) { return 1.0f / (1.0f + std::exp(-o)); }  // f = softplus(o)

TEST(GradientPenalty, ValueAndParameterGradientMatchFiniteDifferences) {
  MlpSpec s;
  s.input_dim = 3;
  s.hidden = {8};
  s.activation = Activation::kTanh;  // smooth: no kinks for the differences
  s.output_dim = 1;
  Rng rng(4);
  Mlp net(s, rng);
  const Matrix x = random_matrix(3, 5, rng);
  for (bool centred : {true, false})
    for (auto outer : {static_cast<float (*)(float)>(nullptr), &softplus_grad}) {
      SCOPED_TRACE(centred);
      net.zero_grad();
      const double p = input_gradient_penalty(net, x, 0.3f, centred, outer);
      EXPECT_NEAR(p, direct_penalty(net, x, 0.3f, centred, nullptr, outer), 1e-6);
      const Vector g = net.grads();
      auto f = [&] { return direct_penalty(net, x, 0.3f, centred, nullptr, outer); };
      EXPECT_LT(fd_rel_error(net.params().data(), net.num_params(), f, g.data()), 2 * kFdTol);
      EXPECT_GT(fd_rel_error_of_wrong(net.params().data(), net.num_params(), f, g.data()),
                2 * kFdTol);
    }
}

TEST(GradientPenalty, KeepsTheGradientsAlreadyAccumulated) {
  MlpSpec s;
  s.input_dim = 2;
  s.hidden = {4};
  s.output_dim = 1;
  Rng rng(1);
  Mlp net(s, rng);
  const Matrix x = random_matrix(2, 3, rng);
  net.zero_grad();
  input_gradient_penalty(net, x, 1.0f, true);
  const Vector only = net.grads();
  net.grads().setConstant(0.5f);
  input_gradient_penalty(net, x, 1.0f, true);
  EXPECT_TRUE(net.grads().isApprox((only.array() + 0.5f).matrix(), 1e-5f));
}

}  // namespace
}  // namespace lfd::nn
