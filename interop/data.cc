#include "data.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>

namespace lfd_interop {

void fail(lfd_status status, const char* fmt, ...) {
  char buf[LFD_INTEROP_ERROR_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  throw Failure(status, buf);
}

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

nlohmann::json floats(const std::vector<float>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (float x : v) a.push_back(float_text(x));
  return a;
}

std::vector<float> floats_of(const nlohmann::json& a, size_t n, const char* key,
                             const std::string& where) {
  if (!a.is_array() || a.size() != n)
    fail(LFD_E_FORMAT, "%s: the lfd record's '%s' is not a list of %zu values", where.c_str(), key,
         n);
  std::vector<float> out;
  for (const auto& x : a) {
    if (!x.is_string())
      fail(LFD_E_FORMAT, "%s: the lfd record's '%s' holds a non-text value", where.c_str(), key);
    const std::string t = x.get<std::string>();
    char* end = nullptr;
    const float v = std::strtof(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || std::isnan(v))
      fail(LFD_E_FORMAT, "%s: the lfd record's '%s' holds '%s', not a number", where.c_str(), key,
           t.c_str());
    out.push_back(v);
  }
  return out;
}

}  // namespace

std::string float_text(float v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  return buf;
}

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
  check(lfd_dataset_info(ds, &info), where, "its summary");
  if (info.open_episode) {
    // An open episode is not exported (as lfd_dataset_save does).
  }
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

std::string lfd_record(const Data& d) {
  nlohmann::json j;
  j["lfd_record"] = 1;
  j["obs_dim"] = d.obs_dim;
  j["act_dim"] = d.act_dim;
  j["n_actions"] = d.n_actions;
  j["env_spec"] = d.env_spec;
  j["metadata"] = d.metadata;
  nlohmann::json fields = nlohmann::json::array();
  for (const Field& f : d.fields) fields.push_back({f.name, f.offset, f.size});
  j["fields"] = fields;
  j["action_low"] = floats(d.act_low);
  j["action_high"] = floats(d.act_high);
  j["observation_low"] = floats(d.obs_low);
  j["observation_high"] = floats(d.obs_high);
  nlohmann::json levels = nlohmann::json::array(), flags = nlohmann::json::array();
  for (const Episode& e : d.episodes) {
    levels.push_back(e.level);
    flags.push_back(e.end_flags);
  }
  j["levels"] = levels;
  j["end_flags"] = flags;
  return j.dump();
}

void apply_lfd_record(const std::string& text, Data& d, const std::string& where) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("lfd_record"))
    fail(LFD_E_FORMAT, "%s: the lfd record is not the JSON object lfd writes", where.c_str());
  try {
    const size_t n = d.episodes.size();
    const auto& levels = j.at("levels");
    const auto& flags = j.at("end_flags");
    if (!levels.is_array() || levels.size() != n || !flags.is_array() || flags.size() != n)
      fail(LFD_E_FORMAT, "%s: the lfd record lists %zu levels and %zu end flags for %zu episodes",
           where.c_str(), levels.is_array() ? levels.size() : 0,
           flags.is_array() ? flags.size() : 0, n);
    for (size_t i = 0; i < n; ++i) {
      d.episodes[i].level = levels[i].get<int32_t>();
      d.episodes[i].end_flags = flags[i].get<uint32_t>();
    }
    d.levels_given = true;
    d.n_actions = j.at("n_actions").get<uint32_t>();
    d.env_spec = j.at("env_spec").get<std::string>();
    d.metadata = j.at("metadata").get<std::map<std::string, std::string>>();
    d.fields.clear();
    for (const auto& f : j.at("fields"))
      d.fields.push_back(Field{f.at(0).get<std::string>(), f.at(1).get<uint32_t>(),
                               f.at(2).get<uint32_t>()});
    if (d.n_actions == 0) {
      d.act_low = floats_of(j.at("action_low"), d.act_dim, "action_low", where);
      d.act_high = floats_of(j.at("action_high"), d.act_dim, "action_high", where);
    }
    d.obs_low = floats_of(j.at("observation_low"), d.obs_dim, "observation_low", where);
    d.obs_high = floats_of(j.at("observation_high"), d.obs_dim, "observation_high", where);
  } catch (const nlohmann::json::exception& e) {
    fail(LFD_E_FORMAT, "%s: the lfd record is malformed (%s)", where.c_str(), e.what());
  }
}

AtomicOutput::AtomicOutput(const std::string& path, bool directory)
    : path_(path), directory_(directory) {
  const size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  struct stat st {};
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    fail(LFD_E_IO, "%s: the directory %s does not exist", path.c_str(), dir.c_str());
  if (lstat(path.c_str(), &st) == 0) {
    if (directory) {
      if (!S_ISDIR(st.st_mode) || rmdir(path.c_str()) != 0)
        fail(LFD_E_IO, "%s exists and is not an empty directory; remove it or choose another "
             "path", path.c_str());
      mkdir(path.c_str(), 0755);  // put back: only the rename replaces it
    } else if (!S_ISREG(st.st_mode)) {
      fail(LFD_E_IO, "%s exists and is not a regular file; lfd writes only regular files",
           path.c_str());
    }
  }
  temp_ = dir + "/." + base + ".tmp." + std::to_string(getpid());
  if (directory) {
    if (mkdir(temp_.c_str(), 0755) != 0)
      fail(LFD_E_IO, "%s: cannot create the directory %s: %s", path.c_str(), temp_.c_str(),
           std::strerror(errno));
  }
}

namespace {
void remove_tree(const std::string& path) {
  // The temporary directory holds only files lfd wrote, one level deep.
  std::string cmd;
  struct stat st {};
  if (lstat(path.c_str(), &st) != 0) return;
  if (!S_ISDIR(st.st_mode)) {
    unlink(path.c_str());
    return;
  }
  for (const char* sub : {"/data/main_data.hdf5", "/metadata.json"}) unlink((path + sub).c_str());
  rmdir((path + "/data").c_str());
  rmdir(path.c_str());
}

void fsync_path(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  fsync(fd);
  close(fd);
}
}  // namespace

AtomicOutput::~AtomicOutput() {
  if (!done_) remove_tree(temp_);
}

void AtomicOutput::commit() {
  if (directory_) {
    fsync_path(temp_ + "/data/main_data.hdf5");
    fsync_path(temp_ + "/metadata.json");
    rmdir(path_.c_str());  // the empty directory left in the constructor, if any
  } else {
    fsync_path(temp_);
  }
  if (rename(temp_.c_str(), path_.c_str()) != 0)
    fail(LFD_E_IO, "%s: cannot rename %s over it: %s", path_.c_str(), temp_.c_str(),
         std::strerror(errno));
  done_ = true;
  const size_t slash = path_.rfind('/');
  fsync_path(slash == std::string::npos ? "." : path_.substr(0, slash));
}

}  // namespace lfd_interop
