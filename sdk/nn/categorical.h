// Categorical (softmax) head over n choices. Logits are n x B; labels and
// actions are std::vector<int32_t> of length B with values in [0, n).
//
// Formulas (per sample, p = softmax(z), computed with the max subtracted):
//   log p_k    = z_k - max(z) - log sum_j exp(z_j - max(z))
//   xent       = -log p_label;             d/dz = p - onehot(label)
//   H          = -sum_k p_k log p_k;       dH/dz_k = -p_k (log p_k + H)
//   KL(p || q) = sum_k p_k (log p_k - log q_k)
//                d/dzq = q - p;  d/dzp_k = p_k (log p_k - log q_k - KL)
// Losses return the weighted batch mean (see losses.h).
#ifndef LFD_SDK_NN_CATEGORICAL_H_
#define LFD_SDK_NN_CATEGORICAL_H_

#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "nn/tensor.h"

namespace lfd::nn {

struct CategoricalStats {
  float xent = 0.0f;     // weighted batch mean of -log p_label
  float entropy = 0.0f;  // weighted batch mean of H
};

// Column-wise, numerically stable.
void softmax(const Matrix& logits, Matrix* probs);
void log_softmax(const Matrix& logits, Matrix* log_probs);

// loss = mean_w(-log p_label - entropy_coef * H). Throws LFD_E_DIMENSION when
// labels.size() != B, LFD_E_INVALID_ARGUMENT for a label outside [0, n).
float categorical_xent(const Matrix& logits, const std::vector<int32_t>& labels, const Vector* w,
                       float entropy_coef, Matrix* grad, CategoricalStats* stats = nullptr);

// Per-sample log p_action (1 x B).
RowVector categorical_log_prob(const Matrix& logits, const std::vector<int32_t>& actions);
// Given dL/dlogp_i (1 x B), writes dL/dlogits = dlogp_i (onehot - p).
void categorical_log_prob_backward(const Matrix& logits, const std::vector<int32_t>& actions,
                                   const RowVector& dlogp, Matrix* grad);
// Per-sample entropy (1 x B).
RowVector categorical_entropy(const Matrix& logits);

// Mean over the batch of KL(p || q) for logits p and q; gradients w.r.t. q's
// (and optionally p's) logits.
float categorical_kl(const Matrix& p_logits, const Matrix& q_logits, const Vector* w,
                     Matrix* grad_q, Matrix* grad_p = nullptr);
RowVector categorical_kl_per_sample(const Matrix& p_logits, const Matrix& q_logits);

// One draw per column (inverse CDF with rng.uniform()).
void categorical_sample(const Matrix& logits, Rng& rng, std::vector<int32_t>* actions);
// The most likely choice per column (lowest index on ties).
void categorical_mode(const Matrix& logits, std::vector<int32_t>* actions);

}  // namespace lfd::nn

#endif  // LFD_SDK_NN_CATEGORICAL_H_
