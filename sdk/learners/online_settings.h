// The config keys every actor-critic online learner shares (ppo, trpo and the
// methods built on them), read once.
#ifndef LFD_SDK_LEARNERS_ONLINE_SETTINGS_H_
#define LFD_SDK_LEARNERS_ONLINE_SETTINGS_H_

#include <cstdint>

#include "core/config.h"
#include "learners/bc_init.h"
#include "learners/curve.h"
#include "rl/actor_critic.h"
#include "rl/rollout.h"

namespace lfd {

struct OnlineSettings {
  uint32_t num_envs = 1, num_threads = 1;
  rl::ActorCriticSpec net;          // obs_dim / act_space filled from the env later
  rl::CollectorOptions collector;   // steps, gamma, seed filled from the keys below
  float gamma = 0.99f, lambda = 0.95f;
  uint64_t total_steps = 1000000;
  uint64_t seed = 0;
  CurveOptions curve;
  BcInitOptions bc_init;            // steps 0 = no initialization from demonstrations
};

// Reads num_envs, num_threads, steps_per_rollout, gamma, lambda, hidden,
// activation, log_std_init, ortho_init, normalize_obs, normalize_reward
// (default `normalize_reward_default`), obs_clip, reward_clip, steps, seed,
// the curve keys and the bc_init keys (docs/learners/ppo.md lists them). Call after the
// learner's own keys and before r.finish(); then check_online_settings.
// With bc_defaults (a learner whose BC is its own phase): the bc_init keys
// with those defaults, and the likelihood ones (read_bc_init_options).
OnlineSettings read_online_settings(ConfigReader& r, bool normalize_reward_default,
                                    const BcInitOptions* bc_defaults = nullptr);
// LFD_E_CONFIG when num_threads > num_envs.
void check_online_settings(const OnlineSettings& s, const char* owner);

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_ONLINE_SETTINGS_H_
