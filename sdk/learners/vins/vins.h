// VINS (Luo, Xu, Ma, ICLR 2020): a value function trained by TD on the
// demonstrations plus negative sampling, so that it is conservative off the
// demonstrated states; a dynamics model trained with the unsquared l2 loss;
// and the BC policy (the `bc` learner, reused). The exported policy picks,
// among candidates around the BC action, the one whose predicted next state
// has the highest value (vins_shoot.h). docs/learners/vins.md has the keys.
#ifndef LFD_SDK_LEARNERS_VINS_VINS_H_
#define LFD_SDK_LEARNERS_VINS_VINS_H_

#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "data/transitions.h"
#include "learners/bc/bc.h"
#include "learners/curve.h"
#include "learners/learner.h"
#include "policy/vins_shoot.h"
#include "nn/adam.h"
#include "nn/mlp.h"
#include "policy/policy.h"

namespace lfd {

// TD targets without discount: y_i = r_i + (terminal_i ? 0 : V_bar(s'_i)).
// next_v: value inputs of s' (dv x B). Writes B targets.
void vins_td_targets(const nn::Mlp& v_bar, const nn::Matrix& next_v, const float* rew,
                     const uint8_t* terminal, nn::Vector* out);
// Negative-sampling targets: y_i = V_bar(s_i) - lambda ||s_i - s~_i||_2, the
// norm over the value inputs (s_v and s_tilde_v are dv x B).
void vins_ns_targets(const nn::Mlp& v_bar, const nn::Matrix& s_v, const nn::Matrix& s_tilde_v,
                     float lambda, nn::Vector* out);

class VinsLearner : public Learner {
 public:
  explicit VinsLearner(const Config& cfg);

  std::string algorithm() const override { return "vins"; }
  void add_demonstrations(const Dataset& ds) override;
  TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) override;
  // BC gradient steps, then VINS steps (each a value and a model update).
  uint64_t steps_done() const override { return bc_->steps_done() + steps_; }
  bool finished() const override { return bc_->finished() && steps_ >= max_steps_; }
  uint64_t default_budget() const override { return bc_->default_budget() + max_steps_; }
  bool trained() const override { return steps_ > 0; }
  PolicySnapshot export_policy() const override;

  // The networks as trained (normalized inputs and model targets when
  // `normalize` is on; acting_value/acting_model are the raw-unit copies).
  const nn::Mlp& value() const { return v_; }
  const nn::Mlp& model() const { return m_; }
  const VinsShootParams& shoot_params() const { return shoot_; }
  // V on the value coordinates of each raw observation (obs_dim x B).
  nn::Vector value_of(const nn::Matrix& obs) const;
  // --- For VINS+RL (Algorithm 3, learner vins_rl) and the oracle ablation ---
  // Networks as the exported snapshot holds them (raw observation units,
  // the input/output normalization folded in); rebuilt after training.
  const nn::Mlp& acting_value() const;
  const nn::Mlp& acting_model() const;
  // Builds the networks and statistics from the demonstrations (idempotent;
  // iterate() calls it after BC). LFD_E_STATE without demonstrations.
  void ensure_prepared();
  // Appends transitions (e.g. collected online) to the buffer the value and
  // model train on; the normalization statistics stay those of the demos.
  // LFD_E_DIMENSION on a shape mismatch; LFD_E_STATE before ensure_prepared.
  void append_transitions(const Transitions& t);
  size_t buffer_size() const { return data_.size(); }
  // n updates of value, model and target on the buffer (what iterate() does
  // per step), with or without the negative-sampling term (Alg. 3: without).
  void train_value_model(uint64_t n, bool negative_sampling);
  // The induced policy for one raw observation: candidates around the BC
  // action (zero_base = false) or 0; noise from `rng` when given, else seeded
  // from the observation as the snapshot does.
  void act(const float* obs, float* act, bool zero_base, Rng* rng = nullptr) const;
  // The internal BC learner (its snapshot is the BC baseline).
  const BcLearner& bc() const { return *bc_; }

  // Mean losses of the last VINS step (NaN before).
  double last_td_loss() const { return td_loss_; }
  double last_ns_loss() const { return ns_loss_; }
  double last_model_loss() const { return model_loss_; }

 protected:
  void describe_state(StateArchive& ar) override;

 private:
  void resolve_fields();  // LFD_E_CONFIG for unknown or inconsistent fields
  void step(float mu);    // one value, model and target update
  void refresh_acting() const;

  // Config.
  Config bc_cfg_;
  double mu_ = 1.0, lambda_ = 10.0, rho_ = 0.1, tau_ = 0.005;
  uint32_t batch_size_ = 256;
  uint64_t max_steps_ = 2500;
  bool augment_ = true, normalize_ = true;
  std::string value_fields_, model_fields_, perturb_fields_;
  std::vector<uint32_t> value_hidden_, model_hidden_;
  nn::Adam::Options adam_opt_;
  uint64_t seed_ = 0;
  CurveOptions curve_opt_;

  // State.
  std::unique_ptr<BcLearner> bc_;
  // Rows: one per BC epoch (stage 1; evaluations of the BC policy), one per
  // chunk of value and model steps (stage 2; evaluations of VINS's policy).
  CurveRecorder curve_;
  bool prepared_ = false;
  VinsShootParams shoot_;
  std::vector<uint32_t> value_idx_, perturb_idx_;
  std::vector<float> perturb_std_;          // sqrt(rho * variance) per perturbed coordinate
  std::vector<uint32_t> perturb_in_value_;  // position of each perturbed coordinate in value_idx_
  // Normalization (identity when normalize_ is off): value and model inputs
  // x_n = (x - mean) * inv; the model's target is the change * dinv.
  nn::Vector v_mean_, v_inv_, m_mean_, m_inv_, d_inv_;
  uint32_t act_dim_ = 0;
  Transitions data_;
  nn::Mlp v_, v_bar_, m_;
  nn::Adam adam_v_, adam_m_;
  Rng rng_;
  uint64_t steps_ = 0, iteration_ = 0;
  double td_loss_ = NAN, ns_loss_ = NAN, model_loss_ = NAN;
  // Acting copies (raw units) and the BC policy, rebuilt when stale.
  mutable nn::Mlp act_v_, act_m_;
  mutable VinsShootParams act_params_[2];  // shoot_ around BC [0] and around 0 [1]
  mutable uint64_t acting_at_ = UINT64_MAX;
  mutable std::unique_ptr<Policy> bc_policy_;
  // Scratch.
  nn::Matrix xv_, next_v_, sv_, stv_, xm_, tm_, gv_, gm_;
  nn::Vector y_td_, y_ns_;
  std::vector<uint32_t> idx_;
  std::vector<float> rew_;
  std::vector<uint8_t> term_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_VINS_VINS_H_
