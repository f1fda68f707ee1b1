#include "nn/gradient_penalty.h"

#include <cmath>

#include "core/error.h"

namespace lfd::nn {

double input_gradient_penalty(Mlp& net, const Matrix& x, float coef, bool one_centred,
                              float (*outer_grad)(float), float h) {
  if (net.output_dim() != 1)
    fail(LFD_E_DIMENSION, "input_gradient_penalty: the network has %u outputs, expected 1",
         net.output_dim());
  const Eigen::Index m = x.cols();
  if (m == 0) return 0.0;
  // The input gradients, without disturbing the gradients accumulated so far.
  const Vector saved = net.grads();
  const Matrix& o = net.forward(x);
  Matrix dout(1, m);
  for (Eigen::Index j = 0; j < m; ++j) dout(0, j) = outer_grad ? outer_grad(o(0, j)) : 1.0f;
  Matrix g;
  net.backward(dout, &g);
  net.grads() = saved;
  // Directions, penalty and its derivative in ||g||.
  Matrix xs(x.rows(), 2 * m);
  RowVector scale(m);
  double value = 0;
  for (Eigen::Index j = 0; j < m; ++j) {
    const float z = g.col(j).norm();
    value += one_centred ? (z - 1.0f) * (z - 1.0f) : z * z;
    const float dphi = one_centred ? 2.0f * (z - 1.0f) : 2.0f * z;
    const Vector u = z > 0.0f ? Vector(g.col(j) / z) : Vector(Vector::Zero(x.rows()));
    xs.col(j) = x.col(j) + h * u;
    xs.col(m + j) = x.col(j) - h * u;
    scale[j] = coef * dphi / (static_cast<float>(m) * 2.0f * h);
  }
  const Matrix& o2 = net.forward(xs);
  Matrix d2(1, 2 * m);
  for (Eigen::Index j = 0; j < m; ++j) {
    d2(0, j) = scale[j] * (outer_grad ? outer_grad(o2(0, j)) : 1.0f);
    d2(0, m + j) = -scale[j] * (outer_grad ? outer_grad(o2(0, m + j)) : 1.0f);
  }
  net.backward(d2);
  return coef * value / static_cast<double>(m);
}

}  // namespace lfd::nn
