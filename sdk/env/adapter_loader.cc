#include "env/adapter_loader.h"

#include <dirent.h>
#include <unistd.h>
#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>

#include "core/error.h"
#include "core/text.h"
#include "env/callback_env.h"

namespace lfd {

namespace {

std::mutex g_mutex;
std::map<std::string, LoadedAdapter>& loaded() {
  static auto* m = new std::map<std::string, LoadedAdapter>();  // never destroyed: libraries stay
  return *m;
}

// The directory of the object this code was linked into (liblfd.so for a
// host; the test executable for unit tests).
std::string own_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&adapter_search_dirs), &info) == 0 ||
      info.dli_fname == nullptr)
    return std::string();
  std::string path = info.dli_fname;
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

LoadedAdapter open_adapter(const std::string& prefix) {
  const std::vector<std::string> dirs = adapter_search_dirs();
  const std::string base = "liblfd_" + prefix + ".so";
  std::vector<std::string> refusals;
  for (const std::string& dir : dirs) {
    for (const std::string& file : {base + ".1", base}) {
      const std::string path = dir + "/" + file;
      if (access(path.c_str(), F_OK) != 0) continue;
      dlerror();
      void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (lib == nullptr) {
        const char* why = dlerror();
        refusals.push_back(path + ": " + (why ? why : "dlopen failed"));
        continue;
      }
      auto entry =
          reinterpret_cast<lfd_adapter_entry_fn>(dlsym(lib, LFD_ADAPTER_ENTRY_SYMBOL));
      if (entry == nullptr)
        fail(LFD_E_UNSUPPORTED, "%s is not an lfd adapter: it has no symbol %s", path.c_str(),
             LFD_ADAPTER_ENTRY_SYMBOL);
      const lfd_adapter_table* t = entry(LFD_ABI_VERSION);
      if (t == nullptr || t->struct_size < sizeof(lfd_adapter_table) ||
          t->abi_version != LFD_ADAPTER_ABI_VERSION || t->create == nullptr ||
          t->describe == nullptr || t->prefix == nullptr || prefix != t->prefix)
        fail(LFD_E_UNSUPPORTED,
             "%s does not serve this liblfd (ABI %d, adapter table version %d, prefix '%s')",
             path.c_str(), LFD_ABI_VERSION, LFD_ADAPTER_ABI_VERSION, prefix.c_str());
      // The library stays loaded: envs it made may live as long as the host.
      LoadedAdapter a;
      a.prefix = prefix;
      a.path = path;
      a.table = t;
      a.tasks = split_nonempty(t->tasks ? t->tasks : "", ',');
      return a;
    }
  }
  if (!refusals.empty())
    fail(LFD_E_UNSUPPORTED, "the adapter library for '%s:' could not be loaded: %s",
         prefix.c_str(), join(refusals, "; ").c_str());
  fail(LFD_E_UNSUPPORTED,
       "env prefix '%s:' needs the adapter library %s, which was not found in %s (set "
       "LFD_ADAPTER_PATH to the directory that holds it)",
       prefix.c_str(), base.c_str(), dirs.empty() ? "(no directory)" : join(dirs, ", ").c_str());
}

}  // namespace

std::vector<std::string> adapter_search_dirs() {
  std::vector<std::string> dirs = split_nonempty(std::getenv("LFD_ADAPTER_PATH") ? std::getenv("LFD_ADAPTER_PATH") : "", ':');
  const std::string own = own_dir();
  if (!own.empty() && std::find(dirs.begin(), dirs.end(), own) == dirs.end())
    dirs.push_back(own);
  return dirs;
}

const LoadedAdapter& load_adapter(const std::string& prefix) {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = loaded().find(prefix);
  if (it != loaded().end()) return it->second;
  LoadedAdapter a = open_adapter(prefix);
  return loaded().emplace(prefix, std::move(a)).first->second;
}

std::vector<std::string> installed_adapter_prefixes() {
  std::set<std::string> found;
  for (const std::string& dir : adapter_search_dirs()) {
    DIR* d = opendir(dir.c_str());
    if (d == nullptr) continue;
    while (const dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      const std::string head = "liblfd_";
      size_t end = n.find(".so");
      if (n.compare(0, head.size(), head) != 0 || end == std::string::npos) continue;
      if (n.substr(end) != ".so" && n.substr(end) != ".so.1") continue;
      const std::string prefix = n.substr(head.size(), end - head.size());
      bool plain = !prefix.empty();
      for (char c : prefix)
        if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
          plain = false;
      if (plain) found.insert(prefix);
    }
    closedir(d);
  }
  return std::vector<std::string>(found.begin(), found.end());
}

std::unique_ptr<Env> make_adapter_env(const std::string& prefix, const std::string& name,
                                      const Config& options) {
  const LoadedAdapter& a = load_adapter(prefix);
  std::vector<const char*> keys, values;
  std::string canonical = prefix + ":" + name;
  for (const auto& kv : options) {  // Config is a sorted map
    keys.push_back(kv.first.c_str());
    values.push_back(kv.second.c_str());
    canonical += (keys.size() == 1 ? "?" : "&") + kv.first + "=" + kv.second;
  }
  lfd_env_callbacks cb{};
  void* user = nullptr;
  char err[LFD_ADAPTER_ERROR_MAX] = {0};
  const lfd_status rc =
      a.table->create(name.c_str(), static_cast<uint32_t>(keys.size()), keys.data(),
                      values.data(), &cb, &user, err);
  if (rc != LFD_OK) {
    err[LFD_ADAPTER_ERROR_MAX - 1] = '\0';
    const lfd_status code = rc == LFD_E_NOT_FOUND || rc == LFD_E_CONFIG || rc == LFD_E_FORMAT ||
                                    rc == LFD_E_IO || rc == LFD_E_OUT_OF_MEMORY ||
                                    rc == LFD_E_INVALID_ARGUMENT
                                ? rc
                                : LFD_E_INTERNAL;
    fail(code, "%s", err[0] ? err : "the adapter refused the task without a message");
  }
  // The adapter's shape name is replaced by the canonical spec.
  if (canonical.size() >= LFD_NAME_MAX) canonical = prefix + ":" + name;
  cb.name = canonical.c_str();
  try {
    return make_callback_env(cb, user);
  } catch (...) {
    if (cb.destroy != nullptr) cb.destroy(user);
    throw;
  }
}

std::string describe_adapter_task(const std::string& prefix, const std::string& name) {
  const LoadedAdapter& a = load_adapter(prefix);
  std::vector<char> buf(4096);
  char err[LFD_ADAPTER_ERROR_MAX] = {0};
  for (;;) {
    const lfd_status rc = a.table->describe(name.c_str(), buf.data(), buf.size(), err);
    if (rc == LFD_OK) {
      buf.back() = '\0';
      return std::string(buf.data());
    }
    if (rc == LFD_E_INVALID_ARGUMENT && buf.size() < (1u << 20)) {
      buf.resize(buf.size() * 4);
      continue;
    }
    err[LFD_ADAPTER_ERROR_MAX - 1] = '\0';
    fail(rc == LFD_E_NOT_FOUND ? LFD_E_NOT_FOUND : LFD_E_INTERNAL, "%s",
         err[0] ? err : "the adapter could not describe the task");
  }
}

}  // namespace lfd
