// Adam (Kingma & Ba, 2015) on a flat parameter vector, with the same update
// as torch.optim.Adam / AdamW:
//   g <- clip(g)                     (global L2 norm; coef = max / (norm + 1e-6))
//   g <- g + wd * p                  (L2, decoupled = false)
//   p <- p * (1 - lr * wd)           (AdamW, decoupled = true)
//   m <- b1 m + (1 - b1) g;  v <- b2 v + (1 - b2) g^2
//   p <- p - lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
#ifndef LFD_SDK_NN_ADAM_H_
#define LFD_SDK_NN_ADAM_H_

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

namespace lfd::nn {

class Adam {
 public:
  using Vector = Eigen::VectorXf;
  struct Options {
    float lr = 3e-4f, beta1 = 0.9f, beta2 = 0.999f, eps = 1e-8f;
    float weight_decay = 0.0f;
    bool decoupled = false;      // false: L2 added to grad (torch Adam); true: AdamW
    float max_grad_norm = 0.0f;  // 0 = no clipping (global L2 norm)
  };

  Adam() = default;
  // Throws LFD_E_INVALID_ARGUMENT for a negative or non-finite option, or betas
  // outside [0, 1).
  Adam(size_t n, const Options& o);

  // One update. Clips grads in place first (when max_grad_norm > 0). Throws
  // LFD_E_DIMENSION when a size differs from n, LFD_E_NUMERIC when the
  // gradient norm is not finite (params are left unchanged then).
  void step(Eigen::Ref<Vector> params, Eigen::Ref<Vector> grads);

  // L2 norm of the gradient of the last step, before clipping.
  float last_grad_norm() const { return last_grad_norm_; }
  void set_lr(float lr);
  const Options& options() const { return opt_; }
  size_t size() const { return static_cast<size_t>(m_.size()); }

  // Checkpoint state.
  const Vector& m() const { return m_; }
  const Vector& v() const { return v_; }
  uint64_t t() const { return t_; }
  // Throws LFD_E_DIMENSION (sizes) or LFD_E_NUMERIC (non-finite or negative v).
  void restore(const Vector& m, const Vector& v, uint64_t t);

 private:
  Options opt_;
  Vector m_, v_;
  uint64_t t_ = 0;
  float last_grad_norm_ = 0.0f;
};

}  // namespace lfd::nn

#endif  // LFD_SDK_NN_ADAM_H_
