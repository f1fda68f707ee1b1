// Diagonal Gaussian policy head. A batch of distributions is GaussianParams:
// mean and log_std, each act_dim x B. log_std comes either from a free,
// state-independent vector (broadcast over the batch) or from the network
// (state-dependent: the output has 2 * act_dim rows, mean first, then log_std),
// clamped to [log_std_min, log_std_max] with zero gradient outside.
// With tanh_squash, actions are a = tanh(u), u ~ N(mean, std).
//
// Formulas (per sample, sums over action dims d, z = (u - mean) / std):
//   log N(u)    = -sum_d [z^2 / 2 + log_std + log(2 pi) / 2]
//   log p(a)    = log N(u) - sum_d log(1 - a^2 + 1e-6)     (tanh; u = atanh(clip(a, 1e-6)))
//   H           = sum_d [log_std + (1 + log(2 pi)) / 2]     (of the un-squashed Gaussian)
//   KL(p || q)  = sum_d [lq - lp + (sp^2 + (mp - mq)^2) / (2 sq^2) - 1/2]
// Losses return the weighted batch mean (see losses.h); gradients are w.r.t.
// mean and log_std, and gaussian_backward maps them onto the network output.
#ifndef LFD_SDK_NN_GAUSSIAN_H_
#define LFD_SDK_NN_GAUSSIAN_H_

#include <cstdint>

#include "core/rng.h"
#include "nn/tensor.h"

namespace lfd::nn {

struct GaussianSpec {
  uint32_t act_dim = 0;
  bool state_dependent_std = false;  // network output = [mean; log_std] (2 act_dim rows)
  bool tanh_squash = false;          // actions a = tanh(u)
  float log_std_min = -20.0f;        // clamp of log_std (both kinds)
  float log_std_max = 2.0f;
  // State-dependent only: log_std = min + (max - min) (tanh(x) + 1) / 2 of
  // the network's output x (smooth, gradient everywhere; SAC-style actors)
  // instead of a hard clamp.
  bool tanh_log_std = false;
  // Rows the network must output: act_dim, or 2 act_dim when state-dependent.
  uint32_t net_output_dim() const { return state_dependent_std ? 2 * act_dim : act_dim; }
};

struct GaussianParams {
  Matrix mean;     // act_dim x B
  Matrix log_std;  // act_dim x B
};

// Batch means of the parts of a loss (weighted like the loss).
struct GaussianStats {
  float nll = 0.0f;
  float entropy = 0.0f;
};

// Splits a network output (net_output_dim x B) into params, clamping log_std.
// free_log_std (act_dim) is required when !state_dependent_std and ignored
// otherwise. Throws LFD_E_DIMENSION / LFD_E_INVALID_ARGUMENT.
void gaussian_params(const GaussianSpec& s, const Matrix& out, const Vector* free_log_std,
                     GaussianParams* p);
// Maps grad (w.r.t. mean and clamped log_std) back through gaussian_params:
// writes grad_out (net_output_dim x B) and, when not state-dependent,
// grad_free_log_std (act_dim, summed over the batch; written, not accumulated).
// Entries whose log_std was clamped get zero gradient.
void gaussian_backward(const GaussianSpec& s, const Matrix& out, const Vector* free_log_std,
                       const GaussianParams& grad, Matrix* grad_out, Vector* grad_free_log_std);

// Per-sample log-likelihood of actions (act_dim x B; squashed actions when
// tanh_squash), as a 1 x B row.
RowVector gaussian_log_prob(const GaussianParams& p, const Matrix& actions, bool tanh_squash);
// Same from pre-squash values u (exact for actions this head sampled).
RowVector gaussian_log_prob_u(const GaussianParams& p, const Matrix& u, bool tanh_squash);
// Given dL/dlogp_i (1 x B), writes dL/dmean and dL/dlog_std into *grad.
void gaussian_log_prob_backward(const GaussianParams& p, const Matrix& actions, bool tanh_squash,
                                const RowVector& dlogp, GaussianParams* grad);
// Per-sample entropy of the un-squashed Gaussian (1 x B).
RowVector gaussian_entropy(const GaussianParams& p);

// loss = mean_w(-log p(a_i) - entropy_coef * H_i). Writes *grad when not null.
float gaussian_nll(const GaussianParams& p, const Matrix& actions, bool tanh_squash,
                   const Vector* w, float entropy_coef, GaussianParams* grad,
                   GaussianStats* stats = nullptr);
// The whole head on a network output: gaussian_params + gaussian_nll +
// gaussian_backward. grad_out and grad_free_log_std may be null.
float gaussian_nll_loss(const GaussianSpec& s, const Matrix& out, const Vector* free_log_std,
                        const Matrix& actions, const Vector* w, float entropy_coef,
                        Matrix* grad_out, Vector* grad_free_log_std,
                        GaussianStats* stats = nullptr);

// Mean over the batch of KL(p || q); gradients w.r.t. q's (and optionally p's)
// mean and log_std. Throws LFD_E_DIMENSION when shapes differ.
float gaussian_kl(const GaussianParams& p, const GaussianParams& q, const Vector* w,
                  GaussianParams* grad_q, GaussianParams* grad_p = nullptr);
// Per-sample KL(p || q), 1 x B.
RowVector gaussian_kl_per_sample(const GaussianParams& p, const GaussianParams& q);

// Draws u = mean + std * eps (eps from rng, column by column) and writes
// actions = tanh(u) when squashing, else u. pre_tanh receives u when not null.
void gaussian_sample(const GaussianParams& p, bool tanh_squash, Rng& rng, Matrix* actions,
                     Matrix* pre_tanh = nullptr);
// The deterministic action: mean, or tanh(mean).
void gaussian_mode(const GaussianParams& p, bool tanh_squash, Matrix* actions);

// Reparameterized samples for gradients through the action (SAC-style
// actors): u = mean + std * eps for given noise eps (act_dim x B), actions =
// tanh(u) (or u), and their log-density per sample, with the tanh correction
// in the stable form log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)).
void gaussian_rsample(const GaussianParams& p, const Matrix& eps, bool tanh_squash,
                      Matrix* actions, RowVector* log_prob);
// Given dL/dactions (act_dim x B) and dL/dlog_prob (1 x B) at the samples of
// gaussian_rsample with the same p and eps, writes dL/dmean and dL/dlog_std.
void gaussian_rsample_backward(const GaussianParams& p, const Matrix& eps, bool tanh_squash,
                               const Matrix& actions, const Matrix& dactions,
                               const RowVector& dlog_prob, GaussianParams* grad);

}  // namespace lfd::nn

#endif  // LFD_SDK_NN_GAUSSIAN_H_
