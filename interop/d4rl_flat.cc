// D4RL's layout: flat per-step arrays in HDF5 (and NPZ, npz.cc).
#include <cmath>

#include "formats.h"

namespace lfd_interop {

namespace {

// Rows and row width of a per-step array; LFD_E_FORMAT when its rows are not n.
size_t width_of(const Array& a, const char* key, size_t n, const std::string& where) {
  if (a.shape.empty() || a.shape.size() > 2)
    fail(LFD_E_FORMAT, "%s: '%s' has %zu dimensions; expected 1 or 2 (one row per step)",
         where.c_str(), key, a.shape.size());
  if (a.rows() != n)
    fail(LFD_E_FORMAT, "%s: '%s' has %zu rows, 'observations' has %zu (ragged keys)",
         where.c_str(), key, a.rows(), n);
  return a.row_size();
}

}  // namespace

Data flat_to_data(const Flat& f, const std::string& where) {
  const size_t n = f.observations.rows();
  if (f.observations.shape.empty() || f.observations.shape.size() > 2)
    fail(LFD_E_FORMAT, "%s: 'observations' has %zu dimensions; expected 2 (steps x obs_dim)",
         where.c_str(), f.observations.shape.size());
  if (n == 0) fail(LFD_E_FORMAT, "%s: 'observations' has no rows", where.c_str());
  Data d;
  d.obs_dim = static_cast<uint32_t>(f.observations.row_size());
  d.act_dim = static_cast<uint32_t>(width_of(f.actions, "actions", n, where));
  if (d.obs_dim == 0 || d.act_dim == 0)
    fail(LFD_E_FORMAT, "%s: 'observations' or 'actions' rows are empty", where.c_str());
  if (width_of(f.rewards, "rewards", n, where) != 1)
    fail(LFD_E_FORMAT, "%s: 'rewards' has more than one value per step", where.c_str());
  if (width_of(f.terminals, "terminals", n, where) != 1)
    fail(LFD_E_FORMAT, "%s: 'terminals' has more than one value per step", where.c_str());
  if (f.has_timeouts && width_of(f.timeouts, "timeouts", n, where) != 1)
    fail(LFD_E_FORMAT, "%s: 'timeouts' has more than one value per step", where.c_str());
  if (f.has_next &&
      width_of(f.next_observations, "next_observations", n, where) != d.obs_dim)
    fail(LFD_E_FORMAT, "%s: 'next_observations' rows have %zu values, 'observations' rows %u",
         where.c_str(), f.next_observations.row_size(), d.obs_dim);
  const size_t od = d.obs_dim, ad = d.act_dim;
  size_t start = 0;
  for (size_t i = 0; i < n; ++i) {
    const bool term = f.terminals.values[i] != 0.0f;
    const bool timeout = f.has_timeouts && f.timeouts.values[i] != 0.0f;
    const bool last = i + 1 == n;
    if (!term && !timeout && !last) continue;
    // Rows start..i are one episode. Its final observation is
    // next_observations[i]; without that key, row i's observation is the
    // final one and its action and reward are dropped.
    Episode e;
    const size_t steps = f.has_next ? i + 1 - start : i - start;
    if (steps > 0) {
      e.obs.assign(f.observations.values.begin() + start * od,
                   f.observations.values.begin() + (start + steps) * od);
      if (f.has_next)
        e.obs.insert(e.obs.end(), f.next_observations.values.begin() + i * od,
                     f.next_observations.values.begin() + (i + 1) * od);
      else
        e.obs.insert(e.obs.end(), f.observations.values.begin() + i * od,
                     f.observations.values.begin() + (i + 1) * od);
      e.act.assign(f.actions.values.begin() + start * ad,
                   f.actions.values.begin() + (start + steps) * ad);
      e.rew.assign(f.rewards.values.begin() + start, f.rewards.values.begin() + start + steps);
      e.end_flags = term ? LFD_END_TERMINATED : LFD_END_TRUNCATED;
      d.episodes.push_back(std::move(e));
    }
    start = i + 1;
  }
  if (!f.record.empty()) {
    apply_lfd_record(f.record, d, where);
    if (d.n_actions > 0 && d.act_dim != 1)
      fail(LFD_E_FORMAT, "%s: the lfd record says discrete, 'actions' has %u values per step",
           where.c_str(), d.act_dim);
  }
  if (d.episodes.empty()) fail(LFD_E_FORMAT, "%s: no episode has a step", where.c_str());
  return d;
}

Flat data_to_flat(const Data& d) {
  Flat f;
  size_t n = 0;
  for (const Episode& e : d.episodes) n += e.steps();
  const size_t od = d.obs_dim, ad = d.act_dim;
  f.observations.shape = {n, od};
  f.next_observations.shape = {n, od};
  f.actions.shape = {n, ad};
  f.rewards.shape = {n};
  f.terminals.shape = {n};
  f.timeouts.shape = {n};
  f.has_next = f.has_timeouts = true;
  for (const Episode& e : d.episodes) {
    const size_t s = e.steps();
    f.observations.values.insert(f.observations.values.end(), e.obs.begin(),
                                 e.obs.begin() + s * od);
    f.next_observations.values.insert(f.next_observations.values.end(), e.obs.begin() + od,
                                      e.obs.end());
    f.actions.values.insert(f.actions.values.end(), e.act.begin(), e.act.end());
    f.rewards.values.insert(f.rewards.values.end(), e.rew.begin(), e.rew.end());
    const bool term = (e.end_flags & LFD_END_TERMINATED) != 0;
    for (size_t t = 0; t < s; ++t) {
      const bool last = t + 1 == s;
      f.terminals.values.push_back(last && term ? 1.0f : 0.0f);
      // Every episode is cut: an episode that did not terminate times out.
      f.timeouts.values.push_back(last && !term ? 1.0f : 0.0f);
    }
  }
  f.record = lfd_record(d);
  return f;
}

Data read_d4rl(const std::string& path) {
  H5Reader r(path);
  Flat f;
  f.observations = r.read("observations");
  f.actions = r.read("actions");
  f.rewards = r.read("rewards");
  f.terminals = r.read("terminals");
  f.has_timeouts = r.exists("timeouts");
  if (f.has_timeouts) f.timeouts = r.read("timeouts");
  f.has_next = r.exists("next_observations");
  if (f.has_next) f.next_observations = r.read("next_observations");
  r.attribute("/", "lfd", &f.record);
  return flat_to_data(f, path);
}

namespace {
std::vector<uint8_t> bools(const Array& a) {
  std::vector<uint8_t> out;
  for (float v : a.values) out.push_back(v != 0.0f ? 1 : 0);
  return out;
}
}  // namespace

void write_d4rl(const Data& d, const std::string& path) {
  const Flat f = data_to_flat(d);
  AtomicOutput out(path);
  {
    H5Writer w(out.temp());
    w.write("observations", f.observations.shape, f.observations.values.data());
    w.write("next_observations", f.next_observations.shape, f.next_observations.values.data());
    w.write("actions", f.actions.shape, f.actions.values.data());
    w.write("rewards", f.rewards.shape, f.rewards.values.data());
    w.write_bool("terminals", bools(f.terminals));
    w.write_bool("timeouts", bools(f.timeouts));
    w.attribute("/", "lfd", f.record);
    w.close();
  }
  out.commit();
}

}  // namespace lfd_interop
