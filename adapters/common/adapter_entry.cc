#include "adapter_entry.h"

#include <cstring>
#include <mutex>

#include "adapter_error.h"

namespace lfd_adapter {

namespace {

// One table per adapter library (each library links its own copy of this
// file, so statics here are per adapter).
struct Table {
  std::string prefix;
  std::string task_list;
  std::vector<TaskEntry> tasks;
  lfd_adapter_table entry{};
};

Table* g_table = nullptr;
std::once_flag g_once;

void write_error(char* err, const std::string& msg) {
  if (err == nullptr) return;
  const size_t n = std::min(msg.size(), static_cast<size_t>(LFD_ADAPTER_ERROR_MAX - 1));
  std::memcpy(err, msg.data(), n);
  err[n] = '\0';
}

// Runs body; on an exception writes its message to err and returns its code.
template <typename F>
lfd_status to_err(char* err, F&& body) noexcept {
  try {
    body();
    return LFD_OK;
  } catch (const AdapterError& e) {
    write_error(err, e.what());
    return e.status();
  } catch (const std::bad_alloc&) {
    write_error(err, "out of memory");
    return LFD_E_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    write_error(err, e.what());
    return LFD_E_INTERNAL;
  } catch (...) {
    write_error(err, "unknown internal error in an adapter");
    return LFD_E_INTERNAL;
  }
}

lfd_status describe(const char* task, char* buf, size_t capacity, char* err) {
  return to_err(err, [&] {
    if (task == nullptr || buf == nullptr) raise(LFD_E_INVALID_ARGUMENT, "task or buf is NULL");
    Options opts;
    create_task(g_table->tasks, g_table->prefix, task, opts);
    const std::string text = opts.describe();
    if (text.size() + 1 > capacity)
      raise(LFD_E_INVALID_ARGUMENT, "the description of %s:%s needs %zu bytes; buffer has %zu",
            g_table->prefix.c_str(), task, text.size() + 1, capacity);
    std::memcpy(buf, text.c_str(), text.size() + 1);
  });
}

lfd_status create(const char* task, uint32_t n_options, const char* const* keys,
                  const char* const* values, lfd_env_callbacks* cb_out, void** user_out,
                  char* err) {
  return to_err(err, [&] {
    if (task == nullptr || cb_out == nullptr || user_out == nullptr)
      raise(LFD_E_INVALID_ARGUMENT, "task, cb_out or user_out is NULL");
    Options opts(n_options, keys, values);
    std::unique_ptr<AdapterEnv> env = create_task(g_table->tasks, g_table->prefix, task, opts);
    lfd_env_callbacks cb;
    void* user = fill_callbacks(std::move(env), &cb);
    *cb_out = cb;
    *user_out = user;
  });
}

}  // namespace

std::unique_ptr<AdapterEnv> create_task(const std::vector<TaskEntry>& tasks,
                                        const std::string& prefix, const std::string& name,
                                        Options& opts) {
  for (const TaskEntry& t : tasks) {
    if (t.name != name) continue;
    opts.set_owner(prefix + ":" + name);
    std::unique_ptr<AdapterEnv> env = t.create(opts);
    opts.finish();
    return env;
  }
  std::string known;
  for (const TaskEntry& t : tasks) known += (known.empty() ? "" : ", ") + prefix + ":" + t.name;
  raise(LFD_E_NOT_FOUND, "no task '%s:%s'; known tasks: %s", prefix.c_str(), name.c_str(),
        known.empty() ? "(none)" : known.c_str());
}

const lfd_adapter_table* adapter_table(const char* prefix,
                                 const std::function<std::vector<TaskEntry>()>& tasks,
                                 uint32_t lfd_abi_version) {
  if (lfd_abi_version < 1) return nullptr;
  try {
    std::call_once(g_once, [&] {
      auto* t = new Table;
      t->prefix = prefix;
      t->tasks = tasks();
      for (const TaskEntry& e : t->tasks) t->task_list += (t->task_list.empty() ? "" : ",") + e.name;
      t->entry.struct_size = sizeof(lfd_adapter_table);
      t->entry.abi_version = LFD_ADAPTER_ABI_VERSION;
      t->entry.prefix = t->prefix.c_str();
      t->entry.tasks = t->task_list.c_str();
      t->entry.describe = describe;
      t->entry.create = create;
      g_table = t;  // lives for the life of the process, like the library
    });
  } catch (...) {
    return nullptr;
  }
  return g_table == nullptr ? nullptr : &g_table->entry;
}

}  // namespace lfd_adapter
