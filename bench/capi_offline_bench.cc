// One run of an offline learner for the results tables (docs/results/*.md),
// through the C ABI: trains `--algo` with `--config` keys on the
// demonstrations of `--demos`, in chunks of `--checkpoint-every` gradient
// steps, saving the learner to `--checkpoint` after each chunk; a run that
// finds its checkpoint resumes from it (so an interrupted table continues
// where it stopped). With `--env`, the learner gets the env (for its
// learning curve, when its config has `curve_file`) and the final policy is
// evaluated on `--episodes` episodes from reset seed `--eval-seed` (on
// `--eval-env` instead when given). Prints one
// JSON line: the run's identity, its wall time (this process only), the
// evaluation and the policy's `level_weights` and `irpo_iterations` metadata
// when it has them. Online learners (irpo) run the same way, in env steps.
//
//   capi_offline_bench --algo NAME --demos FILE [--env SPEC] [--episodes N]
//       [--eval-seed N] [--eval-env SPEC] [--label TEXT] [--checkpoint PATH]
//       [--checkpoint-every N] [--out POLICY.lfdp] [--config key=value]...
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "bench_main.h"
#include "lfd/lfd.h"

namespace {

using lfd::cpp::check;
[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "capi_offline_bench: %s\nusage: capi_offline_bench --algo NAME --demos FILE "
               "[--env SPEC] [--episodes N] [--eval-seed N] [--eval-env SPEC] [--label TEXT] [--checkpoint PATH] "
               "[--checkpoint-every N] [--out FILE] [--config key=value]...\n",
               why.c_str());
  std::exit(2);
}
bool exists(const std::string& p) {
  struct stat st;
  return !p.empty() && stat(p.c_str(), &st) == 0;
}
std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o;
}

}  // namespace

int bench_main(int argc, char** argv) {
  std::string algo, demos, env_spec, eval_env_spec, label, checkpoint, out;
  uint32_t episodes = 20;
  uint64_t eval_seed = 1000000, every = 0;
  std::vector<std::pair<std::string, std::string>> config;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) usage("missing value after " + k);
    const std::string v = argv[++i];
    if (k == "--algo") {
      algo = v;
    } else if (k == "--demos") {
      demos = v;
    } else if (k == "--env") {
      env_spec = v;
    } else if (k == "--eval-env") {
      eval_env_spec = v;
    } else if (k == "--episodes") {
      episodes = static_cast<uint32_t>(std::strtoul(v.c_str(), nullptr, 10));
    } else if (k == "--eval-seed") {
      eval_seed = std::strtoull(v.c_str(), nullptr, 10);
    } else if (k == "--label") {
      label = v;
    } else if (k == "--checkpoint") {
      checkpoint = v;
    } else if (k == "--checkpoint-every") {
      every = std::strtoull(v.c_str(), nullptr, 10);
    } else if (k == "--out") {
      out = v;
    } else if (k == "--config") {
      const size_t eq = v.find('=');
      if (eq == std::string::npos) usage("--config needs key=value, got " + v);
      config.emplace_back(v.substr(0, eq), v.substr(eq + 1));
    } else {
      usage("unknown option " + k);
    }
  }
  if (algo.empty() || demos.empty()) usage("--algo and --demos are required");

  lfd_env* env = nullptr;
  if (!env_spec.empty()) check(lfd_env_create(env_spec.c_str(), nullptr, &env), "env");
  lfd_learner* learner = nullptr;
  const bool resumed = exists(checkpoint);
  if (resumed) {
    check(lfd_learner_load_checkpoint(checkpoint.c_str(), &learner), "load checkpoint");
  } else {
    lfd_config* cfg = nullptr;
    check(lfd_config_create(&cfg), "config");
    for (const auto& kv : config) check(lfd_config_set(cfg, kv.first.c_str(), kv.second.c_str()), kv.first.c_str());
    check(lfd_learner_create(algo.c_str(), cfg, &learner), "create");
    lfd_config_destroy(cfg);
    lfd_dataset* ds = nullptr;
    check(lfd_dataset_load(demos.c_str(), &ds), "demos");
    check(lfd_learner_add_demonstrations(learner, ds), "add demonstrations");
    lfd_dataset_destroy(ds);
  }
  if (env) check(lfd_learner_set_env(learner, env), "set env");

  const auto start = std::chrono::steady_clock::now();
  lfd_train_report rep = LFD_TRAIN_REPORT_INIT;
  uint64_t next_save = 0;
  do {
    check(lfd_learner_iterate(learner, &rep), "iterate");
    if (next_save == 0) next_save = every ? (rep.steps / every + 1) * every : UINT64_MAX;
    if (!checkpoint.empty() && (rep.steps >= next_save || rep.finished)) {
      check(lfd_learner_save_checkpoint(learner, checkpoint.c_str()), "save checkpoint");
      while (next_save <= rep.steps) next_save += every ? every : UINT64_MAX;
    }
  } while (!rep.finished);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  lfd_policy* policy = nullptr;
  check(lfd_learner_export_policy(learner, &policy), "export");
  if (!out.empty()) check(lfd_policy_save(policy, out.c_str()), "save policy");
  // Metadata the tables use, when the policy has it: SPRINQL's level
  // weights, IRPO's iteration table.
  const auto metadata = [&](const char* key) {
    std::string v(1 << 16, '\0');
    size_t n = 0;
    if (lfd_policy_get_metadata(policy, key, &v[0], v.size(), &n) != LFD_OK) return std::string();
    v.resize(std::min(n, v.size()));
    return v;
  };
  const std::string weights = metadata("level_weights"), iterations = metadata("irpo_iterations");
  std::printf("{\"algo\": \"%s\", \"label\": \"%s\", \"demos\": \"%s\", \"steps\": %llu, "
              "\"wall_s\": %.2f, \"resumed\": %s",
              algo.c_str(), json_escape(label).c_str(), json_escape(demos).c_str(),
              static_cast<unsigned long long>(rep.steps), wall, resumed ? "true" : "false");
  if (!weights.empty()) std::printf(", \"level_weights\": \"%s\"", weights.c_str());
  if (!iterations.empty())
    std::printf(", \"irpo_iterations\": \"%s\"", json_escape(iterations).c_str());
  if (env && episodes > 0) {
    lfd_eval_result ev = LFD_EVAL_RESULT_INIT;
    // The final evaluation may run on another variant of the env (the
    // soft-guidance table trains on a sparse reward and reports the dense one).
    lfd_env* eval_env = env;
    if (!eval_env_spec.empty())
      check(lfd_env_create(eval_env_spec.c_str(), nullptr, &eval_env), "eval env");
    check(lfd_evaluate(policy, eval_env, episodes, eval_seed, &ev), "evaluate");
    if (eval_env != env) lfd_env_destroy(eval_env);
    std::printf(", \"env\": \"%s\", \"episodes\": %u, \"return\": %.6g, \"return_std\": %.6g, "
                "\"success\": %.6g, \"length\": %.6g",
                json_escape(eval_env_spec.empty() ? env_spec : eval_env_spec).c_str(), episodes, ev.mean_return, ev.std_return,
                ev.success_rate, ev.mean_length);
  }
  std::printf("}\n");
  lfd_policy_destroy(policy);
  lfd_learner_destroy(learner);
  lfd_env_destroy(env);
  return 0;
}
