#include "nn/activation.h"

namespace lfd::nn {

const char* activation_name(Activation a) {
  switch (a) {
    case Activation::kIdentity: return "identity";
    case Activation::kTanh: return "tanh";
    case Activation::kRelu: return "relu";
  }
  return "unknown";
}

void activation_forward(Activation a, Eigen::Ref<Eigen::MatrixXf> y) {
  switch (a) {
    case Activation::kIdentity: break;
    case Activation::kTanh: y.array() = y.array().tanh(); break;
    case Activation::kRelu: y.array() = y.array().max(0.0f); break;
  }
}

void activation_forward(Activation a, float* y, size_t n) {
  Eigen::Map<Eigen::ArrayXf> v(y, static_cast<Eigen::Index>(n));
  switch (a) {
    case Activation::kIdentity: break;
    case Activation::kTanh: v = v.tanh(); break;
    case Activation::kRelu: v = v.max(0.0f); break;
  }
}

void activation_backward(Activation a, const Eigen::Ref<const Eigen::MatrixXf>& out,
                         Eigen::Ref<Eigen::MatrixXf> g) {
  switch (a) {
    case Activation::kIdentity: break;
    case Activation::kTanh: g.array() *= 1.0f - out.array().square(); break;
    case Activation::kRelu: g.array() = (out.array() > 0.0f).select(g.array(), 0.0f); break;
  }
}

}  // namespace lfd::nn
