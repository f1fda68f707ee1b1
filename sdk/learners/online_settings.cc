#include "learners/online_settings.h"

#include "core/error.h"

namespace lfd {

OnlineSettings read_online_settings(ConfigReader& r, bool normalize_reward_default,
                                    const BcInitOptions* bc_defaults) {
  OnlineSettings s;
  s.num_envs = static_cast<uint32_t>(r.get_int("num_envs", 1, 1, 4096));
  s.num_threads = static_cast<uint32_t>(r.get_int("num_threads", 1, 1, 256));
  s.collector.steps = static_cast<uint32_t>(r.get_int("steps_per_rollout", 2048, 1, 1 << 20));
  s.gamma = static_cast<float>(r.get_double("gamma", 0.99, 0.0, 1.0));
  s.lambda = static_cast<float>(r.get_double("lambda", 0.95, 0.0, 1.0));
  s.net.hidden.clear();
  for (int64_t h : r.get_int_list("hidden", {64, 64}, 1, 8192))
    s.net.hidden.push_back(static_cast<uint32_t>(h));
  s.net.activation =
      r.get_choice("activation", "tanh", {"tanh", "relu"}) == "tanh" ? Activation::kTanh
                                                                       : Activation::kRelu;
  s.net.log_std_init = static_cast<float>(r.get_double("log_std_init", 0.0, -20.0, 2.0));
  s.net.ortho_init = r.get_bool("ortho_init", true);
  s.collector.normalize_obs = r.get_bool("normalize_obs", true);
  s.collector.normalize_reward = r.get_bool("normalize_reward", normalize_reward_default);
  s.collector.obs_clip = r.get_double("obs_clip", 10.0, 1e-3, 1e6);
  s.collector.reward_clip = r.get_double("reward_clip", 10.0, 1e-3, 1e6);
  s.total_steps = static_cast<uint64_t>(r.get_int("steps", 1000000, 1, int64_t{1} << 50));
  s.seed = static_cast<uint64_t>(r.get_int("seed", 0, 0, INT64_MAX));
  s.curve = read_curve_options(r);
  s.bc_init = bc_defaults ? read_bc_init_options(r, *bc_defaults, true) : read_bc_init_options(r);
  s.collector.gamma = s.gamma;
  s.collector.seed = s.seed;
  return s;
}

void check_online_settings(const OnlineSettings& s, const char* owner) {
  if (s.num_threads > s.num_envs)
    fail(LFD_E_CONFIG, "%s: 'num_threads' (%u) must not exceed 'num_envs' (%u)", owner,
         s.num_threads, s.num_envs);
}

}  // namespace lfd
