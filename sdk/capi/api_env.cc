// lfd_env_*.
#define LFD_EXPERIMENTAL_API  // lfd_env_render
#include <cmath>

#include "capi/objects.h"
#include "env/callback_env.h"

using namespace lfd;
using namespace lfd::capi;

namespace {

Handle<EnvObject> env_rw(lfd_env* env) {
  return lookup<EnvObject>(env, Kind::kEnv, Access::kExclusive, "env");
}
Handle<EnvObject> env_ro(const lfd_env* env) {
  return lookup<EnvObject>(env, Kind::kEnv, Access::kShared, "env");
}
// Outputs are written only on success: envs write into the handle's own
// staging first (objects.h says why it is not shared).
float* staging(EnvObject& o) {
  o.staging.resize(o.env->spec().obs_dim);
  return o.staging.data();
}

lfd_env* wrap(std::unique_ptr<Env> e) {
  std::unique_ptr<EnvObject> o(new EnvObject());
  o->env = std::move(e);
  lfd_env* h = reinterpret_cast<lfd_env*>(register_typed(Kind::kEnv, o.get()));
  o.release();
  return h;
}

}  // namespace

struct lfd_env_info lfd::capi::env_info_of(const Env& env) {
  const EnvSpec& s = env.spec();
  struct lfd_env_info r {};
  r.obs_dim = s.obs_dim;
  r.act_dim = s.act_space.dim;
  r.action_kind = s.act_space.kind;
  r.n_actions = s.act_space.n;
  r.horizon = s.horizon;
  r.has_bounds = s.act_space.bounded() ? 1 : 0;
  r.has_expert = s.has_expert ? 1 : 0;
  r.state_dim = s.state_dim;
  r.num_fields = static_cast<uint32_t>(s.fields.size());
  std::snprintf(r.name, sizeof r.name, "%s", s.name.c_str());
  return r;
}

extern "C" {

LFD_API lfd_status lfd_env_create(const char* spec, const lfd_config* cfg, lfd_env** out) {
  return guard("lfd_env_create", [&] {
    require_arg(spec, "spec");
    require_arg(out, "out");
    *out = wrap(make_env(spec, config_of(cfg)));
  });
}

LFD_API lfd_status lfd_env_create_callbacks(const lfd_env_callbacks* cb, void* user,
                                            lfd_env** out) {
  return guard("lfd_env_create_callbacks", [&] {
    require_arg(cb, "cb");
    require_arg(out, "out");
    *out = wrap(make_callback_env(*cb, user));
  });
}

LFD_API lfd_status lfd_env_reset(lfd_env* env, uint64_t seed, float* obs_out) {
  return guard("lfd_env_reset", [&] {
    auto h = env_rw(env);
    require_arg(obs_out, "obs_out");
    float* tmp = staging(*h);
    h->env->reset(seed, tmp);
    std::copy(tmp, tmp + h->env->spec().obs_dim, obs_out);
  });
}

LFD_API lfd_status lfd_env_step(lfd_env* env, const float* act, float* obs_out,
                                float* reward_out, uint32_t* end_flags_out) {
  return guard("lfd_env_step", [&] {
    auto h = env_rw(env);
    require_arg(act, "act");
    require_arg(obs_out, "obs_out");
    require_arg(reward_out, "reward_out");
    require_arg(end_flags_out, "end_flags_out");
    float* tmp = staging(*h);
    const StepResult r = h->env->step(act, tmp);
    std::copy(tmp, tmp + h->env->spec().obs_dim, obs_out);
    *reward_out = r.reward;
    *end_flags_out = r.end_flags;
  });
}

LFD_API lfd_status lfd_env_info(const lfd_env* env, struct lfd_env_info* out) {
  return guard("lfd_env_info", [&] {
    auto h = env_ro(env);
    require_out(out, "out");
    write_out(out, env_info_of(*h->env));
  });
}

LFD_API lfd_status lfd_env_action_bounds(const lfd_env* env, float* low_out, float* high_out) {
  return guard("lfd_env_action_bounds", [&] {
    auto h = env_ro(env);
    require_arg(low_out, "low_out");
    require_arg(high_out, "high_out");
    const ActionSpace& as = h->env->spec().act_space;
    if (as.is_discrete())
      fail(LFD_E_UNSUPPORTED, "env '%s' has discrete actions, which have no bounds",
           h->env->spec().name.c_str());
    for (uint32_t i = 0; i < as.dim; ++i) {
      low_out[i] = as.low.size() == as.dim ? as.low[i] : -INFINITY;
      high_out[i] = as.high.size() == as.dim ? as.high[i] : INFINITY;
    }
  });
}

LFD_API lfd_status lfd_env_field(const lfd_env* env, uint32_t index, char* name_out,
                                 uint32_t* offset_out, uint32_t* size_out) {
  return guard("lfd_env_field", [&] {
    auto h = env_ro(env);
    copy_field_out(h->env->spec().fields, index, "env '" + h->env->spec().name + "'", name_out,
                   offset_out, size_out);
  });
}

LFD_API lfd_status lfd_env_field_at(const lfd_env* env, uint32_t index, char* name,
                                    size_t capacity, size_t* length_out, uint32_t* offset_out,
                                    uint32_t* size_out) {
  return guard("lfd_env_field_at", [&] {
    auto h = env_ro(env);
    copy_field_at(h->env->spec().fields, index, name, capacity, length_out, offset_out,
                  size_out);
  });
}

LFD_API lfd_status lfd_env_expert_act(lfd_env* env, const float* obs, float* act_out) {
  return guard("lfd_env_expert_act", [&] {
    auto h = env_rw(env);
    require_arg(obs, "obs");
    require_arg(act_out, "act_out");
    require_finite(obs, h->env->spec().obs_dim, "obs");
    std::vector<float> a(h->env->spec().act_space.dim);
    h->env->expert_act(obs, a.data());
    std::copy(a.begin(), a.end(), act_out);
  });
}

LFD_API lfd_status lfd_env_get_state(lfd_env* env, double* state_out) {
  return guard("lfd_env_get_state", [&] {
    auto h = env_rw(env);
    require_arg(state_out, "state_out");
    std::vector<double> s(h->env->spec().state_dim);
    h->env->get_state(s.data());
    std::copy(s.begin(), s.end(), state_out);
  });
}

LFD_API lfd_status lfd_env_set_state(lfd_env* env, const double* state, float* obs_out) {
  return guard("lfd_env_set_state", [&] {
    auto h = env_rw(env);
    require_arg(state, "state");
    require_arg(obs_out, "obs_out");
    const uint32_t n = h->env->spec().state_dim;
    for (uint32_t i = 0; i < n; ++i)
      if (!std::isfinite(state[i]))
        fail(LFD_E_NUMERIC, "state[%u] is not finite", i);
    std::vector<float> o(h->env->spec().obs_dim);
    h->env->set_state(state, o.data());
    std::copy(o.begin(), o.end(), obs_out);
  });
}

LFD_API lfd_status lfd_env_render(lfd_env* env, uint32_t width, uint32_t height,
                                  const char* camera, uint8_t* rgb_out) {
  return guard("lfd_env_render", [&] {
    auto h = env_rw(env);
    require_arg(rgb_out, "rgb_out");
    if (width < 1 || width > LFD_RENDER_MAX_SIZE)
      fail(LFD_E_INVALID_ARGUMENT, "width is %u; expected 1..%d (LFD_RENDER_MAX_SIZE)", width,
           LFD_RENDER_MAX_SIZE);
    if (height < 1 || height > LFD_RENDER_MAX_SIZE)
      fail(LFD_E_INVALID_ARGUMENT, "height is %u; expected 1..%d (LFD_RENDER_MAX_SIZE)", height,
           LFD_RENDER_MAX_SIZE);
    // Outputs only on success: the env draws into a buffer of this call.
    std::vector<uint8_t> pixels(size_t{width} * height * 3);
    h->env->render(width, height, camera != nullptr && *camera != '\0' ? camera : nullptr,
                   pixels.data());
    std::copy(pixels.begin(), pixels.end(), rgb_out);
  });
}

LFD_API lfd_status lfd_env_list(char* buf, size_t capacity, size_t* length_out) {
  return guard("lfd_env_list", [&] {
    std::string names;
    for (const auto& n : env_names()) names += (names.empty() ? "" : ",") + n;
    copy_string_out(names, buf, capacity, length_out, BufferProtocol::kLegacy);
  });
}

LFD_API lfd_status lfd_env_spec_at(uint32_t index, char* buf, size_t capacity,
                                   size_t* length_out) {
  return guard("lfd_env_spec_at", [&] {
    const std::vector<std::string> names = env_names();
    require_list_index(index, names.size());
    copy_string_out(names[index], buf, capacity, length_out);
  });
}

LFD_API lfd_status lfd_env_describe(const char* spec, char* buf, size_t capacity,
                                    size_t* length_out) {
  return guard("lfd_env_describe", [&] {
    require_arg(spec, "spec");
    copy_string_out(describe_env(spec), buf, capacity, length_out, BufferProtocol::kLegacy);
  });
}

LFD_API lfd_status lfd_env_description(const char* spec, char* buf, size_t capacity,
                                       size_t* length_out) {
  return guard("lfd_env_description", [&] {
    require_arg(spec, "spec");
    copy_string_out(describe_env(spec), buf, capacity, length_out);
  });
}

LFD_API lfd_status lfd_env_destroy(lfd_env* env) {
  return guard("lfd_env_destroy", [&] {
    destroy(reinterpret_cast<uintptr_t>(env), Kind::kEnv, "env");
  });
}

}  // extern "C"
