#include "eval/evaluate.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/rng.h"

namespace lfd {

void check_compatible(const Policy& policy, const Env& env) {
  const EnvSpec& es = env.spec();
  if (policy.obs_dim() != es.obs_dim)
    fail(LFD_E_DIMENSION, "policy takes %u observation values, env '%s' gives %u",
         policy.obs_dim(), es.name.c_str(), es.obs_dim);
  const ActionSpace& pa = policy.snapshot().act_space;
  if (!pa.compatible(es.act_space))
    fail(LFD_E_DIMENSION, "policy acts in %s, env '%s' expects %s", pa.describe().c_str(),
         es.name.c_str(), es.act_space.describe().c_str());
}

EvalResult evaluate(const Policy& policy, Env& env, uint32_t episodes, uint64_t seed,
                    ProgressReporter* progress) {
  if (episodes == 0) fail(LFD_E_INVALID_ARGUMENT, "argument 'episodes' is 0; expected >= 1");
  check_compatible(policy, env);
  const EnvSpec& es = env.spec();
  const uint32_t limit = es.horizon ? es.horizon : kDefaultEvalStepLimit;
  std::vector<float> obs(es.obs_dim), act(es.act_space.dim);
  double sum = 0, sum_sq = 0, successes = 0, length = 0;
  for (uint32_t ep = 0; ep < episodes; ++ep) {
    env.reset(seed + ep, obs.data());
    double ret = 0;
    uint32_t t = 0, flags = 0;
    while (t < limit) {
      policy.act(obs.data(), act.data());
      const StepResult r = env.step(act.data(), obs.data());
      ret += r.reward;
      ++t;
      flags = r.end_flags;
      if (flags) break;
      if (progress) progress->report(ep, NAN, ep ? sum / ep : NAN);  // ~100 ms, within episodes
    }
    sum += ret;
    sum_sq += ret * ret;
    length += t;
    if (flags & LFD_END_SUCCESS) successes += 1;
    if (progress) progress->report(ep + 1, NAN, sum / (ep + 1));
  }
  if (progress) progress->report(episodes, NAN, sum / episodes, true);
  EvalResult r;
  r.episodes = episodes;
  r.mean_return = sum / episodes;
  r.std_return = std::sqrt(std::max(0.0, sum_sq / episodes - r.mean_return * r.mean_return));
  r.success_rate = successes / episodes;
  r.mean_length = length / episodes;
  return r;
}

void record(Env& env, const Policy* policy, const RecordOptions& opt, Dataset& ds,
            ProgressReporter* progress) {
  const EnvSpec& es = env.spec();
  if (ds.has_open_episode())
    fail(LFD_E_STATE, "dataset has an open episode; end or discard it before recording");
  if (ds.obs_dim() != es.obs_dim)
    fail(LFD_E_DIMENSION, "dataset has %u observation values, env '%s' gives %u", ds.obs_dim(),
         es.name.c_str(), es.obs_dim);
  if (!ds.action_space().compatible(es.act_space))
    fail(LFD_E_DIMENSION, "dataset holds %s actions, env '%s' expects %s",
         ds.action_space().describe().c_str(), es.name.c_str(), es.act_space.describe().c_str());
  const ActionSpace& da = ds.action_space();
  if (!da.low.empty() && !es.act_space.low.empty() &&
      (da.low != es.act_space.low || da.high != es.act_space.high))
    fail(LFD_E_DIMENSION, "dataset's action bounds differ from env '%s''s; record into a dataset "
         "made for this env (lfd_dataset_create_for_env)", es.name.c_str());
  if (policy) {
    check_compatible(*policy, env);
  } else if (!es.has_expert && opt.random_prob < 1.0f) {
    // An attached world's demonstrations come from the host's own loop.
    const bool attached = es.name == "mujoco:attached" || es.name == "bullet:attached";
    fail(LFD_E_UNSUPPORTED, "env '%s' has no scripted expert; pass a policy%s", es.name.c_str(),
         attached ? ", or record the host's own loop with lfd_mujoco_recorder_* / "
                    "lfd_bullet_recorder_* (docs/envs/)"
                  : "");
  }
  if (!(opt.noise >= 0.0f) || !std::isfinite(opt.noise))
    fail(LFD_E_INVALID_ARGUMENT, "noise is %g; expected a finite value >= 0",
         static_cast<double>(opt.noise));
  if (es.act_space.is_discrete() && opt.noise > 1.0f)
    fail(LFD_E_INVALID_ARGUMENT, "noise is %g; for discrete actions it is a probability in [0, 1]",
         static_cast<double>(opt.noise));
  if (!(opt.random_prob >= 0.0f && opt.random_prob <= 1.0f))
    fail(LFD_E_INVALID_ARGUMENT, "random_prob is %g; expected a probability in [0, 1]",
         static_cast<double>(opt.random_prob));
  if (opt.random_prob > 0.0f && !es.act_space.is_discrete() && !es.act_space.bounded())
    fail(LFD_E_INVALID_ARGUMENT,
         "random_prob is %g but env '%s' has an unbounded box; uniform random actions need "
         "finite bounds",
         static_cast<double>(opt.random_prob), es.name.c_str());
  if (opt.quality_level < -1 || opt.quality_level > 1000)
    fail(LFD_E_INVALID_ARGUMENT, "quality_level is %d; expected -1..1000", opt.quality_level);
  if (opt.episodes == 0) return;

  // The dataset learns the env's spaces it does not know yet.
  if (ds.fields().empty()) ds.fields() = es.fields;
  if (da.low.empty() && !es.act_space.low.empty())
    ds.set_action_bounds(es.act_space.low, es.act_space.high);
  if (ds.env().empty()) ds.set_env(es.name);
  auto& meta = ds.metadata();
  if (!meta.count("task")) meta["task"] = es.name;
  if (!meta.count("generator")) meta["generator"] = "lfd_record";

  const std::string source =
      strformat("%s noise=%g seed=%llu", policy ? ("policy:" + policy->snapshot().algorithm).c_str()
                                                : "expert",
                static_cast<double>(opt.noise), static_cast<unsigned long long>(opt.seed)) +
      (opt.random_prob > 0.0f ? strformat(" random_prob=%g", static_cast<double>(opt.random_prob))
                              : std::string());
  const ActionSpace& as = es.act_space;
  std::vector<float> sigma(as.dim, opt.noise);
  if (!as.is_discrete() && as.bounded())
    for (uint32_t i = 0; i < as.dim; ++i) sigma[i] = opt.noise * 0.5f * (as.high[i] - as.low[i]);

  // 64-bit: 100 x a large episode count must not wrap.
  const uint64_t max_attempts =
      opt.max_attempts ? opt.max_attempts : 100ull * static_cast<uint64_t>(opt.episodes);
  const uint32_t limit = es.horizon ? es.horizon : kDefaultEvalStepLimit;
  std::vector<float> obs(es.obs_dim), prev(es.obs_dim), act(as.dim);
  uint32_t kept = 0;
  uint64_t attempt = 0, steps_kept = 0, sim_failures = 0, unsuccessful = 0;
  // Progress counts episodes, or steps when a step budget ends the recording.
  if (progress) progress->set_total(opt.max_steps ? opt.max_steps : opt.episodes);
  while (kept < opt.episodes && (opt.max_steps == 0 || steps_kept < opt.max_steps)) {
    if (attempt >= max_attempts) {
      std::string why;
      if (sim_failures)
        why += strformat("%llu ended in a simulation failure",
                         static_cast<unsigned long long>(sim_failures));
      if (unsuccessful)
        why += strformat("%s%llu without success (only_successful)", why.empty() ? "" : ", ",
                         static_cast<unsigned long long>(unsuccessful));
      fail(LFD_E_NOT_FOUND, "kept only %u of %u requested episodes after %llu attempts (%s; noise %g)",
           kept, opt.episodes, static_cast<unsigned long long>(attempt), why.c_str(),
           static_cast<double>(opt.noise));
    }
    const uint64_t episode_seed = opt.seed + attempt;
    ++attempt;
    uint64_t mix = episode_seed ^ 0x6C6664726563ull;  // noise stream differs from the env's
    Rng rng(splitmix64(mix));
    uint64_t mix_eps = episode_seed ^ 0x6C6664657073ull;  // and the epsilon stream from both
    Rng eps_rng(splitmix64(mix_eps));
    env.reset(episode_seed, obs.data());
    uint32_t flags = 0, t = 0;
    ds.begin_episode(opt.quality_level);
    try {
      ds.set_open_episode_source(source);  // allocates: inside the try
      while (t < limit) {
        // At random_prob = 1 every action is replaced: neither the policy nor
        // the expert is asked (the env may have neither).
        if (opt.random_prob >= 1.0f)
          std::fill(act.begin(), act.end(), 0.0f);
        else if (policy)
          policy->act(obs.data(), act.data());
        else
          env.expert_act(obs.data(), act.data());
        if (as.is_discrete()) {
          if (opt.noise > 0.0f && rng.uniform() < opt.noise)
            act[0] = static_cast<float>(rng.uniform_int(as.n));
        } else if (opt.noise > 0.0f) {
          for (uint32_t i = 0; i < as.dim; ++i)
            act[i] += static_cast<float>(sigma[i] * rng.normal());
          as.clip(act.data());
        }
        if (opt.random_prob > 0.0f && eps_rng.uniform() < opt.random_prob) {
          if (as.is_discrete()) {
            act[0] = static_cast<float>(eps_rng.uniform_int(as.n));
          } else {
            for (uint32_t i = 0; i < as.dim; ++i)
              act[i] = static_cast<float>(eps_rng.uniform(as.low[i], as.high[i]));
            as.clip(act.data());  // uniform() may round up to high exactly; keep it inside
          }
        }
        prev.swap(obs);
        const StepResult r = env.step(act.data(), obs.data());
        ++t;
        // Within the episode too: the host hears from us (and can cancel)
        // about every 100 ms however slow its env's steps are.
        if (progress) progress->report(opt.max_steps ? steps_kept + t : kept);
        flags = r.end_flags;
        if (flags & LFD_END_SIM_FAILURE) break;  // not a normal transition: dropped
        ds.add_step(prev.data(), act.data(), r.reward);
        if (flags) break;
        if (opt.max_steps && steps_kept + t >= opt.max_steps) {
          flags = LFD_END_TRUNCATED;  // cut at the step budget
          break;
        }
      }
      if (t >= limit && !flags) flags = LFD_END_TRUNCATED;
      const bool sim_failed = (flags & LFD_END_SIM_FAILURE) != 0;
      const bool keep = !sim_failed && (!opt.only_successful || (flags & LFD_END_SUCCESS));
      if (sim_failed)
        ++sim_failures;
      else if (!keep)
        ++unsuccessful;
      if (keep && ds.has_open_episode()) {
        ds.end_episode(obs.data(), flags);
        ++kept;
        steps_kept += t;
      } else {
        ds.discard_episode();
      }
    } catch (...) {
      if (ds.has_open_episode()) ds.discard_episode();
      throw;
    }
    if (progress) {
      if (opt.max_steps)
        progress->report(steps_kept, NAN, NAN, steps_kept >= opt.max_steps);
      else
        progress->report(kept, NAN, NAN, kept == opt.episodes);
    }
  }
}

BoostStats boost_from_rollouts(Env& env, const Policy* policy, Dataset& d, const BoostOptions& o,
                               uint32_t episodes, uint64_t seed, ProgressReporter* progress) {
  check_boost(d, o);
  Dataset cand(d.obs_dim(), d.action_space());
  cand.fields() = d.fields();
  RecordOptions ro;
  ro.episodes = episodes > 0 ? episodes
                             : static_cast<uint32_t>(std::max<size_t>(1, d.episodes().size()));
  ro.seed = seed;
  ro.quality_level = 0;
  record(env, policy, ro, cand, progress);
  return boost_dataset(d, cand, o);
}

}  // namespace lfd
