// TRPO (Schulman et al., 2015) as an online learner, with the settings of
// RLFrame's trpo/mcpo step (SEEDS.md S0): rollouts on a vector of copies of
// the host's env, GAE (advantages not normalized by default), one natural-
// gradient step per rollout under a KL bound (rl/trpo_step.h: conjugate
// gradient over analytic Fisher products, backtracking line search), then a
// critic fit (rl/critic_fit.h: L-BFGS, 25 iterations, history 5, L2 1e-3).
// See docs/learners/trpo.md.
#ifndef LFD_SDK_LEARNERS_TRPO_TRPO_H_
#define LFD_SDK_LEARNERS_TRPO_TRPO_H_

#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "env/vec_env.h"
#include "learners/curve.h"
#include "learners/learner.h"
#include "learners/online.h"
#include "nn/adam.h"
#include "rl/actor_critic.h"
#include "rl/critic_fit.h"
#include "rl/env_view.h"
#include "rl/rollout.h"
#include "rl/trpo_step.h"

namespace lfd {

// The numbers of the last iteration.
struct TrpoIterationStats {
  rl::TrpoStepStats step;
  rl::CriticFitStats critic;
  double entropy = 0.0;  // mean policy entropy on the rollout, after the step
};

class TrpoLearner : public Learner {
 public:
  explicit TrpoLearner(const Config& cfg);

  std::string algorithm() const override { return "trpo"; }
  bool online() const override { return true; }
  void set_env(Env* env) override;
  TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) override;
  uint64_t steps_done() const override { return steps_; }
  bool finished() const override { return steps_ >= set_.total_steps; }
  uint64_t default_budget() const override { return set_.total_steps; }
  bool trained() const override { return iteration_ > 0; }
  PolicySnapshot export_policy() const override;
  LearnerState save_state() const override;
  void load_state(const LearnerState& state) override;

  const TrpoIterationStats& last_stats() const { return last_stats_; }
  uint64_t iterations() const { return iteration_; }
  uint32_t steps_per_iteration() const { return set_.num_envs * set_.collector.steps; }
  const rl::TrpoStepOptions& step_options() const { return step_; }
  // The model and the last rollout (normalized observations), e.g. for
  // tests that measure the KL of a step independently.
  const rl::ActorCritic& model() const { return ac_; }
  const rl::RolloutBuffer& buffer() const { return buf_; }

 private:
  void prepare();    // builds model, critic optimizer, collector from env_ (once)
  rl::PolicyRef policy_ref();

  // Config.
  Config resolved_;
  OnlineSettings set_;
  rl::TrpoStepOptions step_;
  rl::CriticFitOptions critic_;
  bool normalize_advantages_ = false;

  // State.
  bool prepared_ = false;
  EnvShape shape_;
  rl::ActorCritic ac_;
  nn::Adam critic_adam_;  // critic=adam only
  rl::Collector collector_;
  Rng rng_;
  uint64_t steps_ = 0, iteration_ = 0;
  TrpoIterationStats last_stats_;
  double last_return_ = NAN;
  CurveRecorder curve_;

  OnlineEnvs envs_;
  rl::RolloutBuffer buf_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_TRPO_TRPO_H_
