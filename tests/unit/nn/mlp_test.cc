#include "nn/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "fd_check.h"
#include "nn/adam.h"
#include "nn/losses.h"

namespace lfd::nn {
namespace {

using testing::fd_rel_error;
using testing::fd_rel_error_of_wrong;
using testing::kFdTol;
using testing::random_matrix;

MlpSpec small_spec(Activation act, bool ln, Activation out_act = Activation::kIdentity) {
  MlpSpec s;
  s.input_dim = 3;
  s.hidden = {5, 4};
  s.output_dim = 2;
  s.activation = act;
  s.output_activation = out_act;
  s.layer_norm = ln;
  return s;
}

// Make biases and layer-norm parameters non-trivial so their gradients matter.
void jitter(Mlp& m, Rng& rng) {
  auto p = m.params();
  for (Eigen::Index i = 0; i < p.size(); ++i) p(i) += static_cast<float>(rng.uniform(-0.3, 0.3));
}

// Independent double-precision forward pass from the layer views; also
// reports the smallest |pre-activation| (distance to a relu kink).
Eigen::MatrixXd reference_forward(const Mlp& m, const Matrix& x, double* min_pre) {
  Eigen::MatrixXd a = x.cast<double>();
  *min_pre = 1e30;
  const Vector p = m.params();
  for (size_t k = 0; k < m.num_layers(); ++k) {
    const Mlp::Layer& l = m.layers()[k];
    Eigen::MatrixXd z = m.weight(k).cast<double>() * a;
    z.colwise() += m.bias(k).cast<double>();
    if (l.layer_norm) {
      for (Eigen::Index j = 0; j < z.cols(); ++j) {
        const double mu = z.col(j).mean();
        const double var = (z.col(j).array() - mu).square().mean();
        z.col(j) = ((z.col(j).array() - mu) / std::sqrt(var + 1e-5)).matrix();
        z.col(j) = z.col(j).cwiseProduct(p.segment(l.gain, l.out).cast<double>()) +
                   p.segment(l.beta, l.out).cast<double>();
      }
    }
    *min_pre = std::min(*min_pre, z.cwiseAbs().minCoeff());
    if (l.activation == Activation::kTanh) z = z.array().tanh().matrix();
    if (l.activation == Activation::kRelu) z = z.cwiseMax(0.0);
    a = z;
  }
  return a;
}

struct GradCase {
  Activation act;
  bool ln;
  Activation out_act;
};

class MlpGrad : public ::testing::TestWithParam<GradCase> {};

// Loss sum(c .* mlp(x)): dL/dout = c.
TEST_P(MlpGrad, ParamAndInputGradientsMatchFiniteDifferences) {
  const GradCase gc = GetParam();
  // Central differences need a point where relu is smooth within the stencil:
  // take the first seed whose pre-activations all stay 0.01 away from 0.
  Mlp m;
  Matrix x, c;
  for (uint64_t seed = 11;; ++seed) {
    Rng rng(seed);
    m = Mlp(small_spec(gc.act, gc.ln, gc.out_act), rng);
    jitter(m, rng);
    x = random_matrix(3, 4, rng, -1.5, 1.5);
    c = random_matrix(2, 4, rng);
    double min_pre = 0;
    const Eigen::MatrixXd ref = reference_forward(m, x, &min_pre);
    ASSERT_LT((ref - m.forward(x).cast<double>()).cwiseAbs().maxCoeff(), 1e-5);
    if (min_pre > 0.01) break;
  }
  auto f = [&] { return static_cast<double>(m.forward(x).cwiseProduct(c).sum()); };
  m.zero_grad();
  m.forward(x);
  Matrix gx;
  m.backward(c, &gx);
  const Vector g = m.grads();
  Vector p = m.params();
  auto fp = [&] {
    m.params() = p;
    return f();
  };
  EXPECT_LT(fd_rel_error(p.data(), p.size(), fp, g.data()), kFdTol);
  EXPECT_GT(fd_rel_error_of_wrong(p.data(), p.size(), fp, g.data()), kFdTol);
  m.params() = p;
  EXPECT_LT(fd_rel_error(x.data(), x.size(), f, gx.data()), kFdTol);
  EXPECT_GT(fd_rel_error_of_wrong(x.data(), x.size(), f, gx.data()), kFdTol);
}

INSTANTIATE_TEST_SUITE_P(
    AllLayers, MlpGrad,
    ::testing::Values(GradCase{Activation::kTanh, false, Activation::kIdentity},
                      GradCase{Activation::kRelu, false, Activation::kIdentity},
                      GradCase{Activation::kIdentity, false, Activation::kIdentity},
                      GradCase{Activation::kTanh, true, Activation::kIdentity},
                      GradCase{Activation::kRelu, true, Activation::kTanh},
                      GradCase{Activation::kIdentity, true, Activation::kRelu},
                      GradCase{Activation::kTanh, false, Activation::kTanh}));

TEST(Mlp, BackwardAccumulates) {
  Rng rng(3);
  Mlp m(small_spec(Activation::kTanh, true), rng);
  const Matrix x = random_matrix(3, 6, rng);
  const Matrix c = random_matrix(2, 6, rng);
  m.zero_grad();
  m.forward(x);
  m.backward(c);
  const Vector once = m.grads();
  m.forward(x);
  m.backward(c);
  EXPECT_LT((m.grads() - 2.0f * once).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_GT(once.cwiseAbs().maxCoeff(), 0.0f);
  m.zero_grad();
  EXPECT_EQ(m.grads().cwiseAbs().maxCoeff(), 0.0f);
}

TEST(Mlp, ChangingBatchSizeKeepsResultsRight) {
  Rng rng(5);
  Mlp m(small_spec(Activation::kRelu, false), rng);
  const Matrix x = random_matrix(3, 7, rng);
  const Matrix full = m.forward(x);
  const Matrix part = m.forward(x.leftCols(2));
  EXPECT_LT((part - full.leftCols(2)).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_LT((m.forward(x) - full).cwiseAbs().maxCoeff(), 1e-6f);
}

TEST(Mlp, ShapesAndParameterCount) {
  Rng rng(1);
  Mlp m(small_spec(Activation::kTanh, true), rng);
  EXPECT_EQ(m.input_dim(), 3u);
  EXPECT_EQ(m.output_dim(), 2u);
  // 3->5 (+LN), 5->4 (+LN), 4->2.
  EXPECT_EQ(m.num_params(), size_t{15 + 5 + 10 + 20 + 4 + 8 + 8 + 2});
  EXPECT_EQ(m.to_data("pi").num_parameters(), m.num_params());
  EXPECT_EQ(m.grads().size(), m.params().size());
}

TEST(Mlp, InitIsOrthogonalAndScaled) {
  Rng rng(2);
  MlpSpec s;
  s.input_dim = 8;
  s.hidden = {16};
  s.output_dim = 4;
  s.activation = Activation::kRelu;
  s.output_init_scale = 0.01f;
  Mlp m(s, rng);
  const Matrix w0 = m.weight(0);  // 16 x 8: orthonormal columns times sqrt(2)
  EXPECT_LT((w0.transpose() * w0 - 2.0f * Matrix::Identity(8, 8)).cwiseAbs().maxCoeff(), 1e-4f);
  const Matrix w1 = m.weight(1);  // 4 x 16: orthonormal rows times 0.01
  EXPECT_LT((w1 * w1.transpose() - 1e-4f * Matrix::Identity(4, 4)).cwiseAbs().maxCoeff(), 1e-7f);
  EXPECT_EQ(m.bias(0).cwiseAbs().maxCoeff(), 0.0f);
}

// PyTorch's nn.Linear default: W and b uniform in +-1/sqrt(fan_in); the
// output scale multiplies only the last W.
TEST(Mlp, FanInUniformInitStaysInItsBoundsAndFillsThem) {
  Rng rng(3);
  MlpSpec s;
  s.input_dim = 64;
  s.hidden = {256};
  s.output_dim = 4;
  s.init = MlpInit::kFanInUniform;
  s.output_init_scale = 0.5f;
  Mlp m(s, rng);
  const float b0 = 1.0f / 8.0f, b1 = 1.0f / 16.0f;
  const Matrix w0 = m.weight(0);
  EXPECT_LE(w0.cwiseAbs().maxCoeff(), b0);
  EXPECT_GT(w0.cwiseAbs().maxCoeff(), 0.95f * b0);
  // Uniform on [-b, b]: mean 0, variance b^2 / 3.
  EXPECT_NEAR(w0.mean(), 0.0f, 0.01f * b0);
  EXPECT_NEAR(w0.array().square().mean(), b0 * b0 / 3.0f, 0.05f * b0 * b0);
  EXPECT_LE(m.bias(0).cwiseAbs().maxCoeff(), b0);
  EXPECT_GT(m.bias(0).cwiseAbs().maxCoeff(), 0.5f * b0);
  EXPECT_LE(m.weight(1).cwiseAbs().maxCoeff(), 0.5f * b1);
  EXPECT_GT(m.weight(1).cwiseAbs().maxCoeff(), 0.4f * b1);
  EXPECT_LE(m.bias(1).cwiseAbs().maxCoeff(), b1);  // the bias is not scaled
}

TEST(Mlp, SameSeedGivesBitIdenticalParams) {
  Rng a(42), b(42), c(43);
  const Mlp ma(small_spec(Activation::kTanh, true), a);
  const Mlp mb(small_spec(Activation::kTanh, true), b);
  const Mlp mc(small_spec(Activation::kTanh, true), c);
  ASSERT_EQ(ma.num_params(), mb.num_params());
  EXPECT_EQ(std::memcmp(ma.params().data(), mb.params().data(), ma.num_params() * sizeof(float)),
            0);
  EXPECT_NE(ma.params(), mc.params());
}

TEST(Mlp, DataRoundTripIsExact) {
  Rng rng(9);
  Mlp m(small_spec(Activation::kRelu, true, Activation::kTanh), rng);
  jitter(m, rng);
  const NetworkData d = m.to_data("pi");
  EXPECT_EQ(d.name, "pi");
  ASSERT_EQ(d.layers.size(), 3u);
  EXPECT_TRUE(d.layers[0].layer_norm);
  EXPECT_FALSE(d.layers[2].layer_norm);
  EXPECT_EQ(d.layers[2].activation, Activation::kTanh);
  const Mlp back = Mlp::from_data(d);
  EXPECT_EQ(back.params(), m.params());
  const NetworkData d2 = back.to_data("pi");
  for (size_t k = 0; k < d.layers.size(); ++k) {
    EXPECT_EQ(d2.layers[k].weight, d.layers[k].weight);
    EXPECT_EQ(d2.layers[k].bias, d.layers[k].bias);
    EXPECT_EQ(d2.layers[k].ln_gain, d.layers[k].ln_gain);
    EXPECT_EQ(d2.layers[k].ln_bias, d.layers[k].ln_bias);
  }
}

TEST(Mlp, FromDataReadsRowMajorWeights) {
  NetworkData d;
  LayerData l;
  l.in = 2;
  l.out = 2;
  l.activation = Activation::kIdentity;
  l.weight = {1, 2, 3, 4};  // rows (1 2) and (3 4)
  l.bias = {0.5f, -0.5f};
  d.layers.push_back(l);
  Mlp m = Mlp::from_data(d);
  Matrix x(2, 1);
  x << 1, 10;
  const Matrix y = m.forward(x);
  EXPECT_FLOAT_EQ(y(0, 0), 21.5f);
  EXPECT_FLOAT_EQ(y(1, 0), 42.5f);
  d.layers[0].bias.pop_back();
  try {
    Mlp::from_data(d);
    FAIL() << "bad data accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_FORMAT);
  }
}

TEST(Mlp, InferMatchesForwardAndInferBatch) {
  for (bool ln : {false, true}) {
    Rng rng(4);
    Mlp m(small_spec(Activation::kTanh, ln, Activation::kTanh), rng);
    jitter(m, rng);
    const Matrix x = random_matrix(3, 5, rng);
    const Matrix y = m.forward(x);
    Matrix yb;
    m.infer_batch(x, yb);
    std::vector<float> scratch(m.scratch_size());
    Vector yi(2);
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      const Vector xj = x.col(j);
      m.infer(xj.data(), yi.data(), scratch.data());
      EXPECT_LT((yi - y.col(j)).cwiseAbs().maxCoeff(), 1e-5f) << "ln " << ln;
      EXPECT_LT((yi - yb.col(j)).cwiseAbs().maxCoeff(), 1e-5f) << "ln " << ln;
    }
  }
}

TEST(Mlp, InferWorksForASingleLayer) {
  Rng rng(4);
  MlpSpec s;
  s.input_dim = 3;
  s.output_dim = 2;
  Mlp m(s, rng);
  const Matrix x = random_matrix(3, 1, rng);
  std::vector<float> scratch(m.scratch_size());
  Vector y(2);
  m.infer(x.data(), y.data(), scratch.data());
  EXPECT_LT((y - m.forward(x).col(0)).cwiseAbs().maxCoeff(), 1e-6f);
}

TEST(Mlp, RejectsMisuse) {
  Rng rng(1);
  Mlp m(small_spec(Activation::kTanh, false), rng);
  auto code_of = [](auto&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      return e.code();
    }
    return LFD_OK;
  };
  EXPECT_EQ(code_of([&] { m.backward(Matrix::Zero(2, 4)); }), LFD_E_STATE);
  EXPECT_EQ(code_of([&] { m.forward(Matrix::Zero(4, 2)); }), LFD_E_DIMENSION);
  m.forward(Matrix::Zero(3, 4));
  EXPECT_EQ(code_of([&] { m.backward(Matrix::Zero(2, 3)); }), LFD_E_DIMENSION);
  Matrix y;
  EXPECT_EQ(code_of([&] { m.infer_batch(Matrix::Zero(2, 2), y); }), LFD_E_DIMENSION);
  MlpSpec bad = small_spec(Activation::kTanh, false);
  bad.hidden = {4, 0};
  EXPECT_EQ(code_of([&] { Mlp(bad, rng); }), LFD_E_INVALID_ARGUMENT);
}

// Fits y = sin(2 x0) * cos(x1) with Adam; returns the final parameters.
Vector fit_regression(uint64_t seed, float* first_loss, float* last_loss) {
  Rng rng(seed);
  MlpSpec s;
  s.input_dim = 2;
  s.hidden = {16, 16};
  s.output_dim = 1;
  Mlp m(s, rng);
  const Matrix x = random_matrix(2, 64, rng, -1.5, 1.5);
  Matrix y(1, 64);
  for (Eigen::Index j = 0; j < x.cols(); ++j) y(0, j) = std::sin(2 * x(0, j)) * std::cos(x(1, j));
  Adam::Options o;
  o.lr = 1e-2f;
  Adam adam(m.num_params(), o);
  Matrix grad;
  for (int it = 0; it < 600; ++it) {
    m.zero_grad();
    const float loss = mse_loss(m.forward(x), y, nullptr, &grad);
    if (it == 0) *first_loss = loss;
    *last_loss = loss;
    m.backward(grad);
    adam.step(m.params(), m.grads());
  }
  return m.params();
}

TEST(Mlp, AdamFitsASmallRegressionDeterministically) {
  float first = 0, last = 0, first2 = 0, last2 = 0;
  const Vector a = fit_regression(123, &first, &last);
  EXPECT_LT(last, first / 100.0f) << "first " << first << " last " << last;
  const Vector b = fit_regression(123, &first2, &last2);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
  EXPECT_EQ(last, last2);
}

}  // namespace
}  // namespace lfd::nn
