// The lfd_adapter table of an adapter library, built from a list of tasks.
// An adapter defines its tasks and exports lfd_adapter_entry with
// LFD_DEFINE_ADAPTER_ENTRY(prefix, tasks()).
#ifndef LFD_ADAPTERS_COMMON_ADAPTER_ENTRY_H_
#define LFD_ADAPTERS_COMMON_ADAPTER_ENTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "adapter_env.h"
#include "adapter_options.h"
#include "lfd/lfd_adapter.h"

namespace lfd_adapter {

struct TaskEntry {
  std::string name;  // "hopper"
  // Reads its options with opts' getters (the same getters in the same
  // order whatever the values, so describe() can list them), and builds the
  // env. The caller runs opts.finish() after it.
  std::function<std::unique_ptr<AdapterEnv>(Options& opts)> create;
};

// Builds (once) and returns the table for `prefix`. `tasks` is called once.
const lfd_adapter_table* adapter_table(const char* prefix,
                                 const std::function<std::vector<TaskEntry>()>& tasks,
                                 uint32_t lfd_abi_version);

// Creates the env of task `name` (the adapter's exported create call):
// LFD_E_NOT_FOUND for an unknown task, listing the known ones.
std::unique_ptr<AdapterEnv> create_task(const std::vector<TaskEntry>& tasks,
                                        const std::string& prefix, const std::string& name,
                                        Options& opts);

}  // namespace lfd_adapter

// Defines the exported entry symbol. TASKS_FN: a function returning
// std::vector<lfd_adapter::TaskEntry>.
#define LFD_DEFINE_ADAPTER_ENTRY(PREFIX, TASKS_FN)                                 \
  extern "C" __attribute__((visibility("default"))) const lfd_adapter_table*            \
  lfd_adapter_entry(uint32_t lfd_abi_version) {                                   \
    return lfd_adapter::adapter_table(PREFIX, TASKS_FN, lfd_abi_version);         \
  }

#endif  // LFD_ADAPTERS_COMMON_ADAPTER_ENTRY_H_
