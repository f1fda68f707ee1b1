// A network as plain data: what snapshots and checkpoints store, and what
// nn::Mlp is built from. One layer computes
//   y = act(LN(W x + b))   (LN only when layer_norm; gain/bias per output)
// with W stored row-major: weight[o * in + i].
#ifndef LFD_SDK_NN_NETWORK_DATA_H_
#define LFD_SDK_NN_NETWORK_DATA_H_

#include <cstdint>
#include <string>
#include <vector>

namespace lfd {

enum class Activation : uint8_t { kIdentity = 0, kTanh = 1, kRelu = 2 };

struct LayerData {
  uint32_t in = 0, out = 0;
  Activation activation = Activation::kIdentity;
  bool layer_norm = false;
  std::vector<float> weight;   // out * in, row-major
  std::vector<float> bias;     // out
  std::vector<float> ln_gain;  // out (layer_norm only)
  std::vector<float> ln_bias;  // out (layer_norm only)
};

struct NetworkData {
  std::string name;            // "pi", "value", "model", ...
  std::vector<LayerData> layers;
  uint32_t input_dim() const { return layers.empty() ? 0 : layers.front().in; }
  uint32_t output_dim() const { return layers.empty() ? 0 : layers.back().out; }
  uint64_t num_parameters() const;
  // Throws LFD_E_FORMAT when shapes chain badly, sizes mismatch or a value
  // is not finite. `what` prefixes the message.
  void validate(const char* what) const;
};

}  // namespace lfd

#endif  // LFD_SDK_NN_NETWORK_DATA_H_
