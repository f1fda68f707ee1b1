// Offline inverse soft-Q learning from demonstrations ranked by quality, in
// three variants on one engine (docs/learners/sprinql.md, iqlearn.md,
// sqil.md):
//
//   sprinql  SPRINQL (Hoang, Mai, Varakantham, NeurIPS 2024): a reference
//            reward learned from the ranking (learners/reference_reward.h),
//            per-level weights from it, and a critic step on
//              v0 + mean_k DM_k + rr_coef mean_k RR_k + cql_coef mean_k CQL_k
//            (the weighted chi^2 occupancy term, the reward regularizer, the
//            conservative term), an actor step on E[alpha log pi - Q], Polyak
//            targets. Every term can be switched off for the ablations.
//   iqlearn  IQ-Learn offline (Garg et al., NeurIPS 2021): the same critic
//            with unit weights and neither regularizer nor CQL, on the
//            selected levels pooled (IQ-E: levels=0, IQ-both: all).
//   sqil     SQIL offline (Reddy et al., ICLR 2020): soft Q-learning with
//            reward 1 on the demonstration levels and 0 on the others (or on
//            policy actions at demonstration states when there are none).
//
// All train a tanh-squashed Gaussian actor and K Q-networks on observations
// standardized over every level pooled and actions scaled into [-1, 1]
// (the action space must be bounded); the snapshot is the deterministic
// actor tanh(mean) mapped into the bounds.
#ifndef LFD_SDK_LEARNERS_SPRINQL_SPRINQL_H_
#define LFD_SDK_LEARNERS_SPRINQL_SPRINQL_H_

#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "data/transitions.h"
#include "learners/curve.h"
#include "learners/learner.h"
#include "learners/offline_actor_data.h"
#include "learners/reference_reward.h"
#include "nn/adam.h"
#include "rl/q_ensemble.h"
#include "rl/squashed_actor.h"

namespace lfd {

class SoftQLearner : public Learner {
 public:
  enum class Variant { kSprinql, kIqLearn, kSqil };
  // Reads the variant's keys (LFD_E_CONFIG for unknown or out-of-range ones).
  SoftQLearner(const Config& cfg, Variant variant);

  std::string algorithm() const override;
  // Offline: an env given is used only for the learning curve's evaluations.
  TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) override;
  // Reference-reward steps (sprinql), then soft-Q steps.
  uint64_t steps_done() const override { return reward_steps_done() + steps_; }
  bool finished() const override;
  uint64_t default_budget() const override { return reward_opt_.steps * uses_reward() + max_steps_; }
  bool trained() const override { return steps_ > 0; }
  PolicySnapshot export_policy() const override;

  // After the reference reward (sprinql): the mean reward of each level
  // (rank order) and the weights used (normalized, batch-mean or uniform).
  const std::vector<double>& level_reward_means() const { return reward_means_; }
  std::vector<double> level_weights() const;
  const std::vector<int32_t>& levels() const { return levels_; }
  const ReferenceReward& reference_reward() const { return reward_; }

  // Losses of the last step (NaN before): the critic's total and its terms,
  // the actor's.
  struct Losses {
    double critic = NAN, dm = NAN, rr = NAN, cql = NAN, v0 = NAN, actor = NAN, reward = NAN;
  };
  const Losses& last_losses() const { return losses_; }

  // The deterministic action of the in-memory actor for one raw observation
  // (what the exported snapshot does). LFD_E_STATE before training.
  void act(const float* obs, float* act) const;

  // For tests: the critic loss of the current networks on the batch and
  // action samples drawn from a copy of `rng` (so equal calls are equal),
  // and, when grads is not null, its gradient w.r.t. each head's parameters;
  // and the critics, to perturb their parameters.
  double critic_loss_for_test(const Rng& rng, std::vector<nn::Vector>* grads);
  rl::QEnsemble& critics_for_test() { return q_; }

 protected:
  void describe_state(StateArchive& ar) override;

 private:
  // A minibatch: normalized states, unit actions, next states, not-done,
  // ranks, the reference reward and the weights.
  struct Batch {
    nn::Matrix s, a, s2;
    nn::RowVector notdone, rbar, w, reward;  // reward: SQIL's 1/0 labels
    std::vector<uint32_t> rank;
    Eigen::Index demo = 0;                   // SQIL: the first `demo` columns are demonstrations
  };
  bool uses_reward() const { return variant_ == Variant::kSprinql; }
  uint64_t reward_steps_done() const { return uses_reward() ? reward_.steps_done() : 0; }
  void prepare();             // data, normalization, networks (once)
  void finish_reward();       // reward means and per-transition rewards
  void sample_batch(Rng& rng, Batch* b);
  // One critic step on b; with apply false, only the loss and gradients.
  double critic_step(const Batch& b, Rng& rng, bool apply);
  double actor_step(const Batch& b, Rng& rng);
  void step();
  float temperature() const;

  Variant variant_;
  // Config.
  std::vector<int32_t> levels_cfg_, demo_levels_cfg_;
  std::vector<uint32_t> hidden_;
  Activation activation_ = Activation::kRelu;
  float actor_lr_ = 3e-4f, critic_lr_ = 3e-4f, weight_decay_ = 1e-3f;
  float gamma_ = 0.99f, tau_ = 0.005f, alpha_init_ = 0.01f, alpha_lr_ = 3e-4f;
  bool learn_alpha_ = false;
  float chi2_alpha_ = 0.5f, rr_coef_ = 1.0f, cql_coef_ = 1.0f, q_clip_ = 100.0f;
  float lambda_samp_ = 1.0f;
  uint32_t cql_samples_ = 25, batch_ = 256, heads_ = 2;
  std::string weights_mode_;  // batch_mean | normalized | uniform
  bool rr_relu_ = false, pooled_ = false;
  bool ema_kl_ = false;
  uint64_t ema_kl_start_ = 500000;
  float ema_kl_coef_ = 1e-3f, ema_tau_ = 3e-5f;
  uint64_t max_steps_ = 1000000, seed_ = 0;
  ReferenceRewardOptions reward_opt_;
  CurveOptions curve_opt_;

  // State.
  bool prepared_ = false, reward_ready_ = false;
  std::vector<int32_t> levels_;   // in rank order
  OfflineActorData d_;            // normalized observations, unit actions
  uint32_t obs_dim_ = 0, act_dim_ = 0;
  LevelSampler sampler_;          // the ranked levels (SQIL: the demonstration levels)
  LevelSampler others_;           // SQIL: the other levels (has_others_)
  bool has_others_ = false;
  ReferenceReward reward_;
  std::vector<double> reward_means_;
  nn::RowVector rbar_;            // r at every transition
  rl::SquashedGaussianActor actor_;
  nn::Mlp ema_actor_;             // the EMA "temp actor" of the authors' code
  rl::QEnsemble q_;
  nn::Adam actor_adam_, alpha_adam_;
  std::vector<nn::Adam> q_adam_;
  nn::Vector log_alpha_;          // 1 value
  Rng rng_;
  uint64_t steps_ = 0, iteration_ = 0;
  Losses losses_;
  CurveRecorder curve_;
  std::vector<std::string> curve_columns_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_SPRINQL_SPRINQL_H_
