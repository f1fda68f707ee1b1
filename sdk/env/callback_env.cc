#include "env/callback_env.h"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/thread_error.h"
#include "core/versioned_struct.h"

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

  std::unique_ptr<Env> clone() override {
    if (cb_.clone == nullptr) return nullptr;
    void* copy = nullptr;
    check("clone", [&] { return cb_.clone(user_, &copy); });
    return std::make_unique<CallbackEnv>(spec_, cb_, copy);
  }

  void render(uint32_t width, uint32_t height, const char* camera, uint8_t* rgb) override {
    if (cb_.render == nullptr) return Env::render(width, height, camera, rgb);
    // The statuses a renderer reports as what they are (lfd.h, render).
    check("render", [&] { return cb_.render(camera, width, height, rgb, user_); },
          {LFD_E_UNSUPPORTED, LFD_E_NOT_FOUND, LFD_E_OUT_OF_MEMORY});
  }

  void do_expert_act(const float* obs, float* act) override {
    if (cb_.expert_act == nullptr) Env::do_expert_act(obs, act);
    check("expert_act", [&] { return cb_.expert_act(obs, act, user_); });
  }

 private:
  // Runs a callback: a non-zero return is LFD_E_CALLBACK, or, when it is one
  // of `passed`, that status, with the message the callback left.
  template <typename F>
  void check(const char* which, F&& call, std::initializer_list<lfd_status> passed = {}) {
    int32_t rc;
    // A callback may leave its reason with lfd_set_error before failing.
    clear_thread_error();
    try {
      rc = call();
    } catch (...) {
      fail(LFD_E_CALLBACK,
           "env callback '%s' of '%s' threw a C++ exception; callbacks must return a non-zero "
           "status instead", which, spec_.name.c_str());
    }
    if (rc != 0) {
      const std::string reason = thread_error();
      for (lfd_status p : passed)
        if (rc == p)
          fail(p, "env '%s': %s", spec_.name.c_str(),
               reason.empty() ? "the render callback gave no message" : reason.c_str());
      if (reason.empty())
        fail(LFD_E_CALLBACK, "env callback '%s' of '%s' returned %d", which, spec_.name.c_str(),
             static_cast<int>(rc));
      fail(LFD_E_CALLBACK, "env callback '%s' of '%s' returned %d: %s", which,
           spec_.name.c_str(), static_cast<int>(rc), reason.c_str());
    }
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

// The named observation fields of cb (checked: names 1..LFD_NAME_MAX-1
// bytes, distinct, each field inside obs_dim).
std::vector<ObsField> read_fields(const lfd_env_callbacks& cb) {
  std::vector<ObsField> fields;
  if (cb.num_fields == 0) return fields;
  if (cb.num_fields > cb.obs_dim)
    fail(LFD_E_INVALID_ARGUMENT, "cb->num_fields is %u; expected at most obs_dim = %u",
         cb.num_fields, cb.obs_dim);
  if (cb.field_names == nullptr || cb.field_offsets == nullptr || cb.field_sizes == nullptr)
    fail(LFD_E_INVALID_ARGUMENT,
         "cb->num_fields is %u but field_names, field_offsets or field_sizes is NULL",
         cb.num_fields);
  for (uint32_t i = 0; i < cb.num_fields; ++i) {
    const char* name = cb.field_names[i];
    const size_t len = name == nullptr ? 0 : std::strlen(name);
    if (len == 0 || len >= LFD_NAME_MAX)
      fail(LFD_E_INVALID_ARGUMENT, "cb->field_names[%u] has %zu bytes; expected 1..%d", i, len,
           LFD_NAME_MAX - 1);
    const uint64_t end = uint64_t{cb.field_offsets[i]} + cb.field_sizes[i];
    if (cb.field_sizes[i] == 0 || end > cb.obs_dim)
      fail(LFD_E_INVALID_ARGUMENT,
           "field '%s' covers [%u, %llu) of the observation; expected a non-empty range inside "
           "obs_dim = %u",
           name, cb.field_offsets[i], static_cast<unsigned long long>(end), cb.obs_dim);
    for (const ObsField& f : fields)
      if (f.name == name) fail(LFD_E_INVALID_ARGUMENT, "field '%s' is given twice", name);
    fields.push_back(ObsField{std::string(name, len), cb.field_offsets[i], cb.field_sizes[i]});
  }
  return fields;
}

}  // namespace

std::unique_ptr<Env> make_callback_env(const lfd_env_callbacks& in, void* user) {
  // A smaller struct_size comes from the 1.0 header (the later fields stay
  // zero); a larger one from a newer header: only the fields known here are
  // read.
  lfd_env_callbacks cb = read_versioned(in, LFD_ENV_CALLBACKS_V1_SIZE, lfd_env_callbacks{}, "cb");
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
  spec.has_expert = cb.expert_act != nullptr;
  spec.fields = read_fields(cb);
  // The env keeps its own copies; the host's arrays may go away.
  cb.action_low = cb.action_high = nullptr;
  cb.name = nullptr;
  cb.field_names = nullptr;
  cb.field_offsets = cb.field_sizes = nullptr;
  return std::make_unique<CallbackEnv>(std::move(spec), cb, user);
}

}  // namespace lfd
