#include "mj_guard.h"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "adapter_error.h"

namespace lfd_mujoco {

namespace internal {
namespace {

constexpr size_t kMessageMax = 1024;

thread_local Frame* tl_top = nullptr;
thread_local char tl_error[kMessageMax];
thread_local char tl_warning[kMessageMax];
thread_local int tl_warning_count = 0;

// Installation state of the process-wide hooks (see mj_guard.h).
std::mutex g_mutex;
int g_active = 0;  // guarded calls in progress, all threads
// The host's hooks, written under g_mutex and read by the handlers without
// it: a thread outside any guarded call (the host's own MuJoCo call) may be
// in our handler at any moment, also just after the last guarded call on
// another thread has restored the host's hooks. So they are atomic, and kept
// (not cleared) when the last guarded call leaves: such a late handler still
// forwards to the host's handler instead of logging and exiting.
using Hook = void (*)(const char*);
std::atomic<Hook> g_saved_error{nullptr};
std::atomic<Hook> g_saved_warning{nullptr};

void copy_message(char* dst, const char* msg) {
  if (msg == nullptr) msg = "(no message)";
  std::strncpy(dst, msg, kMessageMax - 1);
  dst[kMessageMax - 1] = '\0';
}

void on_error(const char* msg) {
  Frame* f = tl_top;
  if (f != nullptr) {
    copy_message(tl_error, msg);
    std::longjmp(f->env, 1);
  }
  // Not our thread's call: behave as if the adapter were not there.
  const Hook saved = g_saved_error.load(std::memory_order_acquire);
  if (saved != nullptr && saved != on_error) {
    saved(msg);
    return;
  }
  mju_writeLog("ERROR", msg);
  std::exit(1);
}

void on_warning(const char* msg) {
  if (tl_top != nullptr) {
    if (tl_warning_count++ == 0) copy_message(tl_warning, msg);
    return;
  }
  const Hook saved = g_saved_warning.load(std::memory_order_acquire);
  if (saved != nullptr && saved != on_warning) {
    saved(msg);
    return;
  }
  mju_writeLog("WARNING", msg);
}

}  // namespace

void enter(Frame* f) noexcept {
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (g_active++ == 0) {
      g_saved_error.store(mju_user_error, std::memory_order_release);
      g_saved_warning.store(mju_user_warning, std::memory_order_release);
    } else {
      // Someone replaced the hooks while guarded calls ran (the host, or
      // MuJoCo's compiler on another thread restoring its save): keep the
      // new ones as the host's, unless they are ours.
      if (mju_user_error != on_error)
        g_saved_error.store(mju_user_error, std::memory_order_release);
      if (mju_user_warning != on_warning)
        g_saved_warning.store(mju_user_warning, std::memory_order_release);
    }
    mju_user_error = on_error;
    mju_user_warning = on_warning;
  }
  f->prev = tl_top;
  tl_top = f;
}

void leave(Frame* f) noexcept {
  tl_top = f->prev;
  std::lock_guard<std::mutex> lock(g_mutex);
  if (--g_active == 0) {
    // The saved hooks stay: see g_saved_error.
    mju_user_error = g_saved_error.load(std::memory_order_relaxed);
    mju_user_warning = g_saved_warning.load(std::memory_order_relaxed);
  }
}

void fail(const char* what, lfd_status code) {
  lfd_adapter::raise(code, "%s: MuJoCo error: %s", what, tl_error);
}

}  // namespace internal

const char* last_warning() noexcept {
  return internal::tl_warning_count > 0 ? internal::tl_warning : "";
}
int warning_count() noexcept { return internal::tl_warning_count; }
void clear_warning() noexcept {
  internal::tl_warning_count = 0;
  internal::tl_warning[0] = '\0';
}

mjModel* load_xml(const char* file, const mjVFS* vfs) {
  // The compiler reports through `error`; its own handlers catch what it
  // raises while compiling. The guard catches anything else.
  static thread_local char error[1024];
  error[0] = '\0';
  mjModel* m = nullptr;
  mjModel** mp = &m;
  guarded("mj_loadXML", LFD_E_FORMAT,
          [=] { *mp = mj_loadXML(file, vfs, error, static_cast<int>(sizeof(error))); });
  if (m == nullptr)
    lfd_adapter::raise(LFD_E_FORMAT, "MuJoCo refused the model '%s': %s", file,
                       error[0] != '\0' ? error : "(no message)");
  return m;
}

mjData* make_data(const mjModel* m) {
  mjData* d = nullptr;
  mjData** dp = &d;
  guarded("mj_makeData", [=] { *dp = mj_makeData(m); });
  if (d == nullptr) lfd_adapter::raise(LFD_E_OUT_OF_MEMORY, "mj_makeData: MuJoCo returned NULL");
  return d;
}

namespace {

// Runs a call on d, restoring d->pstack if MuJoCo's error skipped its
// stack bookkeeping.
template <typename Fn>
void on_data(const char* what, mjData* d, Fn&& fn) {
  const int pstack = d->pstack;
  try {
    guarded(what, static_cast<Fn&&>(fn));
  } catch (...) {
    d->pstack = pstack;
    throw;
  }
}

}  // namespace

void reset_data(const mjModel* m, mjData* d) {
  on_data("mj_resetData", d, [=] { mj_resetData(m, d); });
}

void forward(const mjModel* m, mjData* d) {
  on_data("mj_forward", d, [=] { mj_forward(m, d); });
}

void step(const mjModel* m, mjData* d, int n) {
  on_data("mj_step", d, [=] {
    for (int i = 0; i < n; ++i) mj_step(m, d);
  });
}

void delete_model(mjModel* m) noexcept {
  if (m == nullptr) return;
  try {
    guarded("mj_deleteModel", [=] { mj_deleteModel(m); });
  } catch (...) {
  }
}

void delete_data(mjData* d) noexcept {
  if (d == nullptr) return;
  try {
    guarded("mj_deleteData", [=] { mj_deleteData(d); });
  } catch (...) {
  }
}

}  // namespace lfd_mujoco
