// Element-wise activations of nn::Mlp, applied in place on a batch, and their
// backward pass expressed through the activation's OUTPUT (so the forward
// pass needs to cache only one matrix per layer).
#ifndef LFD_SDK_NN_ACTIVATION_H_
#define LFD_SDK_NN_ACTIVATION_H_

#include <Eigen/Core>

#include "nn/network_data.h"

namespace lfd::nn {

// Human-readable name ("identity", "tanh", "relu").
const char* activation_name(Activation a);

// y <- act(y), element-wise.
void activation_forward(Activation a, Eigen::Ref<Eigen::MatrixXf> y);
void activation_forward(Activation a, float* y, size_t n);

// g <- g * act'(.) where act' is written in terms of the output a = act(.):
// tanh: 1 - a^2; relu: [a > 0]; identity: 1.
void activation_backward(Activation a, const Eigen::Ref<const Eigen::MatrixXf>& out,
                         Eigen::Ref<Eigen::MatrixXf> g);

}  // namespace lfd::nn

#endif  // LFD_SDK_NN_ACTIVATION_H_
