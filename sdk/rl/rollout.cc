#include "rl/rollout.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include "core/error.h"
#include "rl/gae.h"

namespace lfd::rl {

void RolloutBuffer::compute_advantages(float gamma, float lambda) {
  advantage.resize(size());
  ret.resize(size());
  GaeInput in;
  in.steps = steps;
  in.envs = envs;
  in.rewards = reward.data();
  in.values = value.data();
  in.end_flags = end_flags.data();
  in.final_values = final_value.data();
  in.last_values = last_value.data();
  compute_gae(in, gamma, lambda, advantage.data(), ret.data());
}

uint64_t rollout_seed(uint64_t seed, uint64_t k) {
  // A stream of its own: index UINT32_MAX is never an env index of episode_seed.
  return episode_seed(seed, 0xFFFFFFFFu, k);
}

Collector::Collector(const CollectorOptions& o, uint32_t obs_dim, uint32_t num_envs,
                     uint32_t state_dim)
    : opt_(o), obs_dim_(obs_dim), num_envs_(num_envs), state_dim_(state_dim),
      obs_stats_(obs_dim, o.obs_clip), ret_stats_(1, o.reward_clip) {
  if (obs_dim == 0 || num_envs == 0 || o.steps == 0)
    fail(LFD_E_INVALID_ARGUMENT, "collector: obs_dim, num_envs and steps must be > 0");
  running_return_.assign(num_envs, 0.0);
  episode_return_.assign(num_envs, 0.0);
  episode_length_.assign(num_envs, 0);
  env_state_.assign(static_cast<size_t>(num_envs) * state_dim, 0.0);
}

void Collector::collect(VecEnv& vec, const ActorCritic& ac, uint64_t k, Rng& rng,
                        RolloutBuffer* buf, RolloutEpisodes* episodes,
                        const std::function<void(uint64_t)>& on_step) {
  const uint32_t n = num_envs_, t_max = opt_.steps, od = obs_dim_;
  if (vec.size() != n || vec.spec().obs_dim != od || ac.obs_dim() != od)
    fail(LFD_E_DIMENSION, "collector for %u envs x %u observation values given a vector env of "
         "%u x %u and a policy for %u", n, od, vec.size(), vec.spec().obs_dim, ac.obs_dim());
  const size_t total = static_cast<size_t>(t_max) * n;
  buf->steps = t_max;
  buf->envs = n;
  buf->obs.resize(od, static_cast<Eigen::Index>(total));
  buf->act.resize(ac.act_rows(), static_cast<Eigen::Index>(total));
  buf->reward.assign(total, 0.0f);
  buf->value.assign(total, 0.0f);
  buf->log_prob.assign(total, 0.0f);
  buf->end_flags.assign(total, 0);
  buf->final_value.assign(total, 0.0f);
  buf->last_value.assign(n, 0.0f);
  *episodes = RolloutEpisodes();

  raw_obs_.resize(static_cast<size_t>(n) * od);
  next_obs_.resize(raw_obs_.size());
  final_obs_.resize(raw_obs_.size());
  rew_.resize(n);
  ret_f_.resize(n);
  flags_.resize(n);

  // Replicas (core/collective.h): each rank its own env seeds; the ranks
  // run their rollouts independently, normalizing with the statistics of
  // the rollout's start (the same on every rank), and merge every rank's
  // observations and returns into them once, at the end, together with
  // every rank's outcome (a rank whose env fails stops the others there).
  const bool dist = coll_ != nullptr && coll_->distributed();
  const size_t obs_sums = opt_.normalize_obs ? 1 + 2 * static_cast<size_t>(od) : 0;
  if (dist) sums_.assign(obs_sums + (opt_.normalize_reward ? 3 : 0), 0.0);
  // Adds rows to a normalizer, or to a replica's sums at `at` in sums_.
  auto add_rows = [&](RunningNormalizer& stats, const float* rows, size_t at) {
    if (!dist) {
      stats.update(rows, n);
      return;
    }
    step_sums_.clear();
    stats.append_sums(rows, n, &step_sums_);
    for (size_t i = 0; i < step_sums_.size(); ++i) sums_[at + i] += step_sums_[i];
  };
  auto normalized = [&](const std::vector<float>& raw, nn::Matrix* x) {
    *x = Eigen::Map<const nn::Matrix>(raw.data(), od, n);
    if (opt_.normalize_obs)
      for (uint32_t i = 0; i < n; ++i) obs_stats_.apply(x->col(i).data(), x->col(i).data());
  };

  std::exception_ptr err;
  try {
    vec.reset(rollout_seed(dist ? rank_seed(opt_.seed, coll_->rank()) : opt_.seed, k),
              raw_obs_.data());
    if (has_state_ && state_dim_ > 0) {
      for (uint32_t i = 0; i < n; ++i) {
        Env& e = vec.env(i);
        e.set_state(env_state_.data() + static_cast<size_t>(i) * state_dim_,
                    raw_obs_.data() + static_cast<size_t>(i) * od);
        // The horizon counts from where the episode was, not from set_state.
        e.continue_episode_at(static_cast<uint32_t>(episode_length_[i]));
      }
    } else {
      std::fill(running_return_.begin(), running_return_.end(), 0.0);
      std::fill(episode_return_.begin(), episode_return_.end(), 0.0);
      std::fill(episode_length_.begin(), episode_length_.end(), 0);
    }

    for (uint32_t t = 0; t < t_max; ++t) {
      const Eigen::Index c0 = static_cast<Eigen::Index>(t) * n;
      if (opt_.normalize_obs) add_rows(obs_stats_, raw_obs_.data(), 0);
      normalized(raw_obs_, &x_);
      buf->obs.middleCols(c0, n) = x_;
      ac.sample(x_, rng, &a_, &lp_, &v_);
      buf->act.middleCols(c0, n) = a_;
      vec.step(a_.data(), next_obs_.data(), rew_.data(), flags_.data(), final_obs_.data());
      if (on_step) on_step(static_cast<uint64_t>(t + 1) * n);

      // Values of the final observations of truncated episodes, in one batch.
      std::vector<uint32_t> cut;
      for (uint32_t i = 0; i < n; ++i)
        if ((flags_[i] & LFD_END_TRUNCATED) && !(flags_[i] & LFD_END_SIM_FAILURE)) cut.push_back(i);
      if (!cut.empty()) {
        fx_.resize(od, static_cast<Eigen::Index>(cut.size()));
        for (size_t j = 0; j < cut.size(); ++j) {
          const float* src = final_obs_.data() + static_cast<size_t>(cut[j]) * od;
          float* dst = fx_.col(static_cast<Eigen::Index>(j)).data();
          if (opt_.normalize_obs)
            obs_stats_.apply(src, dst);
          else
            std::copy(src, src + od, dst);
        }
        ac.value(fx_, &fv_);
      }
      size_t j = 0;
      for (uint32_t i = 0; i < n; ++i) {
        const size_t e = static_cast<size_t>(c0) + i;
        buf->value[e] = v_[i];
        buf->log_prob[e] = lp_[i];
        buf->end_flags[e] = flags_[i];
        // A simulator failure's final observation is not a real state: bootstrap
        // from the value of the state the failing step started from.
        if (flags_[i] & LFD_END_SIM_FAILURE) buf->final_value[e] = v_[i];
        if (j < cut.size() && cut[j] == i)
          buf->final_value[e] = fv_[static_cast<Eigen::Index>(j++)];
        running_return_[i] = running_return_[i] * opt_.gamma + rew_[i];
        ret_f_[i] = static_cast<float>(running_return_[i]);
      }
      if (opt_.normalize_reward) add_rows(ret_stats_, ret_f_.data(), obs_sums);
      const double scale = 1.0 / std::sqrt(ret_stats_.variance(0) + ret_stats_.eps());
      const double rc = opt_.reward_clip;
      for (uint32_t i = 0; i < n; ++i) {
        const size_t e = static_cast<size_t>(c0) + i;
        double r = rew_[i];
        if (opt_.normalize_reward) r = std::min(rc, std::max(-rc, r * scale));
        buf->reward[e] = static_cast<float>(r);
        episode_return_[i] += rew_[i];
        ++episode_length_[i];
        if (flags_[i] & (LFD_END_TERMINATED | LFD_END_TRUNCATED)) {
          episodes->returns.push_back(episode_return_[i]);
          episodes->lengths.push_back(static_cast<uint32_t>(episode_length_[i]));
          if (flags_[i] & LFD_END_SUCCESS) ++episodes->successes;
          episode_return_[i] = 0.0;
          episode_length_[i] = 0;
          running_return_[i] = 0.0;
        }
      }
      raw_obs_.swap(next_obs_);
    }
  } catch (...) {
    if (!dist) throw;
    err = std::current_exception();
  }
  if (dist) {
    coll_->sum_agreed(sums_, err,
                      strformat("rollout %llu", static_cast<unsigned long long>(k)).c_str());
    if (opt_.normalize_obs) obs_stats_.add_sums(sums_.data());
    if (opt_.normalize_reward) ret_stats_.add_sums(sums_.data() + obs_sums);
  }
  normalized(raw_obs_, &x_);
  ac.value(x_, &v_);
  for (uint32_t i = 0; i < n; ++i) buf->last_value[i] = v_[i];
  if (state_dim_ > 0) {
    for (uint32_t i = 0; i < n; ++i)
      vec.env(i).get_state(env_state_.data() + static_cast<size_t>(i) * state_dim_);
    has_state_ = true;
  }
}

void Collector::seed_obs_stats(const nn::Matrix& obs) {
  if (static_cast<Eigen::Index>(obs_stats_.dim()) != obs.rows())
    fail(LFD_E_DIMENSION, "seed_obs_stats: observations have %lld values, the collector %u",
         static_cast<long long>(obs.rows()), obs_stats_.dim());
  obs_stats_.update(obs.data(), static_cast<uint64_t>(obs.cols()));  // columns are its rows
}

void Collector::set_stats(const RunningNormalizer& obs, const RunningNormalizer& ret) {
  if (obs.dim() != obs_stats_.dim() || ret.dim() != ret_stats_.dim())
    fail(LFD_E_DIMENSION, "set_stats: statistics of %u and %u values, the collector's %u and %u",
         obs.dim(), ret.dim(), obs_stats_.dim(), ret_stats_.dim());
  obs_stats_ = obs;
  ret_stats_ = ret;
}

void Collector::broadcast_stats() {
  if (coll_ == nullptr || !coll_->distributed()) return;
  std::vector<double> o = obs_stats_.state(), r = ret_stats_.state();
  coll_->broadcast_from_root(o, "observation statistics");
  coll_->broadcast_from_root(r, "return statistics");
  obs_stats_.set_state(o);
  ret_stats_.set_state(r);
}

void Collector::describe(StateArchive& ar) {
  uint64_t num_envs = num_envs_, state_dim = state_dim_, obs_dim = obs_dim_;
  ar.pack("collector", has_state_, num_envs, state_dim, obs_dim);
  if (ar.loading() && (num_envs != num_envs_ || state_dim != state_dim_ || obs_dim != obs_dim_))
    ar.reject("the collector is for %llu envs with state_dim %llu and obs_dim %llu; this one has "
              "%u, %u, %u", static_cast<unsigned long long>(num_envs),
              static_cast<unsigned long long>(state_dim), static_cast<unsigned long long>(obs_dim),
              num_envs_, state_dim_, obs_dim_);
  ar.normalizer("obs_stats", obs_stats_, obs_dim_);
  ar.normalizer("return_stats", ret_stats_, 1);
  ar.item("running_return", running_return_, num_envs_);
  ar.item("episode_return", episode_return_, num_envs_);
  ar.item("env_state", env_state_, static_cast<size_t>(num_envs_) * state_dim_);
  ar.item("episode_length", episode_length_, num_envs_);
}

}  // namespace lfd::rl
