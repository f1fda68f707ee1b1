// The Fisher geometry of a policy network, for trust-region updates (TRPO and
// soft expert guidance): the flat parameter vector, the mean KL(old || new)
// over a batch and its gradient, the importance-sampled surrogate and its
// gradient, and analytic Fisher-vector products.
//
// Parameters: theta = [net.params(); log_std], log_std only for a Gaussian
// head with a free (state-independent) log-std vector, stored beside the
// network as nn::gaussian_params expects it (and as bc does). For a
// state-dependent std the network outputs [mean; log_std]. Clamping of log_std
// to [log_std_min, log_std_max] is honoured: clamped entries have zero
// Jacobian, as in nn::gaussian_backward.
//
// Fisher-vector product (docs/rl_trust_region.md): at theta_old,
//   F v = (1/B) sum_i J_i^T M_i J_i v + damping * v
// with J_i the Jacobian of sample i's distribution parameters w.r.t. theta and
// M_i the Fisher of the output distribution: diag(1/sigma^2) on the mean,
// 2 on log_std, diag(p) - p p^T on categorical logits. F is the Hessian of
// mean_i KL(pi_old(.|s_i) || pi_theta(.|s_i)) at theta = theta_old. J v is a
// forward-mode (tangent) pass through the MLP layers, written here over the
// Mlp's parameter layout; J^T u is the Mlp's own backward.
#ifndef LFD_SDK_RL_FISHER_H_
#define LFD_SDK_RL_FISHER_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "nn/gaussian.h"
#include "nn/mlp.h"
#include "nn/tensor.h"

namespace lfd::rl {

struct PolicyHead {
  bool categorical = false;   // logits = network output (num choices = output_dim)
  nn::GaussianSpec gaussian;  // when !categorical
};

// A non-owning view of a trainable policy. log_std is required exactly when
// the head is Gaussian with a free log-std; otherwise it must be null.
struct PolicyRef {
  nn::Mlp* net = nullptr;
  nn::Vector* log_std = nullptr;
  PolicyHead head;
};

// A batch of output distributions (B columns): Gaussian params, or logits.
struct PolicyDist {
  nn::GaussianParams gaussian;
  nn::Matrix logits;
};

// What the surrogate needs. actions (act_dim x B) for a Gaussian head (squashed
// actions when tanh_squash), discrete_actions (B) for a categorical head.
struct SurrogateBatch {
  nn::Matrix obs;                         // obs_dim x B (already normalized)
  nn::Matrix actions;                     // Gaussian heads
  std::vector<int32_t> discrete_actions;  // categorical heads
  nn::RowVector old_log_prob;             // log pi_old(a_i | s_i), 1 x B
  nn::RowVector advantages;               // A_i, 1 x B
};

// Throws LFD_E_INVALID_ARGUMENT / LFD_E_DIMENSION when the view is inconsistent.
void check_policy(const PolicyRef& policy, const char* what);

size_t policy_num_params(const PolicyRef& policy);
nn::Vector policy_get_params(const PolicyRef& policy);
// Throws LFD_E_DIMENSION for a wrong size.
void policy_set_params(const PolicyRef& policy, const nn::Vector& theta);

// The policy's distributions on obs (const inference path; grads untouched).
PolicyDist policy_distribution(const PolicyRef& policy, const nn::Matrix& obs);
// Per-sample log pi(a_i | s_i) (1 x B) for the batch's actions.
nn::RowVector policy_log_prob(const PolicyRef& policy, const SurrogateBatch& batch);

// mean_i KL(old_i || pi_theta(.|s_i)) at the policy's current parameters.
// When grad is not null, writes d/dtheta (size policy_num_params); this runs
// the training forward/backward and OVERWRITES net->grads().
double policy_mean_kl(const PolicyRef& policy, const nn::Matrix& obs, const PolicyDist& old,
                      nn::Vector* grad);

// L(theta) = mean_i A_i exp(log pi_theta(a_i|s_i) - old_log_prob_i), to be
// MAXIMISED; grad as for policy_mean_kl (overwrites net->grads()).
double policy_surrogate(const PolicyRef& policy, const SurrogateBatch& batch, nn::Vector* grad);

// Fisher-vector products at the parameters the policy has when this object is
// built (theta_old), on a fixed batch of observations. Keeps its own copy of
// the network, so the live policy may change afterwards (line search) without
// affecting the products.
class FisherVectorProduct {
 public:
  // damping >= 0 (SEEDS.md: 1e-2). Throws LFD_E_INVALID_ARGUMENT for a bad
  // damping or policy, LFD_E_DIMENSION for obs with the wrong rows or no columns.
  FisherVectorProduct(const PolicyRef& policy, const nn::Matrix& obs, float damping);

  size_t num_params() const { return num_params_; }
  float damping() const { return damping_; }
  // The distributions at theta_old on the batch (the "old" side of the KL).
  const PolicyDist& old_distribution() const { return old_; }

  // (F + damping I) v. Throws LFD_E_DIMENSION for a wrong size.
  nn::Vector apply(const nn::Vector& v);
  nn::Vector operator()(const nn::Vector& v) { return apply(v); }

  // Parts, exposed for tests and for callers that want them:
  // J v, the tangent of the distribution parameters (mean and log_std, or
  // logits), each column one sample.
  PolicyDist jvp(const nn::Vector& v) const;
  // The undamped product F v.
  nn::Vector fisher(const nn::Vector& v);

 private:
  nn::Mlp net_;  // copy at theta_old; its training cache holds the batch
  nn::Vector log_std_;
  PolicyHead head_;
  bool free_log_std_ = false;
  size_t num_params_ = 0;
  float damping_ = 0.0f;
  nn::Matrix obs_;
  nn::Matrix out_;                   // network output at theta_old
  std::vector<nn::Matrix> act_;      // per layer: activation output
  std::vector<nn::Matrix> zhat_;     // per layer with LN: normalised pre-activation
  std::vector<nn::RowVector> rstd_;  // per layer with LN: 1 / std per sample
  PolicyDist old_;
  nn::Matrix fisher_weight_;  // M's diagonal per output row and sample (Gaussian)
  nn::Vector log_std_mask_;   // free log-std: 1 where not clamped
};

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_FISHER_H_
