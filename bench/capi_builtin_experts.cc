// Quality of the built-in tasks' scripted experts under the recorder's noise
// model: success, return and length per noise level, through lfd_record.
// Writes a markdown table to stdout; bench/run_builtin_experts.sh puts it in
// docs/results/builtin_experts.md.
#include <cstdio>
#include <cstdlib>

#include "bench_main.h"
#include "lfd/lfd.h"

using lfd::cpp::check;

int bench_main(int, char**) {
  const char* envs[] = {"builtin:point_reach", "builtin:mountain_car",
                        "builtin:mountain_car?actions=continuous", "builtin:pendulum"};
  const float noises[] = {0.0f, 0.1f, 0.3f, 0.5f, 1.0f};
  const unsigned episodes = 200;
  std::printf("| env | noise | episodes | success | mean return ± std | mean length |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const char* spec : envs) {
    lfd_env* env;
    check(lfd_env_create(spec, nullptr, &env), spec);
    struct lfd_env_info info = LFD_ENV_INFO_INIT;
    check(lfd_env_info(env, &info), "info");
    for (float noise : noises) {
      lfd_dataset* ds;
      if (info.action_kind == LFD_SPACE_DISCRETE)
        check(lfd_dataset_create_discrete(info.obs_dim, info.n_actions, &ds), "dataset");
      else
        check(lfd_dataset_create(info.obs_dim, info.act_dim, &ds), "dataset");
      lfd_record_options opt = LFD_RECORD_OPTIONS_INIT;
      opt.episodes = episodes;
      opt.seed = 1000;
      opt.noise = noise;
      check(lfd_record(env, nullptr, &opt, ds, nullptr, nullptr), "record");
      lfd_level_info li = LFD_LEVEL_INFO_INIT;
      check(lfd_dataset_level_info(ds, 0, &li), "level");
      std::printf("| %s | %.1f | %llu | %.1f%% | %.1f ± %.1f | %.1f |\n", spec, noise,
                  static_cast<unsigned long long>(li.episodes), 100.0 * li.success_rate,
                  li.mean_return, li.std_return, li.mean_length);
      lfd_dataset_destroy(ds);
    }
    lfd_env_destroy(env);
  }
  return 0;
}
