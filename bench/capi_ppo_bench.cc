// End-to-end training time of an online learner (PPO by default, or
// --algo trpo) against the simulation time inside it, through the C ABI. The task's env is wrapped in a host (callback) env that
// forwards to it and times every reset and step, so "sim" is exactly the
// simulator work of the training run's own steps; "learning" is the rest
// (policy inference, normalization, GAE, the PPO update). A host env means
// num_envs=1 (one env, as RL Zoo's MuJoCo presets use). After training, the
// deterministic policy is evaluated on the task. One JSON line on stdout
// (bench/run_rl_bench.sh collects them into docs/results/rl.md).
//
//   capi_ppo_bench --env SPEC [--algo ppo|trpo] [--seed N] [--label NAME]
//                  [--eval-episodes N] [--config key=value]...
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_main.h"
#include "lfd/lfd.h"

namespace {

using Clock = std::chrono::steady_clock;

using lfd::cpp::check;

struct Timed {
  lfd_env* inner = nullptr;
  double seconds = 0;
  uint64_t steps = 0, resets = 0;
};

int32_t timed_reset(uint64_t seed, float* obs, void* user) {
  Timed* t = static_cast<Timed*>(user);
  const auto a = Clock::now();
  const lfd_status s = lfd_env_reset(t->inner, seed, obs);
  t->seconds += std::chrono::duration<double>(Clock::now() - a).count();
  ++t->resets;
  return s == LFD_OK ? 0 : 1;
}

int32_t timed_step(const float* act, float* obs, float* reward, uint32_t* flags, void* user) {
  Timed* t = static_cast<Timed*>(user);
  const auto a = Clock::now();
  const lfd_status s = lfd_env_step(t->inner, act, obs, reward, flags);
  t->seconds += std::chrono::duration<double>(Clock::now() - a).count();
  ++t->steps;
  return s == LFD_OK ? 0 : 1;
}

int32_t timed_get_state(double* state, void* user) {
  return lfd_env_get_state(static_cast<Timed*>(user)->inner, state) == LFD_OK ? 0 : 1;
}

int32_t timed_set_state(const double* state, float* obs, void* user) {
  return lfd_env_set_state(static_cast<Timed*>(user)->inner, state, obs) == LFD_OK ? 0 : 1;
}

}  // namespace

int bench_main(int argc, char** argv) {
  std::string spec = "mujoco:hopper", label = "ppo", algo = "ppo";
  uint64_t seed = 0;
  uint32_t eval_episodes = 10;
  std::vector<std::pair<std::string, std::string>> config;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--env" && has_value) {
      spec = argv[++i];
    } else if (a == "--algo" && has_value) {
      algo = argv[++i];
    } else if (a == "--seed" && has_value) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--label" && has_value) {
      label = argv[++i];
    } else if (a == "--eval-episodes" && has_value) {
      eval_episodes = static_cast<uint32_t>(std::strtoul(argv[++i], nullptr, 10));
    } else if (a == "--config" && has_value) {
      const std::string kv = argv[++i];
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "capi_ppo_bench: --config expects key=value, got '%s'\n",
                     kv.c_str());
        return 2;
      }
      config.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else {
      std::fprintf(stderr,
                   "usage: capi_ppo_bench --env SPEC [--algo ppo|trpo] [--seed N] [--label NAME] "
                   "[--eval-episodes N] [--config key=value]...\n");
      return 2;
    }
  }

  Timed timed;
  check(lfd_env_create(spec.c_str(), nullptr, &timed.inner), spec.c_str());
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  check(lfd_env_info(timed.inner, &info), "env info");
  std::vector<float> low(info.act_dim), high(info.act_dim);
  if (info.has_bounds) check(lfd_env_action_bounds(timed.inner, low.data(), high.data()), "bounds");
  lfd_env_callbacks cb;
  std::memset(&cb, 0, sizeof cb);
  cb.struct_size = sizeof cb;
  cb.obs_dim = info.obs_dim;
  cb.act_dim = info.act_dim;
  cb.action_kind = info.action_kind;
  cb.n_actions = info.n_actions;
  cb.horizon = info.horizon;
  cb.state_dim = info.state_dim;
  cb.action_low = info.has_bounds ? low.data() : nullptr;
  cb.action_high = info.has_bounds ? high.data() : nullptr;
  cb.name = "timed host env";
  cb.reset = &timed_reset;
  cb.step = &timed_step;
  if (info.state_dim > 0) {
    cb.get_state = &timed_get_state;
    cb.set_state = &timed_set_state;
  }
  lfd_env* host = nullptr;
  check(lfd_env_create_callbacks(&cb, &timed, &host), "callback env");

  lfd_config* cfg = nullptr;
  check(lfd_config_create(&cfg), "config");
  for (const auto& kv : config) check(lfd_config_set(cfg, kv.first.c_str(), kv.second.c_str()),
                                      kv.first.c_str());
  check(lfd_config_set(cfg, "seed", std::to_string(seed).c_str()), "seed");
  lfd_learner* learner = nullptr;
  check(lfd_learner_create(algo.c_str(), cfg, &learner), algo.c_str());
  check(lfd_learner_set_env(learner, host), "set_env");

  const auto start = Clock::now();
  lfd_train_report rep = LFD_TRAIN_REPORT_INIT;
  double next_note = 60;
  do {
    check(lfd_learner_iterate(learner, &rep), "iterate");
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (t >= next_note) {
      std::fprintf(stderr, "capi_ppo_bench: %s seed %llu: %llu steps, %.0f s, return %.1f\n",
                   label.c_str(), static_cast<unsigned long long>(seed),
                   static_cast<unsigned long long>(rep.steps), t, rep.train_return);
      next_note += 60;
    }
  } while (!rep.finished);
  const double total = std::chrono::duration<double>(Clock::now() - start).count();

  lfd_policy* policy = nullptr;
  check(lfd_learner_export_policy(learner, &policy), "export");
  lfd_eval_result ev = LFD_EVAL_RESULT_INIT;
  check(lfd_evaluate(policy, timed.inner, eval_episodes, 1000000, &ev), "evaluate");

  std::printf("{\"label\": \"%s\", \"algo\": \"%s\", \"env\": \"%s\", \"seed\": %llu, \"steps\": %llu, "
              "\"env_steps_timed\": %llu, \"total_s\": %.3f, \"sim_s\": %.3f, "
              "\"learn_s\": %.3f, \"ratio\": %.4f, \"eval_return\": %.3f, \"eval_std\": %.3f, "
              "\"eval_episodes\": %u, \"train_return\": %.3f}\n",
              label.c_str(), algo.c_str(), spec.c_str(), static_cast<unsigned long long>(seed),
              static_cast<unsigned long long>(rep.steps),
              static_cast<unsigned long long>(timed.steps), total, timed.seconds,
              total - timed.seconds, total / timed.seconds, ev.mean_return, ev.std_return,
              ev.episodes, rep.train_return);
  lfd_policy_destroy(policy);
  lfd_learner_destroy(learner);
  lfd_config_destroy(cfg);
  lfd_env_destroy(host);
  lfd_env_destroy(timed.inner);
  return 0;
}
