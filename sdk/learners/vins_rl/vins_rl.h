// VINS+RL (Luo, Xu, Ma, ICLR 2020, Algorithm 3): VINS (learners/vins) trained
// on the demonstrations, then stages of interaction. Each stage collects
// `stage_steps` env steps with the induced policy (shooting around 0, or
// around the BC action), appends them to the buffer that still holds the
// demonstrations, and runs `inner_updates` TD (without negative sampling),
// model and target updates. docs/learners/vins_rl.md has the keys.
#ifndef LFD_SDK_LEARNERS_VINS_RL_VINS_RL_H_
#define LFD_SDK_LEARNERS_VINS_RL_VINS_RL_H_

#include <cmath>
#include <memory>
#include <string>

#include "core/rng.h"
#include "data/transitions.h"
#include "learners/curve.h"
#include "learners/learner.h"
#include "learners/vins/vins.h"

namespace lfd {

class VinsRlLearner : public Learner {
 public:
  // LFD_E_CONFIG for unknown or out-of-range keys (also the inner vins_* keys).
  explicit VinsRlLearner(const Config& cfg);

  std::string algorithm() const override { return "vins_rl"; }
  bool online() const override { return true; }
  void add_demonstrations(const Dataset& ds) override;
  // LFD_E_DIMENSION when the env's observations or actions do not fit the
  // demonstrations.
  void set_env(Env* env) override;
  // Until the inner VINS has finished: one iteration of it (BC, then VINS
  // steps). Afterwards: one stage (a stage is never split by the budget).
  // LFD_E_STATE without an env or demonstrations.
  TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) override;
  // Units: the inner VINS's gradient steps (BC + VINS) until it finishes,
  // then those plus the env steps of the RL stages.
  uint64_t steps_done() const override;
  bool finished() const override;
  uint64_t default_budget() const override;
  bool trained() const override { return vins_->trained() || stages_ > 0; }
  // The inner VINS's snapshot (value and model as after the last stage),
  // algorithm "vins_rl", acting with `option`.
  PolicySnapshot export_policy() const override;

  const VinsLearner& vins() const { return *vins_; }
  uint64_t env_steps() const { return env_steps_; }
  uint64_t stages() const { return stages_; }
  // Transitions collected online so far (the buffer is the demos' plus these).
  const Transitions& collected() const { return collected_; }
  // Mean return and success fraction of the episodes that ended in the last
  // stage (NaN when none did).
  double last_return() const { return last_return_; }
  double last_success() const { return last_success_; }
  // Mean TD (without negative sampling) and model losses of the last
  // stage's updates (NaN before).
  double last_td_loss() const { return td_loss_; }
  double last_model_loss() const { return model_loss_; }

 protected:
  void describe_state(StateArchive& ar) override;

 private:
  void check_env(const Env& env) const;
  TrainReport stage(ProgressReporter& progress);

  // Config.
  Config vins_cfg_;
  uint64_t total_steps_ = 100000, seed_ = 0;
  uint32_t stage_steps_ = 2000, inner_updates_ = 1000;
  bool zero_base_ = true;
  CurveOptions curve_opt_;

  // State.
  std::unique_ptr<VinsLearner> vins_;
  Transitions collected_;
  Rng rng_;
  bool offline_done_ = false;
  uint64_t offline_steps_ = 0;  // the inner VINS's steps when the first stage began
  uint64_t env_steps_ = 0, stages_ = 0, episodes_ = 0, iteration_ = 0;
  double last_return_ = NAN, last_success_ = NAN, td_loss_ = NAN, model_loss_ = NAN;
  CurveRecorder curve_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_VINS_RL_VINS_RL_H_
