// TRPO (Schulman et al., 2015) as an online learner, with the settings of
// RLFrame's trpo/mcpo step (SEEDS.md S0): rollouts on a vector of copies of
// the host's env, GAE (advantages not normalized by default), one natural-
// gradient step per rollout under a KL bound (rl/trpo_step.h: conjugate
// gradient over analytic Fisher products, backtracking line search), then a
// critic fit (rl/critic_fit.h: L-BFGS, 25 iterations, history 5, L2 1e-3);
// optionally a policy initialized by behavior cloning on the demonstrations
// (bc_init_*, learners/bc_init.h). See docs/learners/trpo.md.
#ifndef LFD_SDK_LEARNERS_TRPO_TRPO_H_
#define LFD_SDK_LEARNERS_TRPO_TRPO_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "env/vec_env.h"
#include "learners/curve.h"
#include "learners/learner.h"
#include "learners/actor_critic_learner.h"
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

class TrpoLearner : public ActorCriticLearner {
 public:
  explicit TrpoLearner(const Config& cfg);

  std::string algorithm() const override { return "trpo"; }
  // Data parallel (docs/scaleout.md); learners built on it say for themselves.
  bool replicable() const override { return true; }
  TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) override;

  const TrpoIterationStats& last_stats() const { return last_stats_; }
  const rl::TrpoStepOptions& step_options() const { return step_; }

 protected:
  // For a learner built on TRPO's iteration (softguide): owner for messages,
  // then read_trpo_config after its own keys.
  explicit TrpoLearner(const char* owner) : ActorCriticLearner(owner) {}
  // The trpo keys and the shared ones (finishes r); the curve gets
  // extra_columns after trpo's.
  void read_trpo_config(ConfigReader& r, uint64_t rng_salt,
                        const std::vector<std::string>& extra_columns);
  // The policy update of an iteration on the rollout (advantages in batch;
  // the policy at theta_old): TRPO's step by default.
  virtual rl::TrpoStepStats policy_step(const rl::PolicyRef& p, const rl::SurrogateBatch& batch);
  // After the rollout and its advantages, before the step: a learner that
  // reshapes the rewards (POfD) changes buf_ and recomputes the advantages.
  virtual void shape_rollout() {}
  // Called before each iteration: what puts back the learner's own state
  // that shape_rollout and policy_step change, should the iteration fail
  // (iterate restores the model, collector, RNG and critic optimizer itself).
  // Empty: nothing of its own.
  virtual std::function<void()> own_state_restorer() { return {}; }
  // The values of the extra curve columns for the iteration just done.
  virtual std::vector<double> extra_curve_values() const { return {}; }
  rl::PolicyRef policy_ref();

  rl::TrpoStepOptions step_;

 private:
  void prepare() override;  // the model and collector, then the critic optimizer (once)
  void describe_optimizer(StateArchive& ar, uint64_t t) override;
  uint64_t optimizer_steps() const override;

  rl::CriticFitOptions critic_;
  bool normalize_advantages_ = false;
  nn::Adam critic_adam_;  // critic=adam only
  TrpoIterationStats last_stats_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_TRPO_TRPO_H_
