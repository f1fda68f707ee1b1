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
#include "learners/learner.h"
#include "learners/vins/vins_shoot.h"
#include "nn/adam.h"
#include "nn/mlp.h"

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
  LearnerState save_state() const override;
  void load_state(const LearnerState& state) override;

  // For tests and hosts: the networks as trained (raw observation coordinates).
  const nn::Mlp& value() const { return v_; }
  const nn::Mlp& model() const { return m_; }
  const VinsShootParams& shoot_params() const { return shoot_; }
  // V on the value coordinates of each raw observation (obs_dim x B).
  nn::Vector value_of(const nn::Matrix& obs) const;
  // Mean losses of the last VINS step (NaN before).
  double last_td_loss() const { return td_loss_; }
  double last_ns_loss() const { return ns_loss_; }
  double last_model_loss() const { return model_loss_; }

 private:
  void resolve_fields();  // LFD_E_CONFIG for unknown or inconsistent fields
  void prepare();
  void step();  // one value, model and target update

  // Config.
  Config resolved_, bc_cfg_;
  double mu_ = 1.0, lambda_ = 10.0, rho_ = 0.1, tau_ = 0.005;
  uint32_t batch_size_ = 256;
  uint64_t max_steps_ = 20000;
  bool augment_ = true;
  std::string value_fields_, model_fields_, perturb_fields_;
  std::vector<uint32_t> value_hidden_, model_hidden_;
  nn::Adam::Options adam_opt_;
  uint64_t seed_ = 0;

  // State.
  std::unique_ptr<BcLearner> bc_;
  bool prepared_ = false;
  VinsShootParams shoot_;
  std::vector<uint32_t> value_idx_, perturb_idx_;
  std::vector<float> perturb_std_;          // sqrt(rho * variance) per perturbed coordinate
  std::vector<uint32_t> perturb_in_value_;  // position of each perturbed coordinate in value_idx_
  uint32_t act_dim_ = 0;
  Transitions data_;
  nn::Mlp v_, v_bar_, m_;
  nn::Adam adam_v_, adam_m_;
  Rng rng_;
  uint64_t steps_ = 0, iteration_ = 0;
  double td_loss_ = NAN, ns_loss_ = NAN, model_loss_ = NAN;
  // Scratch.
  nn::Matrix xv_, next_v_, sv_, stv_, xm_, tm_, gv_, gm_;
  nn::Vector y_td_, y_ns_;
  std::vector<uint32_t> idx_;
  std::vector<float> rew_;
  std::vector<uint8_t> term_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_VINS_VINS_H_
