// Returns of simple policies on every adapter task, through the C ABI:
// uniform random actions, zero actions, and (where the task has one) its
// scripted expert under the recorder's Gaussian action noise (lfd_record).
// Prints markdown tables; bench/run_adapter_tasks.sh writes them to
// docs/results/adapter_tasks.md.
//
//   capi_task_stats [--episodes N] [PREFIX...]     (default prefixes: mujoco bullet)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_main.h"
#include "lfd/lfd.h"

namespace {

using lfd::cpp::check;

struct Stats {
  double mean = 0, std = 0, min = 0, max = 0, length = 0, success = 0;
};

// Runs `episodes` episodes with actions from `policy` (random or zero).
Stats run(lfd_env* env, const struct lfd_env_info& info, bool random, uint32_t episodes) {
  std::vector<float> obs(info.obs_dim), act(info.act_dim, 0.0f);
  std::vector<float> low(info.act_dim, -1.0f), high(info.act_dim, 1.0f);
  if (info.has_bounds) check(lfd_env_action_bounds(env, low.data(), high.data()), "bounds");
  uint32_t x = 2024;
  std::vector<double> returns;
  double steps = 0, successes = 0;
  for (uint32_t e = 0; e < episodes; ++e) {
    check(lfd_env_reset(env, 1000 + e, obs.data()), "reset");
    double ret = 0;
    uint32_t flags = 0;
    while (!(flags & (LFD_END_TERMINATED | LFD_END_TRUNCATED))) {
      for (uint32_t i = 0; i < info.act_dim; ++i) {
        x = x * 1664525u + 1013904223u;
        const float u = static_cast<float>(x >> 8) / static_cast<float>(1u << 24);
        act[i] = random ? low[i] + (high[i] - low[i]) * u : 0.0f;
      }
      float r = 0;
      check(lfd_env_step(env, act.data(), obs.data(), &r, &flags), "step");
      ret += r;
      steps += 1;
    }
    if (flags & LFD_END_SUCCESS) successes += 1;
    returns.push_back(ret);
  }
  Stats s;
  s.min = s.max = returns[0];
  for (double r : returns) {
    s.mean += r / returns.size();
    s.min = std::fmin(s.min, r);
    s.max = std::fmax(s.max, r);
  }
  for (double r : returns) s.std += (r - s.mean) * (r - s.mean) / returns.size();
  s.std = std::sqrt(s.std);
  s.length = steps / episodes;
  s.success = successes / episodes;
  return s;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < text.size()) {
    size_t j = text.find(',', i);
    if (j == std::string::npos) j = text.size();
    out.push_back(text.substr(i, j - i));
    i = j + 1;
  }
  return out;
}

}  // namespace

int bench_main(int argc, char** argv) {
  uint32_t episodes = 50;
  std::vector<std::string> prefixes;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--episodes") == 0 && i + 1 < argc)
      episodes = static_cast<uint32_t>(std::atoi(argv[++i]));
    else
      prefixes.push_back(argv[i]);
  }
  if (prefixes.empty()) prefixes = {"mujoco", "bullet"};
  size_t len = 0;
  lfd_env_list(nullptr, 0, &len);
  std::string list(len + 1, '\0');
  check(lfd_env_list(&list[0], list.size(), &len), "env list");
  list.resize(len);
  std::vector<std::string> specs;
  for (const std::string& s : split(list))
    for (const std::string& p : prefixes)
      if (s.compare(0, p.size() + 1, p + ":") == 0) specs.push_back(s);

  std::printf("### Random and zero actions (%u episodes each, reset seeds 1000..%u)\n\n", episodes,
              1000 + episodes - 1);
  std::printf("| task | random: return mean ± std | min..max | length | success "
              "| zero: return mean ± std | length | success |\n|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> with_expert;
  for (const std::string& spec : specs) {
    lfd_env* env = nullptr;
    check(lfd_env_create(spec.c_str(), nullptr, &env), spec.c_str());
    struct lfd_env_info info = LFD_ENV_INFO_INIT;
    check(lfd_env_info(env, &info), "info");
    const Stats r = run(env, info, true, episodes);
    const Stats z = run(env, info, false, episodes);
    std::printf("| `%s` | %.1f ± %.1f | %.1f..%.1f | %.0f | %.0f%% | %.1f ± %.1f | %.0f | %.0f%% |\n",
                spec.c_str(), r.mean, r.std, r.min, r.max, r.length, 100 * r.success, z.mean,
                z.std, z.length, 100 * z.success);
    std::fflush(stdout);
    if (info.has_expert) with_expert.push_back(spec);
    lfd_env_destroy(env);
  }

  const float noises[] = {0.0f, 0.1f, 0.2f, 0.5f};
  std::printf("\n### Scripted experts under action noise (`lfd_record`, %u episodes per cell)\n\n",
              2 * episodes);
  std::printf("Noise σ = noise × half the action range, Gaussian, clipped to the bounds. Each cell: "
              "success rate, mean return ± std.\n\n");
  std::printf("| task | noise 0 | noise 0.1 | noise 0.2 | noise 0.5 |\n|---|---|---|---|---|\n");
  for (const std::string& spec : with_expert) {
    lfd_env* env = nullptr;
    check(lfd_env_create(spec.c_str(), nullptr, &env), spec.c_str());
    struct lfd_env_info info = LFD_ENV_INFO_INIT;
    check(lfd_env_info(env, &info), "info");
    std::printf("| `%s` |", spec.c_str());
    for (float noise : noises) {
      lfd_dataset* ds = nullptr;
      check(lfd_dataset_create(info.obs_dim, info.act_dim, &ds), "dataset");
      lfd_record_options opt = LFD_RECORD_OPTIONS_INIT;
      opt.episodes = 2 * episodes;
      opt.seed = 5000;
      opt.noise = noise;
      check(lfd_record(env, nullptr, &opt, ds, nullptr, nullptr), "record");
      lfd_level_info li = LFD_LEVEL_INFO_INIT;
      check(lfd_dataset_level_info(ds, 0, &li), "level info");
      std::printf(" %.0f%%, %.1f ± %.1f |", 100 * li.success_rate, li.mean_return,
                  li.std_return);
      lfd_dataset_destroy(ds);
    }
    std::printf("\n");
    std::fflush(stdout);
    lfd_env_destroy(env);
  }
  return 0;
}
