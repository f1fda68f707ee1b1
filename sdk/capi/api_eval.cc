// lfd_evaluate and lfd_record.
#include <cstddef>

#include "capi/objects.h"
#include "eval/evaluate.h"

using namespace lfd;
using namespace lfd::capi;

extern "C" {

LFD_API lfd_status lfd_evaluate_with_progress(const lfd_policy* policy, lfd_env* env,
                                              uint32_t episodes, uint64_t seed,
                                              lfd_eval_result* out, lfd_progress_fn cb,
                                              void* user) {
  return guard("lfd_evaluate", [&] {
    auto p = lookup<PolicyObject>(policy, Kind::kPolicy, Access::kShared, "policy");
    auto e = lookup<EnvObject>(env, Kind::kEnv, Access::kExclusive, "env");
    require_struct(out, out ? out->struct_size : 0, sizeof(lfd_eval_result), "out");
    ProgressReporter progress(cb, user, "eval", episodes);
    const EvalResult r = evaluate(*p->policy, *e->env, episodes, seed, &progress);
    lfd_eval_result o;
    o.struct_size = sizeof o;
    o.episodes = r.episodes;
    o.mean_return = r.mean_return;
    o.std_return = r.std_return;
    o.success_rate = r.success_rate;
    o.mean_length = r.mean_length;
    *out = o;
  });
}

LFD_API lfd_status lfd_evaluate(const lfd_policy* policy, lfd_env* env, uint32_t episodes,
                                uint64_t seed, lfd_eval_result* out) {
  return lfd_evaluate_with_progress(policy, env, episodes, seed, out, nullptr, nullptr);
}

LFD_API lfd_status lfd_record(lfd_env* env, const lfd_policy* policy,
                              const lfd_record_options* options, lfd_dataset* ds,
                              lfd_progress_fn cb, void* user) {
  return guard("lfd_record", [&] {
    auto e = lookup<EnvObject>(env, Kind::kEnv, Access::kExclusive, "env");
    Handle<PolicyObject> p;
    if (policy) p = lookup<PolicyObject>(policy, Kind::kPolicy, Access::kShared, "policy");
    // Version 1.0 callers pass the struct without random_prob (and get 0).
    constexpr size_t kRecordOptionsV1Size = offsetof(lfd_record_options, random_prob);
    require_struct(options, options ? options->struct_size : 0, kRecordOptionsV1Size,
                   "options");
    auto d = lookup<Dataset>(ds, Kind::kDataset, Access::kExclusive, "ds");
    RecordOptions o;
    o.episodes = options->episodes;
    o.seed = options->seed;
    o.quality_level = options->quality_level;
    o.only_successful = options->only_successful != 0;
    o.noise = options->noise;
    o.max_attempts = options->max_attempts;
    if (options->struct_size >= offsetof(lfd_record_options, random_prob) + sizeof(float))
      o.random_prob = options->random_prob;
    if (options->struct_size >= offsetof(lfd_record_options, max_steps) + sizeof(uint64_t))
      o.max_steps = options->max_steps;
    ProgressReporter progress(cb, user, "record", o.episodes);
    record(*e->env, policy ? p->policy.get() : nullptr, o, *d, &progress);
  });
}

}  // extern "C"
