// `lfd train`: fit a learner to demonstration files and save the policy
// (and optionally a checkpoint to resume from).
#include <chrono>
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "handles.h"
#include "progress_printer.h"
#include "table.h"

namespace lfd::cli {

int run_train(const TrainOptions& o) {
  if (o.demos.empty() && o.resume.empty() && o.env.empty()) {
    throw UsageError(
        "give --demos FILE (offline learners), --env SPEC (online learners) or --resume "
        "CHECKPOINT");
  }
  if (!o.resume.empty() && !o.config.empty()) {
    throw UsageError("--config does not apply with --resume (the checkpoint holds the config)");
  }
  check_can_write(o.out, o.force);
  if (!o.checkpoint.empty()) check_can_write(o.checkpoint, o.force);

  Learner learner;
  if (o.resume.empty()) {
    // --steps is the whole budget: it becomes the learner's `steps` key, so
    // every schedule that ends there (learning-rate decay, KL annealing,
    // tolerance schedules) ends with it, over the learner's own default.
    std::vector<std::string> items = o.config;
    if (o.steps > 0) {
      for (const std::string& item : items)
        if (item.rfind("steps=", 0) == 0 && item != "steps=" + std::to_string(o.steps))
          throw UsageError("--steps " + std::to_string(o.steps) + " and --config " + item +
                           " disagree; give the budget once");
      items.push_back("steps=" + std::to_string(o.steps));
    }
    Config cfg = make_config(items);
    lfd_learner* raw = nullptr;
    check(lfd_learner_create(o.algo.c_str(), cfg.get(), &raw));
    learner.reset(raw);
  } else {
    lfd_learner* raw = nullptr;
    check(lfd_learner_load_checkpoint(o.resume.c_str(), &raw));
    learner.reset(raw);
  }
  uint64_t episodes = 0, steps = 0;
  for (const std::string& path : o.demos) {
    Dataset ds = load_dataset(path);
    const struct lfd_dataset_info info = dataset_info(ds.get());
    check(lfd_learner_add_demonstrations(learner.get(), ds.get()));
    episodes += info.episodes;
    steps += info.steps;
  }
  Env env;
  if (!o.env.empty()) {
    env = make_env(o.env);
    check(lfd_learner_set_env(learner.get(), env.get()));
  }

  ProgressPrinter progress("train " + o.algo);
  const auto start = std::chrono::steady_clock::now();
  check(lfd_learner_train(learner.get(), o.steps, &ProgressPrinter::callback, &progress));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.finish();
  lfd_policy* raw_policy = nullptr;
  check(lfd_learner_export_policy(learner.get(), &raw_policy));
  Policy policy(raw_policy);
  check(lfd_policy_save(policy.get(), o.out.c_str()));
  if (!o.checkpoint.empty()) {
    check(lfd_learner_save_checkpoint(learner.get(), o.checkpoint.c_str()));
  }

  const struct lfd_policy_info pi = policy_info(policy.get());
  if (!o.demos.empty() && env) {
    // Online learners use the demos and the env; offline ones use the env
    // only for the evaluation below.
    std::printf("trained %s on %llu episodes (%llu steps) from %zu file(s) and env %s\n",
                pi.algorithm, static_cast<unsigned long long>(episodes),
                static_cast<unsigned long long>(steps), o.demos.size(), env_info(env.get()).name);
  } else if (!o.demos.empty()) {
    std::printf("trained %s on %llu episodes (%llu steps) from %zu file(s)\n", pi.algorithm,
                static_cast<unsigned long long>(episodes), static_cast<unsigned long long>(steps),
                o.demos.size());
  } else if (!o.resume.empty()) {
    std::printf("resumed %s from %s\n", pi.algorithm, o.resume.c_str());
  } else {
    std::printf("trained %s online in %s\n", pi.algorithm, env_info(env.get()).name);
  }
  // Progress reports are sampled; the snapshot's metadata, if the learner
  // writes it, has the final numbers.
  std::string last;
  if (auto steps = policy_metadata(policy.get(), "train_steps")) {
    last = *steps + " steps in total";
  } else if (progress.done() > 0) {
    last = format("%llu steps", static_cast<unsigned long long>(progress.done()));
  }
  if (!last.empty()) {
    last += format(", %.1f s", seconds);
    if (std::isfinite(progress.loss())) last += format(", loss %.4g", progress.loss());
    if (auto val = policy_metadata(policy.get(), "validation_loss")) {
      last += ", validation loss " + *val;
    } else if (std::isfinite(progress.value())) {
      last += format(", validation loss %.4g", progress.value());
    }
    std::printf("%s\n", last.c_str());
  }
  // Learners of ranked data (sprinql) report what their reference reward made of the levels.
  if (auto w = policy_metadata(policy.get(), "level_weights")) {
    std::printf("level weights (reference reward, levels %s): %s\n",
                policy_metadata(policy.get(), "levels").value_or("?").c_str(), w->c_str());
  }
  std::printf("saved %s (%llu parameters)\n", o.out.c_str(),
              static_cast<unsigned long long>(pi.num_parameters));
  if (!o.checkpoint.empty()) std::printf("saved %s (checkpoint)\n", o.checkpoint.c_str());

  if (env && o.eval_episodes > 0) {
    lfd_eval_result result = LFD_EVAL_RESULT_INIT;
    {
      ProgressPrinter eval_progress("eval");
      result = evaluate(policy.get(), env.get(), o.eval_episodes, o.eval_seed,
                        &ProgressPrinter::callback, &eval_progress);
      eval_progress.complete();
    }
    std::printf("eval on %s, %u episodes: return %s, success %s, length %.1f\n",
                env_info(env.get()).name, result.episodes,
                mean_std(result.mean_return, result.std_return).c_str(),
                percent(result.success_rate).c_str(), result.mean_length);
  }
  return 0;
}

}  // namespace lfd::cli
