#include "nn/network_data.h"

#include "core/error.h"

namespace lfd {

uint64_t NetworkData::num_parameters() const {
  uint64_t n = 0;
  for (const auto& l : layers)
    n += l.weight.size() + l.bias.size() + l.ln_gain.size() + l.ln_bias.size();
  return n;
}

void NetworkData::validate(const char* what) const {
  if (layers.empty()) fail(LFD_E_FORMAT, "%s: network '%s' has no layers", what, name.c_str());
  for (size_t k = 0; k < layers.size(); ++k) {
    const LayerData& l = layers[k];
    if (l.in == 0 || l.out == 0 || l.in > (1u << 20) || l.out > (1u << 20))
      fail(LFD_E_FORMAT, "%s: network '%s' layer %zu has shape %ux%u", what, name.c_str(), k,
           l.out, l.in);
    if (k > 0 && layers[k - 1].out != l.in)
      fail(LFD_E_FORMAT, "%s: network '%s' layer %zu takes %u inputs but layer %zu gives %u",
           what, name.c_str(), k, l.in, k - 1, layers[k - 1].out);
    if (static_cast<uint8_t>(l.activation) > 2)
      fail(LFD_E_FORMAT, "%s: network '%s' layer %zu has unknown activation %u", what,
           name.c_str(), k, static_cast<unsigned>(l.activation));
    const uint64_t nw = static_cast<uint64_t>(l.in) * l.out;
    if (l.weight.size() != nw || l.bias.size() != l.out)
      fail(LFD_E_FORMAT, "%s: network '%s' layer %zu has %zu weights and %zu biases, expected %llu and %u",
           what, name.c_str(), k, l.weight.size(), l.bias.size(),
           static_cast<unsigned long long>(nw), l.out);
    const size_t nln = l.layer_norm ? l.out : 0;
    if (l.ln_gain.size() != nln || l.ln_bias.size() != nln)
      fail(LFD_E_FORMAT, "%s: network '%s' layer %zu has %zu layer-norm gains, expected %zu",
           what, name.c_str(), k, l.ln_gain.size(), nln);
    if (!all_finite(l.weight.data(), l.weight.size()) || !all_finite(l.bias.data(), l.bias.size()) ||
        !all_finite(l.ln_gain.data(), l.ln_gain.size()) ||
        !all_finite(l.ln_bias.data(), l.ln_bias.size()))
      fail(LFD_E_FORMAT, "%s: network '%s' layer %zu has a non-finite parameter", what,
           name.c_str(), k);
  }
}

}  // namespace lfd
