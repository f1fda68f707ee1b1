#include "data/transitions.h"

#include <algorithm>

#include "core/error.h"

namespace lfd {

Transitions Transitions::from(const std::vector<Dataset>& datasets) {
  Transitions t;
  if (datasets.empty()) return t;
  t.obs_dim = datasets.front().obs_dim();
  t.act_dim = datasets.front().act_dim();
  size_t n = 0;
  for (const auto& ds : datasets) n += ds.total_steps();
  if (n > UINT32_MAX) fail(LFD_E_INVALID_ARGUMENT, "%zu transitions exceed the 2^32 limit", n);
  t.obs.resize(t.obs_dim, n);
  t.next_obs.resize(t.obs_dim, n);
  t.act.resize(t.act_dim, n);
  t.rew.resize(n);
  t.terminal.resize(n);
  t.level.resize(n);
  t.episode.resize(n);
  t.step.resize(n);
  size_t k = 0;
  uint32_t ep_index = 0;
  for (const auto& ds : datasets) {
    for (const Episode& ep : ds.episodes()) {
      const uint32_t T = ep.steps();
      for (uint32_t s = 0; s < T; ++s, ++k) {
        t.obs.col(k) = Eigen::Map<const Eigen::VectorXf>(ep.obs.data() + size_t{s} * t.obs_dim, t.obs_dim);
        t.next_obs.col(k) =
            Eigen::Map<const Eigen::VectorXf>(ep.obs.data() + size_t{s + 1} * t.obs_dim, t.obs_dim);
        t.act.col(k) = Eigen::Map<const Eigen::VectorXf>(ep.act.data() + size_t{s} * t.act_dim, t.act_dim);
        t.rew[k] = ep.rew[s];
        t.terminal[k] = (s + 1 == T) && (ep.end_flags & LFD_END_TERMINATED) ? 1 : 0;
        t.level[k] = ep.quality_level;
        t.episode[k] = ep_index;
        t.step[k] = s;
      }
      ++ep_index;
    }
  }
  return t;
}

void gather_columns(const Eigen::MatrixXf& src, const uint32_t* idx, size_t n,
                    Eigen::MatrixXf& dst) {
  dst.resize(src.rows(), static_cast<Eigen::Index>(n));
  for (size_t i = 0; i < n; ++i) dst.col(i) = src.col(idx[i]);
}

void EpochSampler::shuffle(Rng& rng) {
  order_ = pool_;
  rng.shuffle(order_);
  pos_ = 0;
}

size_t EpochSampler::next(size_t n, const uint32_t** out) {
  const size_t left = order_.size() - pos_;
  const size_t k = n < left ? n : left;
  *out = order_.data() + pos_;
  pos_ += k;
  return k;
}

void EpochSampler::describe(StateArchive& ar, const std::string& order_key,
                            const std::string& pos_key) {
  std::vector<uint32_t> order = order_;
  uint64_t pos = pos_;
  ar.item(order_key, order);
  ar.item(pos_key, pos);
  if (ar.saving()) return;
  if (!order.empty()) {
    std::vector<uint32_t> a = order, b = pool_;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a != b)
      ar.reject("'%s' is not an order of the %zu sampled items", order_key.c_str(), pool_.size());
  }
  if (pos > order.size())
    ar.reject("'%s' is %llu, beyond the %zu items of the epoch", pos_key.c_str(),
              static_cast<unsigned long long>(pos), order.size());
  order_ = std::move(order);
  pos_ = static_cast<size_t>(pos);
}

void Transitions::append(const Transitions& t) {
  const Eigen::Index n0 = static_cast<Eigen::Index>(size()),
                     n = static_cast<Eigen::Index>(t.size());
  if (n0 == 0 && obs.rows() == 0) {
    obs_dim = t.obs_dim;
    act_dim = t.act_dim;
    obs.resize(obs_dim, 0);
    next_obs.resize(obs_dim, 0);
    act.resize(act_dim, 0);
  }
  if (t.obs_dim != obs_dim || t.act_dim != act_dim)
    fail(LFD_E_DIMENSION, "transitions of %u/%u obs/action dims cannot join ones of %u/%u",
         t.obs_dim, t.act_dim, obs_dim, act_dim);
  if (t.obs.rows() != obs_dim || t.next_obs.rows() != obs_dim || t.act.rows() != act_dim ||
      t.obs.cols() != n || t.next_obs.cols() != n || t.act.cols() != n ||
      t.terminal.size() != static_cast<size_t>(n))
    fail(LFD_E_DIMENSION, "transitions to append have inconsistent matrix shapes");
  if (n == 0) return;
  auto grow = [&](Eigen::MatrixXf& dst, const Eigen::MatrixXf& src) {
    dst.conservativeResize(dst.rows(), n0 + n);
    dst.rightCols(n) = src;
  };
  grow(obs, t.obs);
  grow(act, t.act);
  grow(next_obs, t.next_obs);
  rew.conservativeResize(n0 + n);
  rew.tail(n) = t.rew;
  terminal.insert(terminal.end(), t.terminal.begin(), t.terminal.end());
  const uint32_t ep0 = num_episodes();
  for (Eigen::Index i = 0; i < n; ++i) {
    level.push_back(t.level.empty() ? 0 : t.level[i]);
    episode.push_back(ep0 + (t.episode.empty() ? 0 : t.episode[i]));
    step.push_back(t.step.empty() ? 0 : t.step[i]);
  }
}

LevelSampler::LevelSampler(const std::vector<int32_t>& level_of,
                           const std::vector<int32_t>& levels) {
  members_.resize(levels.size());
  for (size_t i = 0; i < level_of.size(); ++i)
    for (size_t r = 0; r < levels.size(); ++r)
      if (level_of[i] == levels[r]) {
        members_[r].push_back(static_cast<uint32_t>(i));
        all_.push_back(static_cast<uint32_t>(i));
        rank_of_all_.push_back(static_cast<uint32_t>(r));
        break;
      }
  for (size_t r = 0; r < levels.size(); ++r)
    if (members_[r].empty())
      fail(LFD_E_STATE, "no transition has quality level %d", levels[r]);
}

void LevelSampler::sample_balanced(size_t per_level, Rng& rng, std::vector<uint32_t>* idx,
                                   std::vector<uint32_t>* rank) const {
  idx->clear();
  rank->clear();
  for (size_t r = 0; r < members_.size(); ++r)
    for (size_t j = 0; j < per_level; ++j) {
      idx->push_back(members_[r][rng.uniform_int(members_[r].size())]);
      rank->push_back(static_cast<uint32_t>(r));
    }
}

void LevelSampler::sample_pooled(size_t n, Rng& rng, std::vector<uint32_t>* idx,
                                 std::vector<uint32_t>* rank) const {
  idx->clear();
  rank->clear();
  for (size_t j = 0; j < n; ++j) {
    const size_t k = rng.uniform_int(all_.size());
    idx->push_back(all_[k]);
    rank->push_back(rank_of_all_[k]);
  }
}

}  // namespace lfd
