// `lfd quickstart`: the whole story in one command and no files. Records
// demonstrations of a built-in task at two quality levels with its scripted
// expert, trains behavior cloning on the mix, and compares the learned
// policy with its demonstrators.
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "commands.h"
#include "handles.h"
#include "progress_printer.h"
#include "table.h"

namespace lfd::cli {

namespace {

void record_level(lfd_env* env, lfd_dataset* ds, uint32_t episodes, uint64_t seed, int32_t level,
                  float noise, const std::string& label) {
  lfd_record_options options = LFD_RECORD_OPTIONS_INIT;
  options.episodes = episodes;
  options.seed = seed;
  options.quality_level = level;
  options.noise = noise;
  ProgressPrinter progress(label);
  check(lfd_record(env, nullptr, &options, ds, &ProgressPrinter::callback, &progress));
  progress.complete();
}

lfd_level_info find_level(const lfd_dataset* ds, int32_t level) {
  const struct lfd_dataset_info info = dataset_info(ds);
  for (uint32_t i = 0; i < info.num_levels; ++i) {
    lfd_level_info li = LFD_LEVEL_INFO_INIT;
    check(lfd_dataset_level_info(ds, i, &li));
    if (li.level == level) return li;
  }
  throw Failure(LFD_E_INTERNAL, format("the recorded dataset has no quality level %d", level));
}

void make_directory(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST) {
    throw Failure(LFD_E_IO, "cannot create directory '" + dir + "': " + std::strerror(errno));
  }
}

}  // namespace

int run_quickstart(const QuickstartOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  Env env = make_env(o.env);
  const struct lfd_env_info ei = env_info(env.get());
  if (!ei.has_expert) {
    throw Failure(LFD_E_UNSUPPORTED,
                  "env '" + std::string(ei.name) + "' has no scripted expert to demonstrate with");
  }
  if (o.episodes == 0 || o.eval_episodes == 0) {
    throw UsageError("--episodes and --eval-episodes must be at least 1");
  }
  std::string demos_path, policy_path;
  if (!o.out.empty()) {
    demos_path = o.out + "/demos.lfdd";
    policy_path = o.out + "/policy.lfdp";
    check_can_write(demos_path, o.force);
    check_can_write(policy_path, o.force);
  }
  std::printf("lfd quickstart: behavior cloning from imperfect demonstrations of %s\n", ei.name);
  std::printf("  obs %u, action %s, horizon %u, seed %llu\n\n", ei.obs_dim,
              space_name(ei.action_kind, ei.act_dim, ei.n_actions).c_str(), ei.horizon,
              static_cast<unsigned long long>(o.seed));
  std::fflush(stdout);

  // Demonstrations at two quality levels, on disjoint seed ranges.
  Dataset demos = make_dataset_for(env.get());
  check(lfd_dataset_set_metadata(demos.get(), "task", ei.name));
  check(lfd_dataset_set_metadata(demos.get(), "generator", "lfd quickstart"));
  check(lfd_dataset_set_metadata(demos.get(), "seed", std::to_string(o.seed).c_str()));
  record_level(env.get(), demos.get(), o.episodes, o.seed, 0, o.noise_good, "record level 0");
  record_level(env.get(), demos.get(), o.episodes, o.seed + 100000, 1, o.noise_bad,
               "record level 1");
  const lfd_level_info level0 = find_level(demos.get(), 0);
  const lfd_level_info level1 = find_level(demos.get(), 1);

  // The noise-free expert on the evaluation seeds, as a ceiling.
  const uint64_t eval_seed = o.seed + 1000000;
  Dataset expert = make_dataset_for(env.get());
  record_level(env.get(), expert.get(), o.eval_episodes, eval_seed, 0, 0.0f, "expert");
  const lfd_level_info expert_info = find_level(expert.get(), 0);

  // Behavior cloning on both levels together, as a naive learner would, and
  // W-BC: the same with the worse level down-weighted by its quality label.
  struct Trained {
    lfd_eval_result result = LFD_EVAL_RESULT_INIT;
    std::string steps;
  };
  auto train_and_eval = [&](const std::string& label, const std::string& extra) {
    std::vector<std::string> pairs = {"seed=" + std::to_string(o.seed), "batch_size=64"};
    if (!extra.empty()) pairs.push_back(extra);
    Config cfg = make_config(pairs);
    lfd_learner* raw_learner = nullptr;
    check(lfd_learner_create("bc", cfg.get(), &raw_learner));
    Learner learner(raw_learner);
    check(lfd_learner_add_demonstrations(learner.get(), demos.get()));
    check(lfd_learner_set_env(learner.get(), env.get()));
    {
      ProgressPrinter progress("train " + label);
      check(lfd_learner_train(learner.get(), o.steps, &ProgressPrinter::callback, &progress));
    }
    lfd_policy* raw_policy = nullptr;
    check(lfd_learner_export_policy(learner.get(), &raw_policy));
    Policy trained_policy(raw_policy);
    Trained t;
    {
      ProgressPrinter progress("eval " + label);
      check(lfd_evaluate_with_progress(trained_policy.get(), env.get(), o.eval_episodes,
                                       eval_seed, &t.result, &ProgressPrinter::callback,
                                       &progress));
      progress.complete();
    }
    t.steps = policy_metadata(trained_policy.get(), "train_steps").value_or("?");
    return std::make_pair(t, std::move(trained_policy));
  };
  auto bc = train_and_eval("bc", "");
  auto wbc = train_and_eval("w-bc", "level_weights=1,0.05");
  const lfd_eval_result& result = bc.first.result;
  Policy& policy = wbc.second;

  Table table({"", "noise", "episodes", "success", "return (mean \u00b1 std)", "length"});
  auto level_row = [&table](const std::string& name, float noise, const lfd_level_info& li) {
    table.add_row({name, format("%.2f", noise), std::to_string(li.episodes),
                   percent(li.success_rate), mean_std(li.mean_return, li.std_return),
                   format("%.1f", li.mean_length)});
  };
  level_row("demonstrator level 0", o.noise_good, level0);
  level_row("demonstrator level 1", o.noise_bad, level1);
  level_row("scripted expert", 0.0f, expert_info);
  table.add_row({"learned: bc", "-", std::to_string(result.episodes),
                 percent(result.success_rate), mean_std(result.mean_return, result.std_return),
                 format("%.1f", result.mean_length)});
  const lfd_eval_result& wr = wbc.first.result;
  table.add_row({"learned: w-bc", "-", std::to_string(wr.episodes), percent(wr.success_rate),
                 mean_std(wr.mean_return, wr.std_return), format("%.1f", wr.mean_length)});
  std::printf("%s\n", table.render("  ").c_str());
  // Progress reports are sampled; the snapshot's metadata has the final count.
  std::printf("  bc: %s gradient steps on all %llu demonstrations of both levels, weighted alike\n",
              bc.first.steps.c_str(),
              static_cast<unsigned long long>(level0.episodes + level1.episodes));
  std::printf("  w-bc: %s gradient steps, level 1 weighted 0.05 (bc's level_weights=1,0.05)\n",
              wbc.first.steps.c_str());
  std::printf(
      "  demonstrator rows: the recorded dataset; expert and learned rows: %u evaluation "
      "episodes, seeds %llu..%llu\n",
      o.eval_episodes, static_cast<unsigned long long>(eval_seed),
      static_cast<unsigned long long>(eval_seed + o.eval_episodes - 1));

  if (o.out.empty()) {
    std::printf("\nSaved nothing (pass --out DIR to keep the demonstrations and the policy).\n");
  } else {
    make_directory(o.out);
    check(lfd_dataset_save(demos.get(), demos_path.c_str()));
    check(lfd_policy_save(policy.get(), policy_path.c_str()));
    std::printf("\nSaved %s (demonstrations) and %s (the w-bc policy).\n", demos_path.c_str(),
                policy_path.c_str());
    std::printf("Try: lfd info %s; lfd eval --policy %s --env %s\n", demos_path.c_str(),
                policy_path.c_str(), ei.name);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("Done in %.1f s.\n", seconds);
  return 0;
}

}  // namespace lfd::cli
