// `lfd quickstart`: the whole story in one command and no files. Records
// demonstrations of a built-in task at three quality levels with its
// scripted expert (the best with a little noise, the others mostly random
// actions), trains SPRINQL and behavior cloning on all levels, on the best
// level and weighted by SPRINQL's level weights (W-BC), and compares the
// learned policies with the demonstrators.
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "commands.h"
#include "handles.h"
#include "progress_printer.h"
#include "table.h"

namespace lfd::cli {

namespace {

void record_level(lfd_env* env, lfd_dataset* ds, uint32_t episodes, uint64_t seed, int32_t level,
                  float noise, float eps, const std::string& label) {
  lfd_record_options options = LFD_RECORD_OPTIONS_INIT;
  options.episodes = episodes;
  options.seed = seed;
  options.quality_level = level;
  options.noise = noise;
  options.random_prob = eps;
  ProgressPrinter progress(label);
  check(lfd_record(env, nullptr, &options, ds, &ProgressPrinter::callback, &progress));
  progress.complete();
}

lfd_level_info find_level(const lfd_dataset* ds, int32_t level) {
  const struct lfd_dataset_info info = dataset_info(ds);
  for (uint32_t i = 0; i < info.num_levels; ++i) {
    lfd_level_info li = LFD_LEVEL_INFO_INIT;
    check(lfd_dataset_level_at(ds, i, &li));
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
  std::printf("lfd quickstart: learning from demonstrations of mixed quality on %s\n", ei.name);
  std::printf("  obs %u, action %s, horizon %u, seed %llu\n\n", ei.obs_dim,
              space_name(ei.action_kind, ei.act_dim, ei.n_actions).c_str(), ei.horizon,
              static_cast<unsigned long long>(o.seed));
  std::fflush(stdout);

  // Demonstrations at three quality levels, on disjoint seed ranges: a few
  // good ones and many worse ones.
  Dataset demos = make_dataset_for(env.get());
  check(lfd_dataset_set_metadata(demos.get(), "task", ei.name));
  check(lfd_dataset_set_metadata(demos.get(), "generator", "lfd quickstart"));
  check(lfd_dataset_set_metadata(demos.get(), "seed", std::to_string(o.seed).c_str()));
  const uint32_t counts[3] = {o.episodes, 5 * o.episodes, 10 * o.episodes};
  const float noise[3] = {o.noise_good, 0.0f, 0.0f}, eps[3] = {0.0f, o.eps1, o.eps2};
  for (int32_t l = 0; l < 3; ++l)
    record_level(env.get(), demos.get(), counts[l], o.seed + 100000ull * l, l, noise[l], eps[l],
                 "record level " + std::to_string(l));
  lfd_level_info levels[3];
  for (int32_t l = 0; l < 3; ++l) levels[l] = find_level(demos.get(), l);

  // The noise-free expert on the evaluation seeds, as a ceiling.
  const uint64_t eval_seed = o.seed + 1000000;
  Dataset expert = make_dataset_for(env.get());
  record_level(env.get(), expert.get(), o.eval_episodes, eval_seed, 0, 0.0f, 0.0f, "expert");
  const lfd_level_info expert_info = find_level(expert.get(), 0);

  struct Trained {
    lfd_eval_result result = LFD_EVAL_RESULT_INIT;
    std::string steps;
    Policy policy{nullptr};
  };
  auto train_and_eval = [&](const std::string& label, const std::string& algo,
                            const std::vector<std::string>& extra) {
    std::vector<std::string> pairs = {"seed=" + std::to_string(o.seed)};
    pairs.insert(pairs.end(), extra.begin(), extra.end());
    Config cfg = make_config(pairs);
    lfd_learner* raw_learner = nullptr;
    check(lfd_learner_create(algo.c_str(), cfg.get(), &raw_learner));
    Learner learner(raw_learner);
    check(lfd_learner_add_demonstrations(learner.get(), demos.get()));
    {
      ProgressPrinter progress("train " + label);
      check(lfd_learner_train(learner.get(), 0, &ProgressPrinter::callback, &progress));
    }
    lfd_policy* raw_policy = nullptr;
    check(lfd_learner_export_policy(learner.get(), &raw_policy));
    Trained t;
    t.policy = Policy(raw_policy);
    {
      ProgressPrinter progress("eval " + label);
      t.result = evaluate(t.policy.get(), env.get(), o.eval_episodes, eval_seed,
                          &ProgressPrinter::callback, &progress);
      progress.complete();
    }
    t.steps = policy_metadata(t.policy.get(), "train_steps").value_or("?");
    return t;
  };
  const std::string bc_steps = o.steps ? "steps=" + std::to_string(o.steps) : "steps=20000";
  // SPRINQL with small networks and budget, so the command stays quick.
  Trained sprinql = train_and_eval(
      "sprinql", "sprinql",
      {"hidden=64,64", "batch_size=32", "cql_samples=4", "reward_hidden=64", "reward_steps=500",
       "steps=" + std::to_string(o.steps ? o.steps : 3000)});
  const std::string weights = policy_metadata(sprinql.policy.get(), "level_weights").value_or("");
  // W-BC: SPRINQL's weight of each level over its transitions, so that every
  // level counts by its weight, not by its size.
  std::string per_transition;
  {
    const std::vector<std::string> w = split(weights, ',');
    for (size_t l = 0; l < w.size() && l < 3; ++l)
      per_transition += format("%s%.6g", l ? "," : "",
                               std::strtod(w[l].c_str(), nullptr) * 1000.0 /
                                   static_cast<double>(std::max<uint64_t>(1, levels[l].steps)));
  }
  Trained bc = train_and_eval("bc", "bc", {bc_steps});
  Trained bc_e = train_and_eval("bc level 0", "bc", {bc_steps, "levels=0"});
  Trained wbc = train_and_eval("w-bc", "bc", {bc_steps, "level_weights=" + per_transition});

  Table table({"", "demonstrator", "episodes", "success", "return (mean \u00b1 std)", "length"});
  auto level_row = [&table](const std::string& name, const std::string& how,
                            const lfd_level_info& li) {
    table.add_row({name, how, std::to_string(li.episodes), percent(li.success_rate),
                   mean_std(li.mean_return, li.std_return), format("%.1f", li.mean_length)});
  };
  level_row("demonstrator level 0", format("expert, noise %.2f", o.noise_good), levels[0]);
  level_row("demonstrator level 1", format("expert, %.0f%% random", 100 * o.eps1), levels[1]);
  level_row("demonstrator level 2", format("expert, %.0f%% random", 100 * o.eps2), levels[2]);
  level_row("scripted expert", "noise-free", expert_info);
  auto learned_row = [&table](const std::string& name, const std::string& how, const Trained& t) {
    const lfd_eval_result& r = t.result;
    table.add_row({name, how, std::to_string(r.episodes), percent(r.success_rate),
                   mean_std(r.mean_return, r.std_return), format("%.1f", r.mean_length)});
  };
  learned_row("learned: bc", "all levels alike", bc);
  learned_row("learned: bc", "level 0 only", bc_e);
  learned_row("learned: w-bc", "levels weighted", wbc);
  learned_row("learned: sprinql", "ranked levels", sprinql);
  std::printf("%s\n", table.render("  ").c_str());
  // Progress reports are sampled; the snapshots' metadata has the final counts.
  std::printf("  sprinql: %s soft-Q steps after its reference reward; level weights %s\n",
              sprinql.steps.c_str(), weights.c_str());
  std::printf("  bc: %s, %s and %s gradient steps (early stopping on a validation split); w-bc "
              "weighs each level by sprinql's weight\n",
              bc.steps.c_str(), bc_e.steps.c_str(), wbc.steps.c_str());
  std::printf(
      "  demonstrator rows: the recorded dataset; expert and learned rows: %u evaluation "
      "episodes, seeds %llu..%llu\n",
      o.eval_episodes, static_cast<unsigned long long>(eval_seed),
      static_cast<unsigned long long>(eval_seed + o.eval_episodes - 1));
  Policy& policy = sprinql.policy;

  if (o.out.empty()) {
    std::printf("\nSaved nothing (pass --out DIR to keep the demonstrations and the policy).\n");
  } else {
    make_directory(o.out);
    check(lfd_dataset_save(demos.get(), demos_path.c_str()));
    check(lfd_policy_save(policy.get(), policy_path.c_str()));
    std::printf("\nSaved %s (demonstrations) and %s (the sprinql policy).\n", demos_path.c_str(),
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
