// `lfd expert train`: PPO on a task's dense reward with the task's preset
// (RL Zoo's tuned PPO hyperparameters where it has them, the ppo learner's
// defaults otherwise; docs/experts.md), saving the final policy and, optionally,
// earlier snapshots as weaker demonstrators. `lfd expert list`: what
// demonstrator each task has.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "experts.h"
#include "handles.h"
#include "progress_printer.h"
#include "table.h"

namespace lfd::cli {
namespace {

struct Preset {
  const char* task;
  const char* origin;
  std::vector<std::string> config;
};

// Per task, what gave the better demonstrator (docs/experts.md): RL Zoo's tuned PPO (rl-baselines3-zoo,
// hyperparams/ppo.yml, with VecNormalize = our normalize_obs /
// normalize_reward defaults, one env, constant learning rate) or the ppo
// learner's defaults (SB3's hyperparameters, normalized, lr decayed linearly).
const std::vector<Preset>& presets() {
  static const std::vector<Preset> kPresets = {
      // With RL Zoo's Hopper-v3 preset our runs learned to stand still; the
      // defaults hop (docs/results/rl.md compares the two over 3 seeds).
      {"mujoco:hopper", "ppo defaults", {}},
      // The same for Walker2d-v3's preset: it fell within about half the
      // horizon where the defaults walk the whole episode.
      {"mujoco:walker2d", "ppo defaults", {}},
      {"mujoco:halfcheetah",
       "RL Zoo PPO HalfCheetah-v3",
       {"steps_per_rollout=512", "minibatch_size=64", "gamma=0.98", "lr=2.0633e-05",
        "lr_schedule=constant", "ent_coef=0.000401762", "clip=0.1", "epochs=20", "lambda=0.92",
        "max_grad_norm=0.8", "vf_coef=0.58096", "log_std_init=-2", "ortho_init=false",
        "activation=relu", "hidden=256,256"}},
      // RL Zoo's Ant-v3 entry is SB3's defaults with a constant learning rate;
      // the linear decay gave the steadier walker here.
      {"mujoco:ant", "ppo defaults", {}},
      // 1M-step runs lost their balance late in training; 300k steps with the
      // learning rate decayed to 0 by then gave the steadier demonstrator.
      {"mujoco:inverted_double_pendulum", "ppo defaults, 300k steps", {"steps=300000"}},
  };
  return kPresets;
}

const Preset* find_preset(const std::string& spec) {
  const std::string task = spec.substr(0, spec.find('?'));
  for (const Preset& p : presets()) {
    if (task == p.task) return &p;
  }
  return nullptr;
}

// Trains until the learner's env steps reach `until` (or it finishes) and
// returns the steps done, read from a fresh export's metadata.
uint64_t train_until(lfd_learner* learner, uint64_t done, uint64_t until,
                     ProgressPrinter& progress) {
  check(lfd_learner_train(learner, until > done ? until - done : 0, &ProgressPrinter::callback,
                          &progress));
  lfd_policy* raw = nullptr;
  check(lfd_learner_export_policy(learner, &raw));
  Policy policy(raw);
  const auto steps = policy_metadata(policy.get(), "train_steps");
  return steps ? std::stoull(*steps) : until;
}

void save_policy(lfd_learner* learner, const std::string& path) {
  lfd_policy* raw = nullptr;
  check(lfd_learner_export_policy(learner, &raw));
  Policy policy(raw);
  check(lfd_policy_save(policy.get(), path.c_str()));
}

}  // namespace

int run_expert_train(const ExpertTrainOptions& o) {
  const Preset* preset = find_preset(o.env);
  std::vector<std::string> items;
  if (preset) items = preset->config;
  if (o.steps > 0) items.push_back("steps=" + std::to_string(o.steps));
  items.push_back("seed=" + std::to_string(o.seed));
  if (!o.curve.empty()) items.push_back("curve_file=" + o.curve);
  items.insert(items.end(), o.config.begin(), o.config.end());  // the user's last: they win

  const std::string dir = default_experts_dir();
  const std::string out = o.out.empty() ? dir + "/" + expert_file_name(o.env) : o.out;
  std::vector<uint64_t> keep = o.keep_at;
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  keep.erase(std::remove(keep.begin(), keep.end(), uint64_t{0}), keep.end());
  // Earlier snapshots go beside the final one, named by the requested step.
  const std::string stem = out.size() > 5 && out.compare(out.size() - 5, 5, ".lfdp") == 0
                               ? out.substr(0, out.size() - 5)
                               : out;
  std::vector<std::string> keep_paths;
  for (uint64_t k : keep) keep_paths.push_back(stem + "@" + std::to_string(k) + ".lfdp");
  check_can_write(out, o.force);
  for (const std::string& p : keep_paths) check_can_write(p, o.force);

  Env env = make_env(o.env);
  Config cfg = make_config(items);
  lfd_learner* raw = nullptr;
  check(lfd_learner_create("ppo", cfg.get(), &raw));
  Learner learner(raw);
  check(lfd_learner_set_env(learner.get(), env.get()));
  std::printf("training a PPO expert on %s with %s\n", env_info(env.get()).name,
              preset ? preset->origin : "ppo defaults");

  const auto start = std::chrono::steady_clock::now();
  ProgressPrinter progress("expert " + o.env, "steps");
  uint64_t done = 0;
  for (size_t i = 0; i < keep.size(); ++i) {
    done = train_until(learner.get(), done, keep[i], progress);
    save_policy(learner.get(), keep_paths[i]);
  }
  check(lfd_learner_train(learner.get(), 0, &ProgressPrinter::callback, &progress));
  progress.complete();
  progress.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  save_policy(learner.get(), out);

  Policy policy = load_policy(out);
  const auto steps = policy_metadata(policy.get(), "train_steps");
  std::printf("trained %s steps in %.1f s\n", steps ? steps->c_str() : "?", seconds);
  for (size_t i = 0; i < keep.size(); ++i) {
    std::printf("saved %s (at about %llu steps)\n", keep_paths[i].c_str(),
                static_cast<unsigned long long>(keep[i]));
  }
  std::printf("saved %s\n", out.c_str());

  lfd_eval_result result = LFD_EVAL_RESULT_INIT;
  {
    ProgressPrinter eval_progress("eval");
    result = evaluate(policy.get(), env.get(), o.eval_episodes, 1000000,
                      &ProgressPrinter::callback, &eval_progress);
    eval_progress.complete();
  }
  std::printf("eval on %s, %u episodes: return %s, success %s, length %.1f\n",
              env_info(env.get()).name, result.episodes,
              mean_std(result.mean_return, result.std_return).c_str(),
              percent(result.success_rate).c_str(), result.mean_length);
  return 0;
}

int run_expert_list(const std::string& experts_dir) {
  const std::string dir = experts_dir.empty() ? default_experts_dir() : experts_dir;
  Table table({"task", "demonstrator", "train steps", "train return", "earlier snapshots"});
  for (const std::string& spec : task_specs()) {
    const std::string path = find_expert(dir, spec);
    std::string who, steps = "-", ret = "-", earlier;
    if (!path.empty()) {
      Policy policy = load_policy(path);
      who = expert_file_name(spec);
      steps = policy_metadata(policy.get(), "train_steps").value_or("?");
      ret = policy_metadata(policy.get(), "train_return").value_or("?");
      const std::string prefix = who.substr(0, who.size() - 5) + "@";
      std::vector<std::string> found;
      std::error_code ec;
      for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.compare(0, prefix.size(), prefix) == 0) found.push_back(name);
      }
      std::sort(found.begin(), found.end());
      for (const std::string& f : found) earlier += (earlier.empty() ? "" : " ") + f;
    } else {
      lfd_env* raw = nullptr;
      if (lfd_env_create(spec.c_str(), nullptr, &raw) != LFD_OK) continue;
      Env env(raw);
      who = env_info(env.get()).has_expert ? "scripted" : "none";
    }
    table.add_row({spec, who, steps, ret, earlier.empty() ? "-" : earlier});
  }
  std::printf("experts folder: %s\n%s", dir.c_str(), table.render().c_str());
  return 0;
}

}  // namespace lfd::cli
