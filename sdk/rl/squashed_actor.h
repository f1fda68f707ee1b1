// The tanh-squashed Gaussian actor of the soft actor-critic learners (SAC,
// IQ-Learn, SQIL, SPRINQL, DWBC, DemoDICE): an MLP on normalized
// observations whose output is [mean; x] per action coordinate, the log-std
// bounded smoothly as log_std = min + (max - min) (tanh(x) + 1) / 2, actions
// a = tanh(u) in (-1, 1)^A with u ~ N(mean, std). Learners map actions to
// and from the env's bounds; the exported snapshot (a Gaussian head with a
// state-dependent std and a tanh squash into the bounds) acts with
// tanh(mean), the actor's deterministic action.
#ifndef LFD_SDK_RL_SQUASHED_ACTOR_H_
#define LFD_SDK_RL_SQUASHED_ACTOR_H_

#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "nn/gaussian.h"
#include "nn/mlp.h"

namespace lfd::rl {

struct SquashedActorSpec {
  uint32_t obs_dim = 0, act_dim = 0;
  std::vector<uint32_t> hidden = {256, 256};
  Activation activation = Activation::kRelu;
  float log_std_min = -5.0f, log_std_max = 2.0f;
};

class SquashedGaussianActor {
 public:
  SquashedGaussianActor() = default;
  // Orthogonal init. Throws LFD_E_INVALID_ARGUMENT for zero dimensions or
  // log_std_min >= log_std_max.
  SquashedGaussianActor(const SquashedActorSpec& spec, Rng& rng);

  nn::Mlp& net() { return net_; }
  const nn::Mlp& net() const { return net_; }
  const nn::GaussianSpec& head() const { return head_; }
  uint32_t act_dim() const { return head_.act_dim; }

  // Reparameterized samples for observations x (obs_dim x B) with noise
  // from rng: actions (act_dim x B) and log pi(a|s) (1 x B). Keeps what
  // backward() needs (one pending sample at a time).
  void rsample(const nn::Matrix& x, Rng& rng, nn::Matrix* a, nn::RowVector* log_prob);
  // Accumulates into net().grads() the gradient of a loss with dL/da and
  // dL/dlog_prob at the last rsample.
  void rsample_backward(const nn::Matrix& dactions, const nn::RowVector& dlog_prob);

  // Samples without gradient (inference path): actions and log-probs.
  void sample(const nn::Matrix& x, Rng& rng, nn::Matrix* a, nn::RowVector* log_prob) const;
  // The deterministic action tanh(mean) (act_dim x B).
  void mode(const nn::Matrix& x, nn::Matrix* a) const;
  // The distribution's parameters at x (inference path).
  void params(const nn::Matrix& x, nn::GaussianParams* p) const;

  // log pi(a|s) of given actions in [-1, 1] (clipped inside by 1e-6), for
  // likelihood losses; per sample (1 x B) and, when per_dim is not null, per
  // action coordinate (act_dim x B). Keeps what log_prob_backward needs.
  nn::RowVector log_prob(const nn::Matrix& x, const nn::Matrix& a, nn::Matrix* per_dim = nullptr);
  // Accumulates the gradient of a loss with dL/dlog_prob (1 x B) at the last log_prob.
  void log_prob_backward(const nn::RowVector& dlog_prob);

 private:
  nn::Mlp net_;
  nn::GaussianSpec head_;
  // The pending training pass.
  nn::GaussianParams p_;
  nn::Matrix eps_, a_, grad_out_;
  // Hidden activations of sample/mode/params, reused across calls (the actor
  // is used by one thread at a time, like every learner).
  mutable nn::Mlp::InferWorkspace ws_;
  bool pending_rsample_ = false, pending_log_prob_ = false;
};

// Box actions to and from [-1, 1]^A: a_n = 2 (a - low) / (high - low) - 1.
// low/high have act_dim finite values each.
void actions_to_unit(const std::vector<float>& low, const std::vector<float>& high,
                     nn::Matrix* actions);
void actions_from_unit(const std::vector<float>& low, const std::vector<float>& high,
                       nn::Matrix* actions);

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_SQUASHED_ACTOR_H_
