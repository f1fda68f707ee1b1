// PPO (Schulman et al., 2017) as an online learner: rollouts on a vector of
// copies of the host's env, GAE, the clipped-surrogate update of rl/ppo.h,
// observation normalization and reward scaling (rl/rollout.h), linear
// learning-rate decay, optionally a policy initialized by behavior cloning on
// the demonstrations (bc_init_*, learners/bc_init.h). See docs/learners/ppo.md.
#ifndef LFD_SDK_LEARNERS_PPO_PPO_H_
#define LFD_SDK_LEARNERS_PPO_PPO_H_

#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "env/vec_env.h"
#include "learners/curve.h"
#include "learners/learner.h"
#include "learners/actor_critic_learner.h"
#include "rl/actor_critic.h"
#include "rl/env_view.h"
#include "rl/ppo_update.h"
#include "rl/rollout.h"

namespace lfd {

// The PPO keys (epochs, minibatch_size, lr, lr_schedule, clip, clip_vf,
// vf_coef, ent_coef, max_grad_norm, target_kl, normalize_advantages), shared
// by ppo and the learners built on its update (irpo).
rl::PpoOptions read_ppo_options(ConfigReader& r, float* lr, bool* lr_linear);

class PpoLearner : public ActorCriticLearner {
 public:
  explicit PpoLearner(const Config& cfg);

  std::string algorithm() const override { return "ppo"; }
  bool replicable() const override { return true; }
  TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) override;

  const rl::PpoStats& last_stats() const { return last_stats_; }

 private:
  void prepare() override;  // the model and collector, then the optimizer (once)
  void describe_optimizer(StateArchive& ar, uint64_t t) override;
  uint64_t optimizer_steps() const override;

  rl::PpoOptions ppo_;
  float lr_ = 3e-4f;
  bool lr_linear_ = true;
  rl::PpoUpdater updater_;
  rl::PpoStats last_stats_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_PPO_PPO_H_
