// A batched multi-layer perceptron: one column per sample, all parameters in
// one contiguous buffer (so Adam and checkpoints work on a flat vector), and a
// const, allocation-free single-sample inference path for policies.
//
// Layer k computes a_k = act_k(LN_k(W_k a_{k-1} + b_k)), LN only when enabled
// (per sample over the layer's outputs, eps 1e-5, learnable gain and bias).
//
// Parameter layout, per layer in order: W (out x in, COLUMN-major), b (out),
// then, with layer norm, gain (out) and bias (out). NetworkData stores W
// row-major; to_data/from_data transpose, exactly.
//
// Initialisation (deterministic given the Rng): W orthogonal (QR of a standard
// normal matrix, signs fixed by R's diagonal) times a gain: sqrt(2) for relu,
// 5/3 for tanh, 1 for identity hidden layers; the output layer uses gain 1 times
// MlpSpec::output_init_scale. Biases 0, layer-norm gains 1 and biases 0.
// MlpInit::kFanInUniform instead draws W and b from U(-1/sqrt(in), 1/sqrt(in))
// (PyTorch's nn.Linear default, which SB3 keeps when ortho_init=False; the
// output scale still multiplies the last layer's W).
//
// The dense work runs in nn/kernels.h, whose variant (generic, AVX2, AVX-512)
// is chosen from the CPU at run time: results are bit-identical run to run on
// one machine, and equal up to float rounding across variants. Gradients and
// the Adam update match PyTorch's (Linear, LayerNorm, Tanh/ReLU, mse_loss,
// optim.Adam) to float precision.
#ifndef LFD_SDK_NN_MLP_H_
#define LFD_SDK_NN_MLP_H_

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/rng.h"
#include "nn/network_data.h"
#include "nn/tensor.h"

namespace lfd::nn {

enum class MlpInit { kOrthogonal, kFanInUniform };

// The largest network lfd builds: 2^26 parameters (256 MiB of floats, as
// much again for gradients). Larger ones are refused (LFD_E_CONFIG) before
// anything is allocated, so a config or a damaged checkpoint cannot make the
// host allocate and initialize gigabytes.
constexpr uint64_t kMaxMlpParameters = uint64_t{1} << 26;

// The epsilon of layer normalization: zhat = (z - mean) / sqrt(var + eps).
constexpr float kLayerNormEps = 1e-5f;

struct MlpSpec {
  uint32_t input_dim = 0;
  std::vector<uint32_t> hidden;                          // widths of hidden layers
  uint32_t output_dim = 0;
  Activation activation = Activation::kTanh;             // hidden layers
  Activation output_activation = Activation::kIdentity;  // last layer
  bool layer_norm = false;          // LayerNorm on hidden layers (before activation)
  float output_init_scale = 1.0f;   // scales the last layer's initial weights
  MlpInit init = MlpInit::kOrthogonal;
};

class Mlp {
 public:
  Mlp() = default;
  // Throws LFD_E_INVALID_ARGUMENT for a zero dimension or a non-finite scale.
  Mlp(const MlpSpec& spec, Rng& rng);
  // Calls d.validate(); throws LFD_E_FORMAT.
  static Mlp from_data(const NetworkData& d);
  // Exact round trip with from_data.
  NetworkData to_data(const std::string& name) const;

  uint32_t input_dim() const { return layers_.empty() ? 0 : layers_.front().in; }
  uint32_t output_dim() const { return layers_.empty() ? 0 : layers_.back().out; }
  size_t num_layers() const { return layers_.size(); }
  size_t num_params() const { return static_cast<size_t>(params_.size()); }
  bool empty() const { return layers_.empty(); }

  // Training forward pass on x (input_dim x B). Caches what backward needs;
  // buffers are reused while B stays the same. The reference stays valid until
  // the next forward. Throws LFD_E_DIMENSION for a wrong row count.
  const Matrix& forward(const Matrix& x);
  // The output of the last forward (LFD_E_STATE before one).
  const Matrix& forward_output() const;
  // Back-propagates grad_out (output_dim x B, the B of the last forward) and
  // ACCUMULATES parameter gradients into grads(). Writes dL/dx when grad_in is
  // not null. Throws LFD_E_STATE without a forward, LFD_E_DIMENSION on shape.
  void backward(const Matrix& grad_out, Matrix* grad_in = nullptr);

  Eigen::Map<Vector> params() { return Eigen::Map<Vector>(params_.data(), params_.size()); }
  Eigen::Map<const Vector> params() const {
    return Eigen::Map<const Vector>(params_.data(), params_.size());
  }
  Eigen::Map<Vector> grads() { return Eigen::Map<Vector>(grads_.data(), grads_.size()); }
  Eigen::Map<const Vector> grads() const {
    return Eigen::Map<const Vector>(grads_.data(), grads_.size());
  }
  void zero_grad() { grads_.setZero(); }

  // Inference: const, thread-safe, no heap allocation. x has input_dim floats,
  // y output_dim floats, scratch scratch_size() floats. No checks (hot path).
  size_t scratch_size() const { return 2 * static_cast<size_t>(max_width_); }
  void infer(const float* x, float* y, float* scratch) const;
  // Grow-only storage: a pass on fewer columns than an earlier one reuses the
  // memory. Learners alternate batch sizes on one network (a critic step on
  // tens of thousands of columns, an actor step on hundreds); reallocating
  // buffers past glibc's mmap threshold would page-fault them in afresh on
  // every call.
  struct Scratch {
    std::vector<float> buf;
    float* reserve(size_t n) {
      if (buf.size() < n) buf.resize(n);
      return buf.data();
    }
  };
  // The hidden activations of infer_batch, owned by the caller so that
  // repeated batches reuse them (one workspace per thread).
  struct InferWorkspace {
    Scratch ping, pong;
  };
  // Many samples (x: input_dim x B); y is resized. Throws LFD_E_DIMENSION.
  // Without a workspace the hidden activations are allocated per call.
  void infer_batch(const Matrix& x, Matrix& y, InferWorkspace* ws = nullptr) const;

  // Per-layer views into params() (W is out x in, column-major).
  struct Layer {
    uint32_t in = 0, out = 0;
    Activation activation = Activation::kIdentity;
    bool layer_norm = false;
    size_t w = 0, b = 0, gain = 0, beta = 0;  // offsets into the parameter buffer
  };
  const std::vector<Layer>& layers() const { return layers_; }
  Eigen::Map<const Matrix> weight(size_t k) const {
    return Eigen::Map<const Matrix>(params_.data() + layers_[k].w, layers_[k].out, layers_[k].in);
  }
  Eigen::Map<const Vector> bias(size_t k) const {
    return Eigen::Map<const Vector>(params_.data() + layers_[k].b, layers_[k].out);
  }

 private:
  void add_layer(uint32_t in, uint32_t out, Activation act, bool ln);
  void finish_layout();
  void ensure_batch(Eigen::Index batch);

  std::vector<Layer> layers_;
  Vector params_, grads_;
  uint32_t max_width_ = 0;

  float* out_data(size_t k) { return k + 1 == layers_.size() ? y_.data() : out_[k].buf.data(); }

  // Training caches (holding the batch of the last forward).
  Eigen::Index batch_ = -1;
  bool have_forward_ = false;
  Scratch x0_;                    // copy of the input
  std::vector<Scratch> out_;      // per hidden layer: activation output
  Matrix y_;                      // the last layer's output
  std::vector<Scratch> zhat_;     // per layer with LN: normalised pre-activation
  std::vector<RowVector> rstd_;   // per layer with LN: 1 / std per sample
  Scratch dz_, dx_;               // backward scratch (max_width x B)
};

}  // namespace lfd::nn

#endif  // LFD_SDK_NN_MLP_H_
