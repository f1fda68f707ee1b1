#include "env/callback_env.h"

#include <cmath>
#include <cstring>

#include "core/error.h"

namespace lfd {

namespace {

constexpr uint32_t kMaxDim = 65536;
constexpr uint32_t kMaxStateDim = 1u << 24;

class CallbackEnv : public Env {
 public:
  CallbackEnv(EnvSpec spec, const lfd_env_callbacks& cb, void* user)
      : Env(std::move(spec)), cb_(cb), user_(user) {}
  CallbackEnv(const CallbackEnv&) = delete;
  CallbackEnv& operator=(const CallbackEnv&) = delete;

  ~CallbackEnv() override {
    // Called once and never throws out of a destructor.
    if (cb_.destroy != nullptr) {
      try {
        cb_.destroy(user_);
      } catch (...) {
      }
    }
  }

 protected:
  void do_reset(uint64_t seed, float* obs) override {
    check("reset", [&] { return cb_.reset(seed, obs, user_); });
  }

  StepResult do_step(const float* act, float* obs) override {
    float reward = 0.0f;
    uint32_t flags = 0;
    check("step", [&] { return cb_.step(act, obs, &reward, &flags, user_); });
    // Env::step drops unknown flag bits and completes partial ones.
    StepResult r;
    r.reward = reward;
    r.end_flags = flags;
    return r;
  }

  void do_get_state(double* state) override {
    check("get_state", [&] { return cb_.get_state(state, user_); });
  }

  void do_set_state(const double* state, float* obs) override {
    check("set_state", [&] { return cb_.set_state(state, obs, user_); });
  }

 private:
  template <typename F>
  void check(const char* which, F&& call) {
    int32_t rc;
    try {
      rc = call();
    } catch (...) {
      fail(LFD_E_CALLBACK,
           "env callback '%s' of '%s' threw a C++ exception; callbacks must return a non-zero "
           "status instead", which, spec_.name.c_str());
    }
    if (rc != 0)
      fail(LFD_E_CALLBACK, "env callback '%s' of '%s' returned %d", which, spec_.name.c_str(),
           static_cast<int>(rc));
  }

  lfd_env_callbacks cb_;
  void* user_;
};

void check_bounds(const float* b, uint32_t n, const char* field) {
  for (uint32_t i = 0; i < n; ++i)
    if (!std::isfinite(b[i]))
      fail(LFD_E_INVALID_ARGUMENT, "cb->%s[%u] is %s; bounds must be finite", field, i,
           std::isnan(b[i]) ? "NaN" : "infinite");
}

}  // namespace

std::unique_ptr<Env> make_callback_env(const lfd_env_callbacks& in, void* user) {
  if (in.struct_size < sizeof(lfd_env_callbacks))
    fail(LFD_E_INVALID_ARGUMENT,
         "cb->struct_size is %u; expected at least %zu (sizeof(lfd_env_callbacks))",
         in.struct_size, sizeof(lfd_env_callbacks));
  // A larger struct_size comes from a newer header: only the fields known
  // here are read.
  lfd_env_callbacks cb;
  std::memcpy(&cb, &in, sizeof cb);
  if (cb.reset == nullptr) fail(LFD_E_INVALID_ARGUMENT, "cb->reset is NULL; it is required");
  if (cb.step == nullptr) fail(LFD_E_INVALID_ARGUMENT, "cb->step is NULL; it is required");
  if (cb.obs_dim < 1 || cb.obs_dim > kMaxDim)
    fail(LFD_E_INVALID_ARGUMENT, "cb->obs_dim is %u; expected 1..%u", cb.obs_dim, kMaxDim);
  if (cb.action_kind == LFD_SPACE_DISCRETE) {
    if (cb.act_dim != 1)
      fail(LFD_E_INVALID_ARGUMENT, "cb->act_dim is %u; discrete actions need act_dim 1",
           cb.act_dim);
    if (cb.n_actions < 2 || cb.n_actions > kMaxDim)
      fail(LFD_E_INVALID_ARGUMENT, "cb->n_actions is %u; discrete actions need 2..%u",
           cb.n_actions, kMaxDim);
    if (cb.action_low != nullptr || cb.action_high != nullptr)
      fail(LFD_E_INVALID_ARGUMENT,
           "cb->action_low/action_high must be NULL for discrete actions");
  } else if (cb.action_kind == LFD_SPACE_BOX) {
    if (cb.act_dim < 1 || cb.act_dim > kMaxDim)
      fail(LFD_E_INVALID_ARGUMENT, "cb->act_dim is %u; expected 1..%u", cb.act_dim, kMaxDim);
    if (cb.n_actions != 0)
      fail(LFD_E_INVALID_ARGUMENT, "cb->n_actions is %u; box actions need 0", cb.n_actions);
    if ((cb.action_low == nullptr) != (cb.action_high == nullptr))
      fail(LFD_E_INVALID_ARGUMENT, "cb->%s is NULL but cb->%s is not; give both bounds or none",
           cb.action_low == nullptr ? "action_low" : "action_high",
           cb.action_low == nullptr ? "action_high" : "action_low");
  } else {
    fail(LFD_E_INVALID_ARGUMENT,
         "cb->action_kind is %u; expected LFD_SPACE_BOX (0) or LFD_SPACE_DISCRETE (1)",
         cb.action_kind);
  }

  EnvSpec spec;
  if (cb.name != nullptr) {
    const size_t len = std::strlen(cb.name);
    if (len == 0 || len >= LFD_NAME_MAX)
      fail(LFD_E_INVALID_ARGUMENT, "cb->name has %zu bytes; expected 1..%d (or NULL)", len,
           LFD_NAME_MAX - 1);
    spec.name.assign(cb.name, len);
  } else {
    spec.name = "callback";
  }
  spec.obs_dim = cb.obs_dim;
  if (cb.action_kind == LFD_SPACE_DISCRETE) {
    spec.act_space = ActionSpace::discrete(cb.n_actions);
  } else if (cb.action_low != nullptr) {
    check_bounds(cb.action_low, cb.act_dim, "action_low");
    check_bounds(cb.action_high, cb.act_dim, "action_high");
    for (uint32_t i = 0; i < cb.act_dim; ++i)
      if (cb.action_low[i] > cb.action_high[i])
        fail(LFD_E_INVALID_ARGUMENT, "cb->action_low[%u] = %g is above cb->action_high[%u] = %g",
             i, static_cast<double>(cb.action_low[i]), i,
             static_cast<double>(cb.action_high[i]));
    spec.act_space =
        ActionSpace::box(cb.act_dim, std::vector<float>(cb.action_low, cb.action_low + cb.act_dim),
                         std::vector<float>(cb.action_high, cb.action_high + cb.act_dim));
  } else {
    spec.act_space = ActionSpace::box(cb.act_dim);
  }
  spec.horizon = cb.horizon;
  const bool has_state = cb.get_state != nullptr && cb.set_state != nullptr && cb.state_dim > 0;
  if (has_state && cb.state_dim > kMaxStateDim)
    fail(LFD_E_INVALID_ARGUMENT, "cb->state_dim is %u; expected at most %u", cb.state_dim,
         kMaxStateDim);
  spec.state_dim = has_state ? cb.state_dim : 0;
  spec.has_expert = false;
  // The env keeps its own copies; the host's arrays may go away.
  cb.action_low = cb.action_high = nullptr;
  cb.name = nullptr;
  return std::make_unique<CallbackEnv>(std::move(spec), cb, user);
}

}  // namespace lfd
