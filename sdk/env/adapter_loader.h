// Finds, loads and keeps the adapter libraries (liblfd_<prefix>.so) behind
// env specs with a prefix other than "builtin" (lfd_adapter.h is the
// contract). Libraries are looked for in each directory of LFD_ADAPTER_PATH
// (':'-separated), then in the directory liblfd itself was loaded from; a
// loaded library stays loaded for the life of the process.
#ifndef LFD_SDK_ENV_ADAPTER_LOADER_H_
#define LFD_SDK_ENV_ADAPTER_LOADER_H_

#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "env/env.h"
#include "lfd/lfd_adapter.h"

namespace lfd {

struct LoadedAdapter {
  std::string prefix;
  std::string path;                // the file that was loaded
  const lfd_adapter_table* table = nullptr;
  std::vector<std::string> tasks;  // without the prefix
};

// The directories searched, in order.
std::vector<std::string> adapter_search_dirs();

// Loads (once) the adapter for `prefix`. LFD_E_UNSUPPORTED naming the
// library and the directories searched when it is not found, or when it
// does not serve this liblfd (missing entry, ABI mismatch), with dlerror's
// words when the loader refused it.
const LoadedAdapter& load_adapter(const std::string& prefix);

// Prefixes of the adapter libraries present in the search directories
// (whether or not they load), sorted.
std::vector<std::string> installed_adapter_prefixes();

// An env of an adapter task, wrapped as a callback env named
// "prefix:name" (with the options, sorted, after '?').
std::unique_ptr<Env> make_adapter_env(const std::string& prefix, const std::string& name,
                                      const Config& options);

// The adapter's option description of a task (lfd_env_describe).
std::string describe_adapter_task(const std::string& prefix, const std::string& name);

}  // namespace lfd

#endif  // LFD_SDK_ENV_ADAPTER_LOADER_H_
