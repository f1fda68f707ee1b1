// Gradient penalties on a network's input gradient (WGAN-GP style), as the
// discriminators and value networks of DemoDICE use them:
//   P = coef * mean_j phi(||d f(x_j) / dx||),  phi(z) = (z - 1)^2 (one-centred) or z^2,
// for a network with one output o and f = outer(o) (identity by default).
#ifndef LFD_SDK_NN_GRADIENT_PENALTY_H_
#define LFD_SDK_NN_GRADIENT_PENALTY_H_

#include "nn/mlp.h"
#include "nn/tensor.h"

namespace lfd::nn {

// Returns P at the columns of x and ACCUMULATES dP/dtheta into net.grads()
// (the gradients already there are kept). The parameter gradient of
// ||df/dx|| is that of the directional derivative of f along u = g / ||g||
// (g the input gradient, held fixed), taken by central differences of f at
// x +- h u: exact up to float rounding for piecewise-linear (ReLU) networks
// whose kinks are not crossed, O(h^2) otherwise. outer_grad(o) is df/do
// (null: f = o). Leaves no pending forward for the caller's backward.
double input_gradient_penalty(Mlp& net, const Matrix& x, float coef, bool one_centred,
                              float (*outer_grad)(float) = nullptr, float h = 1e-3f);

}  // namespace lfd::nn

#endif  // LFD_SDK_NN_GRADIENT_PENALTY_H_
