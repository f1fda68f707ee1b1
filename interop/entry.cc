// lfd_interop_entry: the table liblfd calls (lfd_interop.h), format
// detection, several files as one ranked dataset, and the translation of
// every failure into (status, message).
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>
#include <new>

#include "formats.h"

namespace lfd_interop {

namespace {

// HDF5 calls are serialized: Debian's libhdf5 is thread-safe, but one lock
// keeps a host's own HDF5 use and ours from interleaving error-stack state.
std::mutex g_mutex;

std::vector<std::string> split_list(const char* s) {
  std::vector<std::string> out;
  if (s == nullptr) return out;
  std::string cur;
  for (const char* p = s;; ++p) {
    if (*p == ',' || *p == '\0') {
      while (!cur.empty() && cur.back() == ' ') cur.pop_back();
      size_t lead = 0;
      while (lead < cur.size() && cur[lead] == ' ') ++lead;
      if (lead < cur.size()) out.push_back(cur.substr(lead));
      cur.clear();
      if (*p == '\0') break;
    } else {
      cur += *p;
    }
  }
  return out;
}

bool ends_with(const std::string& s, const char* tail) {
  const size_t n = std::strlen(tail);
  return s.size() >= n && s.compare(s.size() - n, n, tail) == 0;
}

// The format of `path` (a directory is a Minari dataset) by its extension or,
// for HDF5, its keys.
uint32_t detect(const std::string& path, bool is_dir) {
  if (is_dir) return LFD_FORMAT_MINARI;
  if (ends_with(path, ".npz")) return LFD_FORMAT_NPZ;
  if (ends_with(path, ".csv")) return LFD_FORMAT_CSV;
  H5Reader r(path);
  if (r.is_group("data")) return LFD_FORMAT_ROBOMIMIC;
  if (r.exists("observations")) return LFD_FORMAT_D4RL;
  for (const std::string& c : r.children("/"))
    if (c.compare(0, 8, "episode_") == 0) return LFD_FORMAT_MINARI;
  fail(LFD_E_FORMAT,
       "%s: an HDF5 file of no known layout (expected 'observations' for D4RL, 'data/demo_N' for "
       "robomimic, or 'episode_N' groups for Minari); give the format explicitly",
       path.c_str());
}

Data read_one(const std::string& path, const lfd_import_options& o) {
  // A FIFO or device would block or never end a read: only regular files
  // (and a Minari dataset's directory) are opened.
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    fail(LFD_E_IO, "%s: cannot read it: %s", path.c_str(), std::strerror(errno));
  if (!S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))
    fail(LFD_E_IO, "%s is not a regular file or a directory", path.c_str());
  const uint32_t format =
      o.format == LFD_FORMAT_AUTO ? detect(path, S_ISDIR(st.st_mode)) : o.format;
  const std::vector<std::string> keys = split_list(o.obs_keys);
  const std::vector<std::string> masks = split_list(o.levels_from_mask);
  if (!masks.empty() && format != LFD_FORMAT_ROBOMIMIC)
    fail(LFD_E_INVALID_ARGUMENT, "%s: levels from masks are a robomimic option; this file is "
         "read as another format", path.c_str());
  switch (format) {
    case LFD_FORMAT_MINARI: return read_minari(path, keys);
    case LFD_FORMAT_D4RL: return read_d4rl(path);
    case LFD_FORMAT_ROBOMIMIC: return read_robomimic(path, keys, masks);
    case LFD_FORMAT_NPZ: return read_npz(path);
    case LFD_FORMAT_CSV: return read_csv(path);
    default: fail(LFD_E_INVALID_ARGUMENT, "unknown format %u", format);
  }
}

lfd_status run(char* err, const std::function<void()>& body) {
  try {
    body();
    return LFD_OK;
  } catch (const Failure& f) {
    std::snprintf(err, LFD_INTEROP_ERROR_MAX, "%s", f.what());
    return f.status;
  } catch (const std::bad_alloc&) {
    std::snprintf(err, LFD_INTEROP_ERROR_MAX, "out of memory while converting the dataset");
    return LFD_E_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    std::snprintf(err, LFD_INTEROP_ERROR_MAX, "internal error in liblfd_interop: %s", e.what());
    return LFD_E_INTERNAL;
  } catch (...) {
    std::snprintf(err, LFD_INTEROP_ERROR_MAX, "internal error in liblfd_interop");
    return LFD_E_INTERNAL;
  }
}

lfd_status import_files(const char* const* paths, uint32_t n_paths,
                        const lfd_import_options* options, lfd_dataset** out, char* err) {
  return run(err, [&] {
    std::lock_guard<std::mutex> lock(g_mutex);
    Data all;
    for (uint32_t i = 0; i < n_paths; ++i) {
      Data d = read_one(paths[i], *options);
      if (n_paths > 1)
        for (Episode& e : d.episodes) e.level = static_cast<int32_t>(i);
      else if (!d.levels_given)
        for (Episode& e : d.episodes) e.level = options->level;
      if (i == 0) {
        all = std::move(d);
        continue;
      }
      if (d.obs_dim != all.obs_dim || d.act_dim != all.act_dim || d.n_actions != all.n_actions)
        fail(LFD_E_DIMENSION,
             "%s has %u observation and %u action values%s; %s has %u and %u%s: files of one "
             "dataset must share their spaces",
             paths[i], d.obs_dim, d.act_dim, d.n_actions ? " (discrete)" : "", paths[0],
             all.obs_dim, all.act_dim, all.n_actions ? " (discrete)" : "");
      for (Episode& e : d.episodes) all.episodes.push_back(std::move(e));
    }
    *out = to_lfd(all, n_paths == 1 ? std::string(paths[0]) : "the imported files");
  });
}

lfd_status export_file(const lfd_dataset* ds, uint32_t format, const char* path, char* err) {
  return run(err, [&] {
    std::lock_guard<std::mutex> lock(g_mutex);
    const Data d = from_lfd(ds);
    if (d.episodes.empty())
      fail(LFD_E_INVALID_ARGUMENT, "the dataset has no complete episode to export");
    switch (format) {
      case LFD_FORMAT_MINARI: write_minari(d, path); break;
      case LFD_FORMAT_D4RL: write_d4rl(d, path); break;
      case LFD_FORMAT_NPZ: write_npz(d, path); break;
      case LFD_FORMAT_CSV: write_csv(d, path); break;
      default:
        fail(LFD_E_UNSUPPORTED, "format %u cannot be written", format);
    }
  });
}

const lfd_interop_table kTable = {sizeof(lfd_interop_table), LFD_INTEROP_ABI_VERSION,
                                  "minari,d4rl,robomimic,npz,csv", import_files, export_file};

}  // namespace

}  // namespace lfd_interop

extern "C" __attribute__((visibility("default"))) const lfd_interop_table* lfd_interop_entry(
    uint32_t lfd_abi_version) {
  return lfd_abi_version >= 3 ? &lfd_interop::kTable : nullptr;
}
