#include "adapter_env.h"

#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "adapter_error.h"

namespace lfd_adapter {

void AdapterEnv::get_state(double*) {
  raise(LFD_E_UNSUPPORTED, "%s has no state access", shape().name.c_str());
}

void AdapterEnv::set_state(const double*, float*) {
  raise(LFD_E_UNSUPPORTED, "%s has no state access", shape().name.c_str());
}

void AdapterEnv::expert_act(const float*, float*) {
  raise(LFD_E_UNSUPPORTED, "%s has no scripted expert", shape().name.c_str());
}

void AdapterEnv::set_goal(const char*, const double*, uint32_t, float*) {
  raise(LFD_E_UNSUPPORTED, "%s has no mapping goals", shape().name.c_str());
}

void AdapterEnv::render(uint32_t, uint32_t, const char*, uint8_t*) {
  raise(LFD_E_UNSUPPORTED, "%s does not render", shape().name.c_str());
}

lfd_status report_current_exception(const char* fn) noexcept {
  try {
    throw;
  } catch (const AdapterError& e) {
    try {
      if (fn == nullptr || *fn == '\0') return lfd_set_error(e.status(), e.what());
      return lfd_set_error(e.status(), (std::string(fn) + ": " + e.what()).c_str());
    } catch (...) {
      return lfd_set_error(e.status(), e.what());
    }
  } catch (const std::bad_alloc&) {
    return lfd_set_error(LFD_E_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return lfd_set_error(LFD_E_INTERNAL, e.what());
  } catch (...) {
    return lfd_set_error(LFD_E_INTERNAL, "unknown internal error in an adapter");
  }
}

namespace {

// The callbacks: `user` is the AdapterEnv. A non-zero return makes liblfd
// fail the call with LFD_E_CALLBACK, quoting the message set here.
struct Holder;
AdapterEnv* self(void* user);
std::mutex& use_mutex(void* user);

// Each callback holds the env's use mutex, so set_env_goal from another
// thread never runs inside a step (it gets LFD_E_BUSY instead).
int32_t cb_reset(uint64_t seed, float* obs, void* user) {
  return exported(nullptr, [&] {
    std::lock_guard<std::mutex> lock(use_mutex(user));
    self(user)->reset(seed, obs);
  });
}

int32_t cb_step(const float* act, float* obs, float* reward, uint32_t* flags, void* user) {
  return exported(nullptr, [&] {
    std::lock_guard<std::mutex> lock(use_mutex(user));
    self(user)->step(act, obs, reward, flags);
  });
}

int32_t cb_get_state(double* state, void* user) {
  return exported(nullptr, [&] {
    std::lock_guard<std::mutex> lock(use_mutex(user));
    self(user)->get_state(state);
  });
}

int32_t cb_set_state(const double* state, float* obs, void* user) {
  return exported(nullptr, [&] {
    std::lock_guard<std::mutex> lock(use_mutex(user));
    self(user)->set_state(state, obs);
  });
}

int32_t cb_expert(const float* obs, float* act, void* user) {
  return exported(nullptr, [&] {
    std::lock_guard<std::mutex> lock(use_mutex(user));
    self(user)->expert_act(obs, act);
  });
}

int32_t cb_render(const char* camera, uint32_t width, uint32_t height, uint8_t* rgb,
                  void* user) {
  return exported(nullptr, [&] { self(user)->render(width, height, camera, rgb); });
}

void cb_destroy(void* user);

// What the callbacks' user pointer holds: the env and the field tables the
// callbacks point into.
struct Holder {
  explicit Holder(std::unique_ptr<AdapterEnv> e) : env(std::move(e)) {
    for (const Field& f : env->shape().fields) {
      names.push_back(f.name.c_str());
      offsets.push_back(f.offset);
      sizes.push_back(f.size);
    }
  }
  std::unique_ptr<AdapterEnv> env;
  std::vector<const char*> names;
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> sizes;
  std::mutex use;
};

// The envs make_env_handle made, by handle, for set_env_goal. An entry
// leaves the table before its env is deleted (cb_destroy), under the lock
// set_env_goal holds while it uses the env.
std::mutex g_envs_mutex;
std::map<const lfd_env*, Holder*>& envs() {
  static auto* t = new std::map<const lfd_env*, Holder*>;
  return *t;
}

AdapterEnv* self(void* user) { return static_cast<Holder*>(user)->env.get(); }
std::mutex& use_mutex(void* user) { return static_cast<Holder*>(user)->use; }
void cb_destroy(void* user) {
  Holder* h = static_cast<Holder*>(user);
  {
    std::lock_guard<std::mutex> lock(g_envs_mutex);
    for (auto it = envs().begin(); it != envs().end(); ++it)
      if (it->second == h) {
        envs().erase(it);
        break;
      }
  }
  delete h;
}

}  // namespace

void* fill_callbacks(std::unique_ptr<AdapterEnv> env, lfd_env_callbacks* cb) {
  auto holder = std::make_unique<Holder>(std::move(env));
  const EnvShape& s = holder->env->shape();
  lfd_env_callbacks c{};
  c.struct_size = sizeof(lfd_env_callbacks);
  c.obs_dim = s.obs_dim;
  c.act_dim = s.act_dim;
  c.action_kind = LFD_SPACE_BOX;
  c.n_actions = 0;
  c.horizon = s.horizon;
  c.state_dim = s.state_dim;
  c.action_low = s.low.empty() ? nullptr : s.low.data();
  c.action_high = s.high.empty() ? nullptr : s.high.data();
  c.name = s.name.c_str();
  c.reset = cb_reset;
  c.step = cb_step;
  c.get_state = s.state_dim > 0 ? cb_get_state : nullptr;
  c.set_state = s.state_dim > 0 ? cb_set_state : nullptr;
  c.destroy = cb_destroy;
  c.num_fields = static_cast<uint32_t>(holder->names.size());
  c.field_names = holder->names.empty() ? nullptr : holder->names.data();
  c.field_offsets = holder->offsets.empty() ? nullptr : holder->offsets.data();
  c.field_sizes = holder->sizes.empty() ? nullptr : holder->sizes.data();
  c.expert_act = s.has_expert ? cb_expert : nullptr;
  c.render = s.has_render ? cb_render : nullptr;
  *cb = c;
  return holder.release();
}

void make_env_handle(std::unique_ptr<AdapterEnv> env, lfd_env** out) {
  if (out == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'out' is NULL");
  lfd_env_callbacks cb;
  void* user = fill_callbacks(std::move(env), &cb);
  lfd_env* handle = nullptr;
  const lfd_status rc = lfd_env_create_callbacks(&cb, user, &handle);
  if (rc != LFD_OK) {
    std::string msg = lfd_last_error();
    cb.destroy(user);
    throw AdapterError(rc, msg);
  }
  try {
    std::lock_guard<std::mutex> lock(g_envs_mutex);
    envs()[handle] = static_cast<Holder*>(user);
  } catch (...) {
    lfd_env_destroy(handle);
    throw;
  }
  *out = handle;
}

void set_env_goal(lfd_env* env, const char* made_by, const char* name, const double* values,
                  uint32_t n, float* obs) {
  if (env == nullptr) raise(LFD_E_INVALID_HANDLE, "argument 'env' is NULL; expected an env");
  {
    std::lock_guard<std::mutex> lock(g_envs_mutex);
    auto it = envs().find(env);
    if (it != envs().end()) {
      Holder* h = it->second;
      std::unique_lock<std::mutex> use(h->use, std::try_to_lock);
      if (!use.owns_lock())
        raise(LFD_E_BUSY, "env '%s' is in use by another call (one thread at a time per handle)",
              h->env->shape().name.c_str());
      h->env->set_goal(name, values, n, obs);
      return;
    }
  }
  // Not ours: a valid env of another kind, or no env at all.
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  const lfd_status rc = lfd_env_info(env, &info);
  if (rc != LFD_OK) throw AdapterError(rc, lfd_last_error());
  raise(LFD_E_UNSUPPORTED, "env '%s' was not made by %s; only its envs have mapping goals",
        info.name, made_by);
}

}  // namespace lfd_adapter
