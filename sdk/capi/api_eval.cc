// lfd_evaluate, lfd_record and lfd_dataset_boost (experimental).
#define LFD_EXPERIMENTAL_API
#include <algorithm>
#include <cstddef>

#include "capi/objects.h"
#include "data/boost.h"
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

namespace {
constexpr lfd_boost_options kBoostDefaults = LFD_BOOST_OPTIONS_INIT;
}  // namespace

LFD_API lfd_status lfd_dataset_boost(lfd_dataset* ds, const lfd_policy* policy, lfd_env* env,
                                     const lfd_boost_options* options, lfd_boost_result* out,
                                     lfd_progress_fn cb, void* user) {
  return guard("lfd_dataset_boost", [&] {
    auto e = lookup<EnvObject>(env, Kind::kEnv, Access::kExclusive, "env");
    Handle<PolicyObject> p;
    if (policy) p = lookup<PolicyObject>(policy, Kind::kPolicy, Access::kShared, "policy");
    require_arg(options, "options");
    if (out) require_out(out, "out");
    const lfd_boost_options in =
        read_versioned(*options, sizeof(lfd_boost_options), kBoostDefaults, "options");
    auto d = lookup<Dataset>(ds, Kind::kDataset, Access::kExclusive, "ds");
    BoostOptions bo;
    static const BoostBy kBy[] = {BoostBy::kLength, BoostBy::kReturn, BoostBy::kSmoothness,
                                  BoostBy::kNone};
    if (in.by > LFD_BOOST_BY_NONE)
      fail(LFD_E_INVALID_ARGUMENT, "options->by is %u; expected LFD_BOOST_BY_LENGTH, _RETURN, "
           "_SMOOTHNESS or _NONE (0..3)", in.by);
    if (in.scope > LFD_BOOST_SCOPE_GLOBAL)
      fail(LFD_E_INVALID_ARGUMENT, "options->scope is %u; expected LFD_BOOST_SCOPE_KEY or "
           "LFD_BOOST_SCOPE_GLOBAL (0..1)", in.scope);
    bo.by = kBy[in.by];
    bo.scope = in.scope == LFD_BOOST_SCOPE_KEY ? BoostScope::kKey : BoostScope::kGlobal;
    bo.cell = in.cell;
    const uint32_t episodes =
        in.episodes > 0 ? in.episodes : static_cast<uint32_t>(std::max<size_t>(1, d->episodes().size()));
    ProgressReporter progress(cb, user, "boost", episodes);
    const BoostStats st = boost_from_rollouts(*e->env, policy ? p->policy.get() : nullptr, *d, bo,
                                              episodes, in.seed, &progress);
    lfd_boost_result o{};
    o.candidates = st.candidates;
    o.replaced = st.replaced;
    o.added = st.added;
    o.rejected = st.rejected;
    if (out) write_out(out, o);
  });
}

}  // extern "C"
