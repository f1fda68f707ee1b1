// lfd_evaluate and lfd_record.
#include <cstddef>

#include "capi/objects.h"
#include "eval/evaluate.h"

using namespace lfd;
using namespace lfd::capi;

extern "C" {

namespace {

lfd_status run_eval(const char* fn, const lfd_policy* policy, lfd_env* env, uint32_t episodes,
                    uint64_t seed, lfd_eval_result* out, lfd_progress_fn cb, void* user) {
  return guard(fn, [&] {
    auto p = lookup<PolicyObject>(policy, Kind::kPolicy, Access::kShared, "policy");
    auto e = lookup<EnvObject>(env, Kind::kEnv, Access::kExclusive, "env");
    require_out(out, "out");
    ProgressReporter progress(cb, user, "eval", episodes);
    const EvalResult r = evaluate(*p->policy, *e->env, episodes, seed, &progress);
    lfd_eval_result o{};
    o.episodes = r.episodes;
    o.mean_return = r.mean_return;
    o.std_return = r.std_return;
    o.success_rate = r.success_rate;
    o.mean_length = r.mean_length;
    write_out(out, o);
  });
}

constexpr lfd_eval_options kEvalDefaults = LFD_EVAL_OPTIONS_INIT;
constexpr lfd_record_options kRecordDefaults = LFD_RECORD_OPTIONS_INIT;
// The first version of each options struct: lfd_record_options of 1.0 ends
// before random_prob; lfd_eval_options is new in 1.2.
constexpr size_t kRecordOptionsV1Size = offsetof(lfd_record_options, random_prob);
constexpr size_t kEvalOptionsV1Size = sizeof(lfd_eval_options);

}  // namespace

LFD_API lfd_status lfd_evaluate_with_progress(const lfd_policy* policy, lfd_env* env,
                                              uint32_t episodes, uint64_t seed,
                                              lfd_eval_result* out, lfd_progress_fn cb,
                                              void* user) {
  return run_eval("lfd_evaluate", policy, env, episodes, seed, out, cb, user);
}

LFD_API lfd_status lfd_evaluate(const lfd_policy* policy, lfd_env* env, uint32_t episodes,
                                uint64_t seed, lfd_eval_result* out) {
  return run_eval("lfd_evaluate", policy, env, episodes, seed, out, nullptr, nullptr);
}

LFD_API lfd_status lfd_eval_options_init(lfd_eval_options* options, size_t size) {
  return guard("lfd_eval_options_init", [&] {
    init_versioned(options, size, kEvalDefaults, kEvalOptionsV1Size, "options");
  });
}

LFD_API lfd_status lfd_eval(const lfd_policy* policy, lfd_env* env,
                            const lfd_eval_options* options, lfd_eval_result* out) {
  lfd_eval_options o = kEvalDefaults;
  if (options) {
    const lfd_status s = guard("lfd_eval", [&] {
      o = read_versioned(*options, kEvalOptionsV1Size, kEvalDefaults, "options");
    });
    if (s != LFD_OK) return s;
  }
  return run_eval("lfd_eval", policy, env, o.episodes, o.seed, out, o.progress, o.user);
}

LFD_API lfd_status lfd_record_options_init(lfd_record_options* options, size_t size) {
  return guard("lfd_record_options_init", [&] {
    init_versioned(options, size, kRecordDefaults, kRecordOptionsV1Size, "options");
  });
}

LFD_API lfd_status lfd_record(lfd_env* env, const lfd_policy* policy,
                              const lfd_record_options* options, lfd_dataset* ds,
                              lfd_progress_fn cb, void* user) {
  return guard("lfd_record", [&] {
    auto e = lookup<EnvObject>(env, Kind::kEnv, Access::kExclusive, "env");
    Handle<PolicyObject> p;
    if (policy) p = lookup<PolicyObject>(policy, Kind::kPolicy, Access::kShared, "policy");
    // Version 1.0 callers pass the struct without random_prob (and get 0).
    require_arg(options, "options");
    const lfd_record_options in =
        read_versioned(*options, kRecordOptionsV1Size, kRecordDefaults, "options");
    auto d = lookup<Dataset>(ds, Kind::kDataset, Access::kExclusive, "ds");
    RecordOptions o;
    o.episodes = in.episodes;
    o.seed = in.seed;
    o.quality_level = in.quality_level;
    o.only_successful = in.only_successful != 0;
    o.noise = in.noise;
    o.max_attempts = in.max_attempts;
    o.random_prob = in.random_prob;
    o.max_steps = in.max_steps;
    ProgressReporter progress(cb, user, "record", o.episodes);
    record(*e->env, policy ? p->policy.get() : nullptr, o, *d, &progress);
  });
}

}  // extern "C"
