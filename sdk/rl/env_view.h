// An Env that forwards to another, not-owned Env, so a host's env (given to
// a learner by lfd_learner_set_env and owned by the host) can be env 0 of a
// VecEnv that owns its envs. The target can be swapped between calls (hosts
// bind their env only for the duration of a training call).
#ifndef LFD_SDK_RL_ENV_VIEW_H_
#define LFD_SDK_RL_ENV_VIEW_H_

#include "env/env.h"

namespace lfd::rl {

class EnvView : public Env {
 public:
  // Throws LFD_E_INVALID_ARGUMENT for a NULL target.
  explicit EnvView(Env* target);
  // The new target must have the same dimensions (LFD_E_DIMENSION); NULL
  // detaches (every call then fails with LFD_E_STATE).
  void set_target(Env* target);
  Env* target() const { return target_; }

 protected:
  void do_reset(uint64_t seed, float* obs) override;
  StepResult do_step(const float* act, float* obs) override;
  void do_expert_act(const float* obs, float* act) override;
  void do_get_state(double* state) override;
  void do_set_state(const double* state, float* obs) override;

 private:
  Env& get() const;
  Env* target_ = nullptr;
};

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_ENV_VIEW_H_
