// PPO (Schulman et al., 2017) as an online learner: rollouts on a vector of
// copies of the host's env, GAE, the clipped-surrogate update of rl/ppo.h,
// observation normalization and reward scaling (rl/rollout.h), linear
// learning-rate decay. See docs/learners/ppo.md.
#ifndef LFD_SDK_LEARNERS_PPO_PPO_H_
#define LFD_SDK_LEARNERS_PPO_PPO_H_

#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "env/vec_env.h"
#include "learners/curve.h"
#include "learners/learner.h"
#include "learners/online.h"
#include "rl/actor_critic.h"
#include "rl/env_view.h"
#include "rl/ppo.h"
#include "rl/rollout.h"

namespace lfd {

class PpoLearner : public Learner {
 public:
  explicit PpoLearner(const Config& cfg);

  std::string algorithm() const override { return "ppo"; }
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

  const rl::PpoStats& last_stats() const { return last_stats_; }
  uint64_t iterations() const { return iteration_; }
  uint32_t steps_per_iteration() const { return set_.num_envs * set_.collector.steps; }

 private:
  void prepare();   // builds model, optimizer, collector from env_ (once)

  // Config.
  Config resolved_;
  OnlineSettings set_;
  rl::PpoOptions ppo_;
  float lr_ = 3e-4f;
  bool lr_linear_ = true;

  // State.
  bool prepared_ = false;
  EnvShape shape_;
  rl::ActorCritic ac_;
  rl::PpoUpdater updater_;
  rl::Collector collector_;
  Rng rng_;
  uint64_t steps_ = 0, iteration_ = 0;
  rl::PpoStats last_stats_;
  double last_return_ = NAN;
  CurveRecorder curve_;

  OnlineEnvs envs_;
  rl::RolloutBuffer buf_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_PPO_PPO_H_
