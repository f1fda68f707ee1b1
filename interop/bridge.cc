// The two bridges between the interop library's Data and an lfd_dataset,
// through lfd.h's calls only (data.h). Kept apart from the formats so that
// the fuzz targets link the readers without liblfd.
#include <functional>
#include <string>
#include <vector>

#include "data.h"

namespace lfd_interop {

namespace {

// liblfd's refusal of a call made on the importer's behalf.
void check(lfd_status s, const std::string& where, const char* what) {
  if (s == LFD_OK) return;
  fail(s, "%s: %s: %s", where.c_str(), what, lfd_last_error());
}

// A string read with the 1.2 buffer protocol; LFD_LIST_END gives false.
bool read_text(const std::function<lfd_status(char*, size_t, size_t*)>& call, std::string* out) {
  std::vector<char> buf(256);
  for (;;) {
    size_t length = 0;
    const lfd_status s = call(buf.data(), buf.size(), &length);
    if (s == LFD_LIST_END) return false;
    if (s == LFD_E_BUFFER_TOO_SMALL && length + 1 > buf.size()) {
      buf.resize(length + 1);
      continue;
    }
    check(s, "reading the dataset", "a text value");
    out->assign(buf.data(), length);
    return true;
  }
}

}  // namespace

lfd_dataset* to_lfd(const Data& d, const std::string& where) {
  lfd_dataset* ds = nullptr;
  if (d.obs_dim == 0) fail(LFD_E_FORMAT, "%s: no observation values", where.c_str());
  if (d.n_actions > 0)
    check(lfd_dataset_create_discrete(d.obs_dim, d.n_actions, &ds), where, "the dataset");
  else
    check(lfd_dataset_create(d.obs_dim, d.act_dim, &ds), where, "the dataset");
  try {
    if (d.n_actions == 0 && !d.act_low.empty())
      check(lfd_dataset_set_action_bounds(ds, d.act_low.data(), d.act_high.data()), where,
            "the action bounds");
    if (!d.obs_low.empty())
      check(lfd_dataset_set_observation_bounds(ds, d.obs_low.data(), d.obs_high.data()), where,
            "the observation bounds");
    for (const Field& f : d.fields)
      check(lfd_dataset_set_field(ds, f.name.c_str(), f.offset, f.size), where,
            ("field '" + f.name + "'").c_str());
    if (!d.env_spec.empty())
      check(lfd_dataset_set_env_spec(ds, d.env_spec.c_str()), where, "the env spec");
    for (const auto& kv : d.metadata)
      check(lfd_dataset_set_metadata(ds, kv.first.c_str(), kv.second.c_str()), where,
            ("metadata '" + kv.first + "'").c_str());
    for (size_t i = 0; i < d.episodes.size(); ++i) {
      const Episode& e = d.episodes[i];
      if (e.steps() == 0 || e.steps() >= UINT32_MAX) continue;
      const lfd_status s = lfd_dataset_add_episode(
          ds, e.level, static_cast<uint32_t>(e.steps()), e.obs.data(), e.act.data(),
          e.rew.data(), nullptr, e.end_flags);
      if (s != LFD_OK)
        fail(s, "%s: %s", where.c_str(), lfd_last_error());
    }
  } catch (...) {
    lfd_dataset_destroy(ds);
    throw;
  }
  return ds;
}

Data from_lfd(const lfd_dataset* ds) {
  const std::string where = "the dataset";
  Data d;
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  // An open episode is not among info.episodes: it is not exported (as
  // lfd_dataset_save does not save it).
  check(lfd_dataset_info(ds, &info), where, "its summary");
  d.obs_dim = info.obs_dim;
  d.act_dim = info.act_dim;
  d.n_actions = info.action_kind == LFD_SPACE_DISCRETE ? info.n_actions : 0;
  d.obs_low.resize(d.obs_dim);
  d.obs_high.resize(d.obs_dim);
  check(lfd_dataset_observation_bounds(ds, d.obs_low.data(), d.obs_high.data()), where,
        "the observation bounds");
  if (d.n_actions == 0) {
    d.act_low.resize(d.act_dim);
    d.act_high.resize(d.act_dim);
    check(lfd_dataset_action_bounds(ds, d.act_low.data(), d.act_high.data()), where,
          "the action bounds");
  }
  for (uint32_t i = 0;; ++i) {
    Field f;
    if (!read_text([&](char* b, size_t c, size_t* n) {
          return lfd_dataset_field_at(ds, i, b, c, n, &f.offset, &f.size);
        }, &f.name))
      break;
    d.fields.push_back(f);
  }
  for (uint32_t i = 0;; ++i) {
    std::string key, value;
    if (!read_text([&](char* b, size_t c, size_t* n) {
          return lfd_dataset_metadata_key_at(ds, i, b, c, n);
        }, &key))
      break;
    read_text([&](char* b, size_t c, size_t* n) {
      return lfd_dataset_metadata(ds, key.c_str(), b, c, n);
    }, &value);
    d.metadata[key] = value;
  }
  read_text([&](char* b, size_t c, size_t* n) { return lfd_dataset_env_spec(ds, b, c, n); },
            &d.env_spec);
  d.episodes.resize(info.episodes);
  for (uint64_t i = 0; i < info.episodes; ++i) {
    lfd_episode_info e = LFD_EPISODE_INFO_INIT;
    check(lfd_dataset_episode_at(ds, i, &e), where, "an episode");
    Episode& ep = d.episodes[i];
    ep.level = e.quality_level;
    ep.end_flags = e.end_flags;
    ep.obs.resize((size_t{e.steps} + 1) * d.obs_dim);
    ep.act.resize(size_t{e.steps} * d.act_dim);
    ep.rew.resize(e.steps);
    check(lfd_dataset_episode_data(ds, i, ep.obs.data(), ep.act.data(), ep.rew.data()), where,
          "an episode's data");
  }
  d.levels_given = true;
  return d;
}

}  // namespace lfd_interop
