#include "data/boost.h"

#include <cmath>
#include <limits>
#include <map>

#include "core/error.h"

namespace lfd {
namespace {

// The observation range the key is made of: the goal field, or all of it.
void key_range(const Dataset& d, uint32_t* offset, uint32_t* size) {
  for (const char* name : {"desired_goal", "goal"})
    for (const ObsField& f : d.fields())
      if (f.name == name && f.offset + f.size <= d.obs_dim()) {
        *offset = f.offset;
        *size = f.size;
        return;
      }
  *offset = 0;
  *size = d.obs_dim();
}

// -1 when a is worse than b, 0 when equal, 1 when better, on the criteria
// before the last one (success, then length or smoothness).
int compare_primary(const Episode& a, const Episode& b, BoostBy by, uint32_t act_dim) {
  if (by == BoostBy::kReturn) return 0;
  if (a.success() != b.success()) return a.success() ? 1 : -1;
  if (!a.success()) return 0;  // both failed: by return
  if (by == BoostBy::kLength) {
    if (a.steps() != b.steps()) return a.steps() < b.steps() ? 1 : -1;
    return 0;
  }
  const double sa = episode_smoothness(a, act_dim), sb = episode_smoothness(b, act_dim);
  if (sa != sb) return sa < sb ? 1 : -1;
  return 0;
}

bool better(const Episode& a, const Episode& b, BoostBy by, uint32_t act_dim) {
  if (by == BoostBy::kNone) return true;
  const int p = compare_primary(a, b, by, act_dim);
  if (p != 0) return p > 0;
  return a.episode_return() > b.episode_return();
}

// Index of the worst episode among idx (under `by`; kNone: the first).
size_t worst_of(const Dataset& d, const std::vector<size_t>& idx, BoostBy by) {
  size_t w = idx.front();
  if (by == BoostBy::kNone) return w;
  for (size_t i : idx)
    if (better(d.episodes()[w], d.episodes()[i], by, d.act_dim())) w = i;
  return w;
}

}  // namespace

BoostBy parse_boost_by(const std::string& s) {
  if (s == "length") return BoostBy::kLength;
  if (s == "return") return BoostBy::kReturn;
  if (s == "smoothness") return BoostBy::kSmoothness;
  if (s == "none") return BoostBy::kNone;
  fail(LFD_E_CONFIG, "boosting indicator '%s' is unknown; expected length, return, smoothness "
       "or none", s.c_str());
}

BoostScope parse_boost_scope(const std::string& s) {
  if (s == "key") return BoostScope::kKey;
  if (s == "global") return BoostScope::kGlobal;
  fail(LFD_E_CONFIG, "boosting scope '%s' is unknown; expected key or global", s.c_str());
}

const char* boost_by_name(BoostBy b) {
  switch (b) {
    case BoostBy::kLength: return "length";
    case BoostBy::kReturn: return "return";
    case BoostBy::kSmoothness: return "smoothness";
    case BoostBy::kNone: return "none";
  }
  return "?";
}

const char* boost_scope_name(BoostScope s) { return s == BoostScope::kKey ? "key" : "global"; }

double episode_smoothness(const Episode& ep, uint32_t act_dim) {
  const uint32_t n = ep.steps();
  if (n < 2 || act_dim == 0) return 0;
  double sum = 0;
  for (uint32_t t = 1; t < n; ++t)
    for (uint32_t j = 0; j < act_dim; ++j) {
      const double dlt = static_cast<double>(ep.act[t * act_dim + j]) -
                         static_cast<double>(ep.act[(t - 1) * act_dim + j]);
      sum += dlt * dlt;
    }
  return sum / static_cast<double>(n - 1);
}

bool boost_better(const Episode& a, const Episode& b, BoostBy by) {
  const uint32_t act_dim =
      a.steps() > 0 ? static_cast<uint32_t>(a.act.size() / a.steps()) : 0;
  return better(a, b, by, act_dim);
}

std::string boost_key(const Dataset& d, const Episode& ep, double cell) {
  uint32_t off = 0, size = 0;
  key_range(d, &off, &size);
  std::string key;
  for (uint32_t j = 0; j < size; ++j) {
    const double q = std::floor(static_cast<double>(ep.obs[off + j]) / cell);
    key += strformat("%s%.0f", j ? "," : "", q);
  }
  return key;
}

void check_boost(const Dataset& d, const BoostOptions& o) {
  if (!(o.cell > 0) || !std::isfinite(o.cell))
    fail(LFD_E_INVALID_ARGUMENT, "boosting key cell is %g; expected a finite value > 0", o.cell);
  if (d.has_open_episode())
    fail(LFD_E_STATE, "cannot boost a dataset with an open episode; end or discard it first");
}

BoostStats boost_dataset(Dataset& d, const Dataset& candidates, const BoostOptions& o) {
  check_boost(d, o);
  if (candidates.obs_dim() != d.obs_dim() ||
      !candidates.action_space().compatible(d.action_space()))
    fail(LFD_E_DIMENSION, "cannot boost a dataset of obs %u, actions %s with episodes of obs %u, "
         "actions %s", d.obs_dim(), d.action_space().describe().c_str(), candidates.obs_dim(),
         candidates.action_space().describe().c_str());
  // On a copy, so a failure leaves d as it was.
  Dataset out = d;
  BoostStats st;
  std::map<std::string, std::vector<size_t>> by_key;
  if (o.scope == BoostScope::kKey)
    for (size_t i = 0; i < out.episodes().size(); ++i)
      by_key[boost_key(out, out.episodes()[i], o.cell)].push_back(i);
  for (const Episode& cand : candidates.episodes()) {
    ++st.candidates;
    std::vector<size_t> pool;
    std::string key;
    if (o.scope == BoostScope::kKey) {
      key = boost_key(out, cand, o.cell);
      auto it = by_key.find(key);
      if (it != by_key.end()) pool = it->second;
    } else {
      for (size_t i = 0; i < out.episodes().size(); ++i) pool.push_back(i);
    }
    if (pool.empty()) {
      Episode ep = cand;
      ep.quality_level = 0;
      out.add_episode(std::move(ep));
      if (o.scope == BoostScope::kKey) by_key[key].push_back(out.episodes().size() - 1);
      ++st.added;
      continue;
    }
    const size_t w = worst_of(out, pool, o.by);
    if (!better(cand, out.episodes()[w], o.by, out.act_dim())) {
      ++st.rejected;
      continue;
    }
    Episode ep = cand;
    ep.quality_level = out.episodes()[w].quality_level;
    out.replace_episode(w, std::move(ep));
    ++st.replaced;
  }
  d = std::move(out);
  return st;
}

}  // namespace lfd
