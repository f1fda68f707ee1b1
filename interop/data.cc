#include "data.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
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

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(LFD_E_IO, "%s: cannot read it: %s", path.c_str(), std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) fail(LFD_E_IO, "%s: reading it failed", path.c_str());
  return s.str();
}

std::string float_text(float v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  return buf;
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

namespace {
// A whole number of the record within [lo, hi]: JSON integers only (a float
// such as 7.7e23 cast to an integer is undefined behaviour, and a level or a
// flag is never fractional). LFD_E_FORMAT naming the key otherwise.
int64_t record_whole(const nlohmann::json& v, int64_t lo, int64_t hi, const char* key,
                     const std::string& where) {
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (u <= static_cast<uint64_t>(hi) && static_cast<int64_t>(u) >= lo) return static_cast<int64_t>(u);
  } else if (v.is_number_integer()) {
    const int64_t i = v.get<int64_t>();
    if (i >= lo && i <= hi) return i;
  }
  fail(LFD_E_FORMAT, "%s: the lfd record's %s holds %s; expected a whole number in [%lld, %lld]",
       where.c_str(), key, v.dump().substr(0, 40).c_str(), static_cast<long long>(lo),
       static_cast<long long>(hi));
}
}  // namespace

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
      d.episodes[i].level = static_cast<int32_t>(record_whole(levels[i], -1, INT32_MAX, "levels", where));
      d.episodes[i].end_flags =
          static_cast<uint32_t>(record_whole(flags[i], 0, UINT32_MAX, "end_flags", where));
    }
    d.levels_given = true;
    d.n_actions = static_cast<uint32_t>(record_whole(j.at("n_actions"), 0, UINT32_MAX, "n_actions", where));
    d.env_spec = j.at("env_spec").get<std::string>();
    d.metadata = j.at("metadata").get<std::map<std::string, std::string>>();
    d.fields.clear();
    for (const auto& f : j.at("fields"))
      d.fields.push_back(
          Field{f.at(0).get<std::string>(),
                static_cast<uint32_t>(record_whole(f.at(1), 0, UINT32_MAX, "fields", where)),
                static_cast<uint32_t>(record_whole(f.at(2), 0, UINT32_MAX, "fields", where))});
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

namespace {
bool empty_directory(const std::string& path) {
  DIR* d = opendir(path.c_str());
  if (d == nullptr) return false;
  bool empty = true;
  while (const dirent* e = readdir(d))
    if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0) empty = false;
  closedir(d);
  return empty;
}
}  // namespace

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
      // An empty directory is replaced at commit(); anything else is kept.
      if (!S_ISDIR(st.st_mode) || !empty_directory(path))
        fail(LFD_E_IO, "%s exists and is not an empty directory; remove it or choose another "
             "path", path.c_str());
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
    rmdir(path_.c_str());  // the empty directory the constructor accepted, if any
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
