// `lfd eval`: run a saved policy for N seeded episodes and summarize.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "handles.h"
#include "progress_printer.h"
#include "table.h"

namespace lfd::cli {

int run_eval(const EvalOptions& o) {
  Policy policy = load_policy(o.policy);
  Env env = make_env(o.env);
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  {
    ProgressPrinter progress("eval");
    r = evaluate(policy.get(), env.get(), o.episodes, o.seed, &ProgressPrinter::callback,
                 &progress);
    progress.complete();
  }
  const struct lfd_env_info ei = env_info(env.get());
  const struct lfd_policy_info pi = policy_info(policy.get());
  if (o.json) {
    nlohmann::json j = {{"policy", o.policy},
                        {"algorithm", pi.algorithm},
                        {"env", ei.name},
                        {"episodes", r.episodes},
                        {"seed", o.seed},
                        {"mean_return", r.mean_return},
                        {"std_return", r.std_return},
                        {"success_rate", r.success_rate},
                        {"mean_length", r.mean_length}};
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("policy    %s (%s)\n", o.policy.c_str(), pi.algorithm);
  std::printf("env       %s\n", ei.name);
  std::printf("episodes  %u (seeds %llu..%llu)\n", r.episodes,
              static_cast<unsigned long long>(o.seed),
              static_cast<unsigned long long>(o.seed + r.episodes - 1));
  std::printf("return    %s\n", mean_std(r.mean_return, r.std_return).c_str());
  std::printf("success   %s\n", percent(r.success_rate).c_str());
  std::printf("length    %.1f\n", r.mean_length);
  return 0;
}

}  // namespace lfd::cli
