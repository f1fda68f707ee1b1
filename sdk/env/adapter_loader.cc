#include "env/adapter_loader.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>

#include "core/error.h"
#include "core/plugin.h"
#include "core/text.h"
#include "env/callback_env.h"

namespace lfd {

namespace {

std::mutex g_mutex;
std::map<std::string, LoadedAdapter>& loaded() {
  static auto* m = new std::map<std::string, LoadedAdapter>();  // never destroyed: libraries stay
  return *m;
}

LoadedAdapter open_adapter(const std::string& prefix) {
  LoadedPlugin lib =
      load_plugin(prefix, LFD_ADAPTER_ENTRY_SYMBOL, "adapter", "env prefix '" + prefix + ":'");
  auto entry = reinterpret_cast<lfd_adapter_entry_fn>(lib.entry);
  const lfd_adapter_table* t = entry(LFD_ABI_VERSION);
  if (t == nullptr || t->struct_size < sizeof(lfd_adapter_table) ||
      t->abi_version != LFD_ADAPTER_ABI_VERSION || t->create == nullptr ||
      t->describe == nullptr || t->prefix == nullptr || prefix != t->prefix)
    fail(LFD_E_UNSUPPORTED,
         "%s does not serve this liblfd (ABI %d, adapter table version %d, prefix '%s')",
         lib.path.c_str(), LFD_ABI_VERSION, LFD_ADAPTER_ABI_VERSION, prefix.c_str());
  // The library stays loaded: envs it made may live as long as the host.
  LoadedAdapter a;
  a.prefix = prefix;
  a.path = lib.path;
  a.table = t;
  a.tasks = split_nonempty(t->tasks ? t->tasks : "", ',');
  return a;
}

}  // namespace

std::vector<std::string> adapter_search_dirs() { return plugin_search_dirs(); }

const LoadedAdapter& load_adapter(const std::string& prefix) {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = loaded().find(prefix);
  if (it != loaded().end()) return it->second;
  LoadedAdapter a = open_adapter(prefix);
  return loaded().emplace(prefix, std::move(a)).first->second;
}

std::vector<std::string> installed_adapter_prefixes() {
  // liblfd_interop (dataset formats) and liblfd_runtime are not adapters.
  std::vector<std::string> names = installed_plugin_names();
  names.erase(std::remove_if(names.begin(), names.end(),
                             [](const std::string& n) { return n == "interop" || n == "runtime"; }),
              names.end());
  return names;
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
