// The policy and value networks of the on-policy learners (PPO, TRPO and
// the learners built on them): a policy MLP "pi" with a diagonal Gaussian
// head (state-independent, learned log-std; actions unsquashed, the env clips
// them to its bounds) or a categorical head (logits), and a separate value
// MLP "vf" with one output. Both take normalized observations.
#ifndef LFD_SDK_RL_ACTOR_CRITIC_H_
#define LFD_SDK_RL_ACTOR_CRITIC_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/space.h"
#include "data/policy_snapshot.h"
#include "nn/gaussian.h"
#include "nn/mlp.h"
#include "core/normalizer.h"

namespace lfd::rl {

struct ActorCriticSpec {
  uint32_t obs_dim = 0;
  ActionSpace act_space;
  std::vector<uint32_t> hidden = {64, 64};
  Activation activation = Activation::kTanh;
  float log_std_init = 0.0f;
  // Orthogonal init with output scales 0.01 (pi) and 1 (vf), as the usual PPO
  // implementations; false: nn::MlpInit::kFanInUniform for every layer, no
  // output scaling (SB3's ortho_init=False, which RL Zoo's MuJoCo presets use).
  bool ortho_init = true;
};

class ActorCritic {
 public:
  // The clamp of the Gaussian log-std when sampling and in losses.
  static constexpr float kLogStdMin = -20.0f, kLogStdMax = 2.0f;
  ActorCritic() = default;
  // Orthogonal init (policy output scaled by 0.01, value output by 1, as the
  // usual PPO implementations do). Throws LFD_E_INVALID_ARGUMENT for a zero
  // dimension or a discrete space with fewer than 2 choices.
  ActorCritic(const ActorCriticSpec& spec, Rng& rng);
  // From stored networks (checkpoint); throws LFD_E_FORMAT when they do not
  // fit obs_dim / act_space.
  ActorCritic(uint32_t obs_dim, const ActionSpace& act_space, const NetworkData& pi,
              const NetworkData& vf, const std::vector<float>& log_std);

  bool discrete() const { return act_space_.is_discrete(); }
  uint32_t obs_dim() const { return obs_dim_; }
  const ActionSpace& act_space() const { return act_space_; }
  // Rows of an action matrix: act_dim (box) or 1 (discrete: the index).
  uint32_t act_rows() const { return act_space_.dim; }
  // The Gaussian head (box): state-independent log-std clamped to
  // [kLogStdMin, kLogStdMax], unsquashed; every loss and the sampler use it.
  nn::GaussianSpec gaussian_spec() const;

  nn::Mlp& pi() { return pi_; }
  const nn::Mlp& pi() const { return pi_; }
  nn::Mlp& vf() { return vf_; }
  const nn::Mlp& vf() const { return vf_; }
  nn::Vector& log_std() { return log_std_; }  // box only (act_dim), else empty
  const nn::Vector& log_std() const { return log_std_; }

  // Samples actions for observations x (obs_dim x B) with rng, column by
  // column: actions (act_rows x B), their log-probabilities and the values.
  void sample(const nn::Matrix& x, Rng& rng, nn::Matrix* actions, nn::RowVector* log_prob,
              nn::RowVector* value) const;
  // Values only (1 x B).
  void value(const nn::Matrix& x, nn::RowVector* value) const;

  // All trainable parameters as one vector: pi, log_std, vf (in that order).
  size_t num_params() const;
  void get_params(nn::Vector* p) const;
  void set_params(const nn::Vector& p);
  // The gradients in the same layout (log_std_grad: the free log-std's).
  void get_grads(const nn::Vector& log_std_grad, nn::Vector* g) const;

  // The deterministic policy (Gaussian mean or argmax) on raw observations:
  // `norm` (when not null) is stored as the snapshot's normalizer.
  PolicySnapshot snapshot(const std::string& algorithm, const RunningNormalizer* norm) const;

 private:
  uint32_t obs_dim_ = 0;
  ActionSpace act_space_;
  nn::Mlp pi_, vf_;
  nn::Vector log_std_;
};

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_ACTOR_CRITIC_H_
