// lfd_vec_env_*.
#include <algorithm>
#include <thread>

#include "capi/objects.h"
#include "env/vec_env.h"

using namespace lfd;
using namespace lfd::capi;

namespace {

constexpr uint32_t kMaxEnvs = 4096;

Handle<VecEnvObject> venv_rw(lfd_vec_env* v) {
  return lookup<VecEnvObject>(v, Kind::kVecEnv, Access::kExclusive, "venv");
}
// Outputs are written only on success: the vector env writes into the handle's
// own staging first (objects.h says why it is not shared).

}  // namespace

extern "C" {

LFD_API lfd_status lfd_vec_env_create(const char* spec, const lfd_config* cfg, uint32_t num_envs,
                                      uint32_t num_threads, lfd_vec_env** out) {
  return guard("lfd_vec_env_create", [&] {
    require_arg(spec, "spec");
    require_arg(out, "out");
    if (num_envs < 1 || num_envs > kMaxEnvs)
      fail(LFD_E_INVALID_ARGUMENT, "num_envs is %u; expected 1..%u", num_envs, kMaxEnvs);
    if (num_threads > kMaxEnvs)
      fail(LFD_E_INVALID_ARGUMENT, "num_threads is %u; expected 0 (one per core) .. %u",
           num_threads, kMaxEnvs);
    if (num_threads == 0) num_threads = std::max(1u, std::thread::hardware_concurrency());
    num_threads = std::min(num_threads, num_envs);
    const Config c = config_of(cfg);
    std::vector<std::unique_ptr<Env>> envs;
    for (uint32_t i = 0; i < num_envs; ++i) envs.push_back(make_env(spec, c));
    auto v = std::make_unique<VecEnvObject>();
    v->venv = std::make_unique<VecEnv>(std::move(envs), num_threads);
    *out = reinterpret_cast<lfd_vec_env*>(register_typed(Kind::kVecEnv, v.get()));
    v.release();
  });
}

LFD_API lfd_status lfd_vec_env_reset(lfd_vec_env* venv, uint64_t seed, float* obs_out) {
  return guard("lfd_vec_env_reset", [&] {
    auto h = venv_rw(venv);
    require_arg(obs_out, "obs_out");
    VecEnv& v = *h->venv;
    const size_t n = size_t{v.size()} * v.spec().obs_dim;
    std::vector<float>& obs = h->obs;
    obs.resize(n);
    v.reset(seed, obs.data());
    std::copy(obs.begin(), obs.begin() + n, obs_out);
  });
}

LFD_API lfd_status lfd_vec_env_step(lfd_vec_env* venv, const float* act, float* obs_out,
                                    float* reward_out, uint32_t* end_flags_out,
                                    float* final_obs_out) {
  return guard("lfd_vec_env_step", [&] {
    auto h = venv_rw(venv);
    require_arg(act, "act");
    require_arg(obs_out, "obs_out");
    require_arg(reward_out, "reward_out");
    require_arg(end_flags_out, "end_flags_out");
    VecEnv& v = *h->venv;
    const uint32_t n = v.size();
    const size_t no = size_t{n} * v.spec().obs_dim;
    std::vector<float>& obs = h->obs;
    std::vector<float>& fin = h->final_obs;
    std::vector<uint32_t>& flags = h->flags;
    obs.resize(no + n);
    fin.resize(no);
    flags.resize(n);
    float* rew = obs.data() + no;
    v.step(act, obs.data(), rew, flags.data(), final_obs_out ? fin.data() : nullptr);
    std::copy(obs.begin(), obs.begin() + no, obs_out);
    std::copy(rew, rew + n, reward_out);
    std::copy(flags.begin(), flags.begin() + n, end_flags_out);
    if (final_obs_out) {
      const uint32_t od = v.spec().obs_dim;
      for (uint32_t i = 0; i < n; ++i)
        if (flags[i] & (LFD_END_TERMINATED | LFD_END_TRUNCATED))
          std::copy(fin.begin() + size_t{i} * od, fin.begin() + size_t{i + 1} * od,
                    final_obs_out + size_t{i} * od);
    }
  });
}

LFD_API lfd_status lfd_vec_env_info(const lfd_vec_env* venv, struct lfd_env_info* out,
                                    uint32_t* num_envs_out) {
  return guard("lfd_vec_env_info", [&] {
    auto h = lookup<VecEnvObject>(venv, Kind::kVecEnv, Access::kShared, "venv");
    require_out(out, "out");
    write_out(out, env_info_of(h->venv->env(0)));
    if (num_envs_out) *num_envs_out = h->venv->size();
  });
}

LFD_API lfd_status lfd_vec_env_destroy(lfd_vec_env* venv) {
  return guard("lfd_vec_env_destroy", [&] {
    destroy(reinterpret_cast<uintptr_t>(venv), Kind::kVecEnv, "venv");
  });
}

}  // extern "C"
