#include "rl/env_view.h"

#include "core/error.h"

namespace lfd::rl {

namespace {
EnvSpec spec_of(Env* target) {
  if (target == nullptr) fail(LFD_E_INVALID_ARGUMENT, "EnvView: target env is NULL");
  return target->spec();
}
}  // namespace

EnvView::EnvView(Env* target) : Env(spec_of(target)), target_(target) {}

void EnvView::set_target(Env* target) {
  if (target != nullptr) {
    const EnvSpec& s = target->spec();
    if (s.obs_dim != spec_.obs_dim || !s.act_space.compatible(spec_.act_space) ||
        s.state_dim != spec_.state_dim)
      fail(LFD_E_DIMENSION, "env '%s' (%u observation values, %s actions, state_dim %u) "
           "differs from env '%s' (%u, %s, %u) this learner was trained on", s.name.c_str(),
           s.obs_dim, s.act_space.describe().c_str(), s.state_dim, spec_.name.c_str(),
           spec_.obs_dim, spec_.act_space.describe().c_str(), spec_.state_dim);
  }
  target_ = target;
}

Env& EnvView::get() const {
  if (target_ == nullptr)
    fail(LFD_E_STATE, "the learner's env is not bound; call lfd_learner_set_env first");
  return *target_;
}

void EnvView::do_reset(uint64_t seed, float* obs) { get().reset(seed, obs); }
StepResult EnvView::do_step(const float* act, float* obs) { return get().step(act, obs); }
void EnvView::do_expert_act(const float* obs, float* act) { get().expert_act(obs, act); }
void EnvView::do_get_state(double* state) { get().get_state(state); }
void EnvView::do_set_state(const double* state, float* obs) { get().set_state(state, obs); }

}  // namespace lfd::rl
