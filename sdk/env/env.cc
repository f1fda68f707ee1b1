#include "env/env.h"

#include <cmath>

#include "core/error.h"

namespace lfd {

namespace {

constexpr uint32_t kEndsEpisode = LFD_END_TERMINATED | LFD_END_TRUNCATED;
constexpr uint32_t kKnownFlags =
    LFD_END_TERMINATED | LFD_END_TRUNCATED | LFD_END_SUCCESS | LFD_END_SIM_FAILURE;

void require_pointer(const void* p, const char* what, const std::string& env) {
  if (p == nullptr) fail(LFD_E_INVALID_ARGUMENT, "%s is NULL (env '%s')", what, env.c_str());
}

}  // namespace

void Env::reset(uint64_t seed, float* obs) {
  require_pointer(obs, "obs", spec_.name);
  // A reset that fails leaves no usable episode (a host simulator may be
  // half-way through its own reset), so the env must be reset again.
  active_ = false;
  step_failed_ = false;
  t_ = 0;
  do_reset(seed, obs);
  for (uint32_t i = 0; i < spec_.obs_dim; ++i)
    if (!std::isfinite(obs[i]))
      fail(LFD_E_NUMERIC, "env '%s' produced a non-finite observation at reset (obs[%u] is %s, "
           "seed %llu)", spec_.name.c_str(), i, std::isnan(obs[i]) ? "NaN" : "infinite",
           static_cast<unsigned long long>(seed));
  active_ = true;
  has_state_ = true;
}

StepResult Env::step(const float* act, float* obs) {
  require_pointer(act, "act", spec_.name);
  require_pointer(obs, "obs", spec_.name);
  if (!active_) {
    if (!has_state_) fail(LFD_E_STATE, "env '%s' must be reset before step", spec_.name.c_str());
    if (step_failed_)
      fail(LFD_E_STATE, "env '%s': the episode's last step failed; call reset",
           spec_.name.c_str());
    fail(LFD_E_STATE, "env '%s': episode has ended; call reset", spec_.name.c_str());
  }
  const ActionSpace& space = spec_.act_space;
  space.validate_action(act, "act");
  // The task sees a clipped copy; the buffer is sized once, not per step.
  if (act_buf_.size() != space.dim) act_buf_.resize(space.dim);
  for (uint32_t i = 0; i < space.dim; ++i) act_buf_[i] = act[i];
  space.clip(act_buf_.data());

  StepResult r;
  try {
    r = do_step(act_buf_.data(), obs);
  } catch (...) {
    // A step that failed (a simulator error, a host callback's non-zero
    // status) leaves no episode to continue: the next step is LFD_E_STATE
    // until a reset.
    active_ = false;
    step_failed_ = true;
    throw;
  }
  bool bad_obs = false;
  for (uint32_t i = 0; i < spec_.obs_dim; ++i) {
    if (!std::isfinite(obs[i])) {
      // Keep NaN/Inf out of datasets and learners; the flags tell the step
      // is not a normal transition.
      obs[i] = 0.0f;
      bad_obs = true;
    }
  }
  if (bad_obs || !std::isfinite(r.reward)) {
    r.reward = 0.0f;
    r.end_flags = (r.end_flags & ~(LFD_END_TERMINATED | LFD_END_SUCCESS)) | LFD_END_TRUNCATED |
                  LFD_END_SIM_FAILURE;
  }
  // Normalized so that flags != 0 exactly when the episode ended: unknown
  // bits dropped (a newer host may know more), a failure is a cut, and a
  // success reported alone is a terminal state.
  r.end_flags &= kKnownFlags;
  if (r.end_flags & LFD_END_SIM_FAILURE) r.end_flags |= LFD_END_TRUNCATED;
  if ((r.end_flags & LFD_END_SUCCESS) && !(r.end_flags & kEndsEpisode))
    r.end_flags |= LFD_END_TERMINATED;
  ++t_;
  // A terminal state is a true end; the horizon cut applies only otherwise.
  if (spec_.horizon != 0 && t_ >= spec_.horizon && !(r.end_flags & LFD_END_TERMINATED))
    r.end_flags |= LFD_END_TRUNCATED;
  if (r.end_flags & kEndsEpisode) active_ = false;
  return r;
}

void Env::expert_act(const float* obs, float* act) {
  require_pointer(obs, "obs", spec_.name);
  require_pointer(act, "act", spec_.name);
  require_finite(obs, spec_.obs_dim, "obs");
  do_expert_act(obs, act);
  // The expert is host code: its actions are checked like any host number.
  for (uint32_t i = 0; i < spec_.act_space.dim; ++i)
    if (!std::isfinite(act[i]))
      fail(LFD_E_NUMERIC, "env '%s': the scripted expert produced a non-finite action (act[%u] "
           "is %s)", spec_.name.c_str(), i, std::isnan(act[i]) ? "NaN" : "infinite");
}

void Env::get_state(double* state) {
  if (spec_.state_dim == 0)
    fail(LFD_E_UNSUPPORTED, "env '%s' does not support get_state/set_state",
         spec_.name.c_str());
  require_pointer(state, "state", spec_.name);
  if (!has_state_)
    fail(LFD_E_STATE, "env '%s' must be reset before get_state", spec_.name.c_str());
  do_get_state(state);
  for (uint32_t i = 0; i < spec_.state_dim; ++i)
    if (!std::isfinite(state[i]))
      fail(LFD_E_NUMERIC, "env '%s': get_state produced a non-finite value (state[%u] is %s)",
           spec_.name.c_str(), i, std::isnan(state[i]) ? "NaN" : "infinite");
}

void Env::continue_episode_at(uint32_t t) {
  if (!active_)
    fail(LFD_E_STATE, "env '%s' has no active episode to continue", spec_.name.c_str());
  if (spec_.horizon > 0 && t >= spec_.horizon)
    fail(LFD_E_INVALID_ARGUMENT, "env '%s': an episode cannot continue at step %u of a %u-step "
         "horizon", spec_.name.c_str(), t, spec_.horizon);
  t_ = t;
}

void Env::set_state(const double* state, float* obs) {
  if (spec_.state_dim == 0)
    fail(LFD_E_UNSUPPORTED, "env '%s' does not support get_state/set_state",
         spec_.name.c_str());
  require_pointer(state, "state", spec_.name);
  require_pointer(obs, "obs", spec_.name);
  for (uint32_t i = 0; i < spec_.state_dim; ++i)
    if (!std::isfinite(state[i]))
      fail(LFD_E_NUMERIC, "state[%u] is %s; all values must be finite (env '%s')", i,
           std::isnan(state[i]) ? "NaN" : "infinite", spec_.name.c_str());
  const uint32_t old_t = t_;
  t_ = 0;
  try {
    do_set_state(state, obs);
  } catch (...) {
    t_ = old_t;
    throw;
  }
  step_failed_ = false;
  for (uint32_t i = 0; i < spec_.obs_dim; ++i)
    if (!std::isfinite(obs[i])) {
      active_ = false;
      fail(LFD_E_NUMERIC, "env '%s' produced a non-finite observation in set_state "
           "(obs[%u])", spec_.name.c_str(), i);
    }
  active_ = true;
  has_state_ = true;
}

void Env::render(uint32_t, uint32_t, const char*, uint8_t*) {
  fail(LFD_E_UNSUPPORTED,
       "env '%s' does not render; the envs that render are MuJoCo's (mujoco:* tasks, "
       "lfd_mujoco_env_create_from_file, lfd_mujoco_env_attach) and host envs whose "
       "lfd_env_callbacks.render is set",
       spec_.name.c_str());
}

void Env::do_expert_act(const float*, float*) {
  fail(LFD_E_UNSUPPORTED, "env '%s' has no scripted expert", spec_.name.c_str());
}

void Env::do_get_state(double*) {
  fail(LFD_E_UNSUPPORTED, "env '%s' does not support get_state", spec_.name.c_str());
}

void Env::do_set_state(const double*, float*) {
  fail(LFD_E_UNSUPPORTED, "env '%s' does not support set_state", spec_.name.c_str());
}

}  // namespace lfd
