#include "data/dataset.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "data/checks.h"

namespace lfd {
namespace {

constexpr uint32_t kKnownEndFlags =
    LFD_END_TERMINATED | LFD_END_TRUNCATED | LFD_END_SUCCESS | LFD_END_SIM_FAILURE;

// Checks one episode. When `loading`, every problem is LFD_E_FORMAT (the file
// is bad); otherwise the code says what the caller did wrong.
void check_episode(const Episode& ep, uint32_t obs_dim, const ActionSpace& space, size_t index,
                   bool loading) {
  auto code = [loading](lfd_status c) { return loading ? LFD_E_FORMAT : c; };
  if (ep.quality_level < -1 || ep.quality_level > kMaxQualityLevel)
    fail(code(LFD_E_INVALID_ARGUMENT), "episode %zu has quality level %d, expected -1..%d", index,
         ep.quality_level, kMaxQualityLevel);
  const uint64_t steps = ep.rew.size();
  if (steps == 0) fail(code(LFD_E_INVALID_ARGUMENT), "episode %zu has no steps", index);
  if (steps >= std::numeric_limits<uint32_t>::max())
    fail(code(LFD_E_INVALID_ARGUMENT), "episode %zu has %llu steps, more than 2^32 - 2", index,
         static_cast<unsigned long long>(steps));
  // obs_dim, act_dim <= 65536 and steps < 2^32: the products fit in 64 bits.
  const uint64_t want_obs = (steps + 1) * obs_dim;
  const uint64_t want_act = steps * space.dim;
  if (ep.obs.size() != want_obs)
    fail(code(LFD_E_DIMENSION),
         "episode %zu has %zu observation values, expected (%llu steps + 1) * %u = %llu", index,
         ep.obs.size(), static_cast<unsigned long long>(steps), obs_dim,
         static_cast<unsigned long long>(want_obs));
  if (ep.act.size() != want_act)
    fail(code(LFD_E_DIMENSION),
         "episode %zu has %zu action values, expected %llu steps * %u = %llu", index, ep.act.size(),
         static_cast<unsigned long long>(steps), space.dim,
         static_cast<unsigned long long>(want_act));
  if ((ep.end_flags & ~kKnownEndFlags) != 0)
    fail(code(LFD_E_INVALID_ARGUMENT), "episode %zu has unknown end flag bits 0x%x", index,
         ep.end_flags & ~kKnownEndFlags);
  // Names the row (time step) and column of the first bad value.
  auto require_finite_rows = [&](const std::vector<float>& v, size_t width, const char* what) {
    for (size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]))
        fail(code(LFD_E_NUMERIC), "episode %zu has a NaN or infinite %s at step %zu (value %zu)",
             index, what, i / width, i % width);
  };
  require_finite_rows(ep.obs, obs_dim, "observation");
  require_finite_rows(ep.act, space.dim, "action");
  require_finite_rows(ep.rew, 1, "reward");
  if (space.is_discrete()) {
    for (size_t t = 0; t < ep.act.size(); ++t) {
      const float a = ep.act[t];
      if (a < 0.0f || a >= static_cast<float>(space.n) || a != std::floor(a))
        fail(code(LFD_E_INVALID_ARGUMENT),
             "episode %zu step %zu has action %g; expected an integer index in 0..%u", index, t,
             static_cast<double>(a), space.n - 1);
    }
  }
  try {
    check_text(ep.source, "episode source", 0, kMaxSourceBytes, code(LFD_E_INVALID_ARGUMENT));
  } catch (const Error& e) {
    fail(e.code(), "episode %zu: %s", index, e.what());
  }
}

}  // namespace

double Episode::episode_return() const {
  double r = 0;
  for (float x : rew) r += x;
  return r;
}

Dataset::Dataset(uint32_t obs_dim, ActionSpace act_space)
    : obs_dim_(obs_dim), act_space_(std::move(act_space)) {
  if (obs_dim == 0 || obs_dim > kMaxDim)
    fail(LFD_E_INVALID_ARGUMENT, "obs_dim is %u, expected 1..%u", obs_dim, kMaxDim);
  check_action_space(act_space_, "dataset", LFD_E_INVALID_ARGUMENT);
}

void Dataset::add_episode(Episode ep) {
  check_episode(ep, obs_dim_, act_space_, episodes_.size(), false);
  episodes_.push_back(std::move(ep));
}

void Dataset::replace_episode(size_t i, Episode ep) {
  if (i >= episodes_.size())
    fail(LFD_E_INVALID_ARGUMENT, "episode %zu does not exist (the dataset has %zu)", i,
         episodes_.size());
  check_episode(ep, obs_dim_, act_space_, i, false);
  episodes_[i] = std::move(ep);
}

uint64_t Dataset::total_steps() const {
  uint64_t n = 0;
  for (const auto& ep : episodes_) n += ep.rew.size();
  return n;
}

namespace {

// Throws LFD_E_DIMENSION / LFD_E_NUMERIC / LFD_E_INVALID_ARGUMENT for bounds
// a caller gives.
void check_given_bounds(const std::vector<float>& low, const std::vector<float>& high, uint32_t n,
                        const char* what) {
  if (low.empty() != high.empty() || (!low.empty() && (low.size() != n || high.size() != n)))
    fail(LFD_E_DIMENSION, "%s bounds have %zu low and %zu high values, expected %u each", what,
         low.size(), high.size(), n);
  for (size_t i = 0; i < low.size(); ++i)
    if (std::isnan(low[i]) || std::isnan(high[i]))
      fail(LFD_E_NUMERIC, "%s bound %zu is NaN", what, i);
  check_bounds(low, high, n, what, LFD_E_INVALID_ARGUMENT);
}

bool same_values(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

std::string bounds_text(const std::vector<float>& low, const std::vector<float>& high) {
  if (low.empty()) return "unbounded";
  std::string s;
  for (size_t i = 0; i < low.size() && i < 4; ++i)
    s += strformat("%s[%g, %g]", i ? " " : "", static_cast<double>(low[i]),
                   static_cast<double>(high[i]));
  return low.size() > 4 ? s + " ..." : s;
}

}  // namespace

void Dataset::set_action_bounds(std::vector<float> low, std::vector<float> high) {
  if (act_space_.is_discrete())
    fail(LFD_E_UNSUPPORTED, "the dataset holds %s actions, which have no bounds",
         act_space_.describe().c_str());
  check_given_bounds(low, high, act_space_.dim, "action");
  act_space_.low = std::move(low);
  act_space_.high = std::move(high);
}

void Dataset::set_observation_bounds(std::vector<float> low, std::vector<float> high) {
  check_given_bounds(low, high, obs_dim_, "observation");
  obs_low_ = std::move(low);
  obs_high_ = std::move(high);
}

// Checks that src can be appended to dst and adopts, into dst, the bounds and
// env that src knows and dst does not (after every check, so nothing changes
// on error).
static void check_appendable(Dataset& dst, const Dataset& src) {
  if (dst.has_open_episode())
    fail(LFD_E_STATE, "cannot append to a dataset with an open episode; end or discard it first");
  if (src.obs_dim() != dst.obs_dim() || !src.action_space().compatible(dst.action_space()))
    fail(LFD_E_DIMENSION,
         "cannot append a dataset of obs %u, actions %s to one of obs %u, "
         "actions %s",
         src.obs_dim(), src.action_space().describe().c_str(), dst.obs_dim(),
         dst.action_space().describe().c_str());
  const ActionSpace &a = dst.action_space(), &b = src.action_space();
  if (!a.low.empty() && !b.low.empty() && (!same_values(a.low, b.low) || !same_values(a.high, b.high)))
    fail(LFD_E_DIMENSION, "cannot append a dataset with action bounds %s to one with %s",
         bounds_text(b.low, b.high).c_str(), bounds_text(a.low, a.high).c_str());
  if (!dst.obs_low().empty() && !src.obs_low().empty() &&
      (!same_values(dst.obs_low(), src.obs_low()) || !same_values(dst.obs_high(), src.obs_high())))
    fail(LFD_E_DIMENSION, "cannot append a dataset with observation bounds %s to one with %s",
         bounds_text(src.obs_low(), src.obs_high()).c_str(),
         bounds_text(dst.obs_low(), dst.obs_high()).c_str());
}

static void adopt_spaces(Dataset& dst, const Dataset& src) {
  if (dst.action_space().low.empty() && !src.action_space().low.empty())
    dst.set_action_bounds(src.action_space().low, src.action_space().high);
  if (dst.obs_low().empty() && !src.obs_low().empty())
    dst.set_observation_bounds(src.obs_low(), src.obs_high());
  if (dst.env().empty()) dst.set_env(src.env());
}

void Dataset::append(const Dataset& other) {
  check_appendable(*this, other);
  // Copy first, then move in after reserving: nothing changes if a copy throws.
  std::vector<Episode> copy = other.episodes_;
  episodes_.reserve(episodes_.size() + copy.size());
  adopt_spaces(*this, other);
  for (auto& ep : copy) episodes_.push_back(std::move(ep));
}

void Dataset::append(Dataset&& other) {
  if (&other == this) return append(static_cast<const Dataset&>(other));
  check_appendable(*this, other);
  episodes_.reserve(episodes_.size() + other.episodes_.size());
  adopt_spaces(*this, other);
  for (auto& ep : other.episodes_) episodes_.push_back(std::move(ep));
  other.episodes_.clear();
}

void Dataset::begin_episode(int32_t quality_level) {
  if (open_)
    fail(LFD_E_STATE, "an episode is already open; end or discard it before beginning another");
  if (quality_level < -1 || quality_level > kMaxQualityLevel)
    fail(LFD_E_INVALID_ARGUMENT, "quality_level is %d, expected -1 (unknown) or 0..%d",
         quality_level, kMaxQualityLevel);
  current_ = Episode();
  current_.quality_level = quality_level;
  open_ = true;
}

void Dataset::add_step(const float* obs, const float* act, float reward) {
  if (!open_) fail(LFD_E_STATE, "no open episode; call begin_episode first");
  if (obs == nullptr) fail(LFD_E_INVALID_ARGUMENT, "obs is NULL");
  if (act == nullptr) fail(LFD_E_INVALID_ARGUMENT, "act is NULL");
  require_finite(obs, obs_dim_, "obs");
  act_space_.validate_action(act, "act");
  if (!std::isfinite(reward))
    fail(LFD_E_NUMERIC, "reward is %s; it must be finite", std::isnan(reward) ? "NaN" : "infinite");
  if (current_.rew.size() + 2 >= std::numeric_limits<uint32_t>::max())
    fail(LFD_E_INVALID_ARGUMENT, "the open episode already has %zu steps, the most one can hold",
         current_.rew.size());
  // Reserve first so that nothing changes if an allocation fails.
  current_.obs.reserve(current_.obs.size() + obs_dim_);
  current_.act.reserve(current_.act.size() + act_space_.dim);
  current_.rew.reserve(current_.rew.size() + 1);
  current_.obs.insert(current_.obs.end(), obs, obs + obs_dim_);
  current_.act.insert(current_.act.end(), act, act + act_space_.dim);
  current_.rew.push_back(reward);
}

void Dataset::end_episode(const float* final_obs, uint32_t end_flags) {
  if (!open_) fail(LFD_E_STATE, "no open episode; call begin_episode first");
  if (current_.rew.empty())
    fail(LFD_E_STATE, "the open episode has no steps; add a step or discard it");
  if (final_obs == nullptr) fail(LFD_E_INVALID_ARGUMENT, "final_obs is NULL");
  require_finite(final_obs, obs_dim_, "final_obs");
  if ((end_flags & ~kKnownEndFlags) != 0)
    fail(LFD_E_INVALID_ARGUMENT, "end_flags 0x%x has unknown bits 0x%x (known: 0x%x)", end_flags,
         end_flags & ~kKnownEndFlags, kKnownEndFlags);
  episodes_.reserve(episodes_.size() + 1);
  current_.obs.reserve(current_.obs.size() + obs_dim_);
  current_.obs.insert(current_.obs.end(), final_obs, final_obs + obs_dim_);
  current_.end_flags = end_flags;
  episodes_.push_back(std::move(current_));
  current_ = Episode();
  open_ = false;
}

void Dataset::discard_episode() {
  current_ = Episode();
  open_ = false;
}

std::vector<int32_t> Dataset::levels() const {
  std::vector<int32_t> out;
  for (const auto& s : level_stats()) out.push_back(s.level);
  return out;
}

namespace {

// Statistics of the episodes eps (in order), labelled `level`.
LevelStats stats_of(const std::vector<const Episode*>& eps, int32_t level) {
  LevelStats s;
  s.level = level;
  s.episodes = eps.size();
  if (eps.empty()) return s;
  double sum = 0, successes = 0;
  for (const Episode* ep : eps) {
    s.steps += ep->rew.size();
    sum += ep->episode_return();
    if (ep->success()) successes += 1;
  }
  const double n = static_cast<double>(s.episodes);
  s.mean_return = sum / n;
  double var = 0;
  for (const Episode* ep : eps) {
    const double d = ep->episode_return() - s.mean_return;
    var += d * d;
  }
  s.std_return = std::sqrt(var / n);  // population std
  s.success_rate = successes / n;
  s.mean_length = static_cast<double>(s.steps) / n;
  return s;
}

}  // namespace

std::vector<LevelStats> Dataset::level_stats() const {
  std::map<int32_t, std::vector<const Episode*>> by_level;
  for (const auto& ep : episodes_) by_level[ep.quality_level].push_back(&ep);
  std::vector<LevelStats> out;
  for (const auto& kv : by_level) out.push_back(stats_of(kv.second, kv.first));
  return out;
}

LevelStats Dataset::summary() const {
  std::vector<const Episode*> all;
  all.reserve(episodes_.size());
  for (const auto& ep : episodes_) all.push_back(&ep);
  return stats_of(all, -1);
}

void Dataset::validate() const {
  if (obs_dim_ == 0 || obs_dim_ > kMaxDim)
    fail(LFD_E_FORMAT, "dataset obs_dim is %u, expected 1..%u", obs_dim_, kMaxDim);
  check_action_space(act_space_, "dataset", LFD_E_FORMAT);
  check_fields(fields_, obs_dim_, "dataset", LFD_E_FORMAT);
  check_bounds(obs_low_, obs_high_, obs_dim_, "dataset observation", LFD_E_FORMAT);
  check_text(env_, "dataset env", 0, kMaxSourceBytes, LFD_E_FORMAT);
  check_string_map(metadata_, "dataset metadata", LFD_E_FORMAT);
  for (size_t i = 0; i < episodes_.size(); ++i)
    check_episode(episodes_[i], obs_dim_, act_space_, i, true);
}

}  // namespace lfd
