#include "core/plugin.h"

#include <dirent.h>
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <set>

#include "core/error.h"
#include "core/text.h"

namespace lfd {

namespace {

// The directory of the object this code was linked into (liblfd.so for a
// host; the test executable for unit tests).
std::string own_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&plugin_search_dirs), &info) == 0 ||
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

}  // namespace

std::vector<std::string> plugin_search_dirs() {
  const char* env = std::getenv("LFD_ADAPTER_PATH");
  std::vector<std::string> dirs = split_nonempty(env ? env : "", ':');
  const std::string own = own_dir();
  if (!own.empty() && std::find(dirs.begin(), dirs.end(), own) == dirs.end())
    dirs.push_back(own);
  return dirs;
}

LoadedPlugin load_plugin(const std::string& name, const char* symbol, const std::string& kind,
                         const std::string& hint) {
  const std::vector<std::string> dirs = plugin_search_dirs();
  const std::string base = "liblfd_" + name + ".so";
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
      void* entry = dlsym(lib, symbol);
      if (entry == nullptr)
        fail(LFD_E_UNSUPPORTED, "%s is not an lfd %s library: it has no symbol %s", path.c_str(),
             kind.c_str(), symbol);
      return LoadedPlugin{path, entry};
    }
  }
  if (!refusals.empty())
    fail(LFD_E_UNSUPPORTED, "the %s library %s could not be loaded: %s", kind.c_str(),
         base.c_str(), join(refusals, "; ").c_str());
  fail(LFD_E_UNSUPPORTED,
       "%s needs the %s library %s, which was not found in %s (set LFD_ADAPTER_PATH to the "
       "directory that holds it)",
       hint.c_str(), kind.c_str(), base.c_str(), dirs.empty() ? "(no directory)" : join(dirs, ", ").c_str());
}

std::vector<std::string> installed_plugin_names() {
  std::set<std::string> found;
  for (const std::string& dir : plugin_search_dirs()) {
    DIR* d = opendir(dir.c_str());
    if (d == nullptr) continue;
    while (const dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      const std::string head = "liblfd_";
      size_t end = n.find(".so");
      if (n.compare(0, head.size(), head) != 0 || end == std::string::npos) continue;
      if (n.substr(end) != ".so" && n.substr(end) != ".so.1") continue;
      const std::string name = n.substr(head.size(), end - head.size());
      bool plain = !name.empty();
      for (char c : name)
        if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
          plain = false;
      if (plain) found.insert(name);
    }
    closedir(d);
  }
  return std::vector<std::string>(found.begin(), found.end());
}

}  // namespace lfd
