#include "nn/affine_fold.h"

#include "core/error.h"

namespace lfd::nn {

Mlp fold_affine(const Mlp& net, const Vector& in_scale, const Vector& in_shift,
                const Vector& out_scale, const Vector& out_shift) {
  if (net.empty()) fail(LFD_E_INVALID_ARGUMENT, "fold_affine: the network has no layers");
  const Eigen::Index in = net.input_dim(), out = net.output_dim();
  if (in_scale.size() != in_shift.size() || (in_scale.size() != 0 && in_scale.size() != in))
    fail(LFD_E_DIMENSION, "fold_affine: input scale/shift have %td/%td entries, network input %td",
         in_scale.size(), in_shift.size(), in);
  if (out_scale.size() != out_shift.size() || (out_scale.size() != 0 && out_scale.size() != out))
    fail(LFD_E_DIMENSION,
         "fold_affine: output scale/shift have %td/%td entries, network output %td",
         out_scale.size(), out_shift.size(), out);
  NetworkData d = net.to_data("");
  if (in_scale.size() != 0) {
    // W (s .* x + t) + b = (W diag(s)) x + (W t + b).
    LayerData& l = d.layers.front();
    for (uint32_t o = 0; o < l.out; ++o) {
      double shift = 0;
      for (uint32_t i = 0; i < l.in; ++i) {
        float& w = l.weight[static_cast<size_t>(o) * l.in + i];
        shift += static_cast<double>(w) * in_shift[i];
        w *= in_scale[i];
      }
      l.bias[o] += static_cast<float>(shift);
    }
  }
  if (out_scale.size() != 0) {
    LayerData& l = d.layers.back();
    if (l.activation != Activation::kIdentity || l.layer_norm)
      fail(LFD_E_INVALID_ARGUMENT,
           "fold_affine: an output map needs a linear last layer (no activation, no layer norm)");
    for (uint32_t o = 0; o < l.out; ++o) {
      for (uint32_t i = 0; i < l.in; ++i) l.weight[static_cast<size_t>(o) * l.in + i] *= out_scale[o];
      l.bias[o] = l.bias[o] * out_scale[o] + out_shift[o];
    }
  }
  return Mlp::from_data(d);
}

}  // namespace lfd::nn
