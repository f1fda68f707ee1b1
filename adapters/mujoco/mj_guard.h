// Guarded MuJoCo calls (DESIGN §2). MuJoCo 2.2 reports a fatal error by
// calling mju_error, whose default prints, waits on stdin and exit(1)s; it
// never returns to the caller. Every MuJoCo call the adapter makes that can
// reach mju_error runs inside guarded(): for the duration of the call the
// process-wide mju_user_error hook points to a handler that copies MuJoCo's
// message to thread-local storage and longjmps back to a setjmp taken just
// before the call, and guarded() then throws AdapterError with that message.
// mju_user_warning is redirected the same way: warnings are captured to a
// thread-local message (last_warning()), never printed.
//
// Rules for the callable given to guarded():
//  - it calls MuJoCo C functions on plain pointers and holds no object with
//    a destructor (a longjmp out of it skips destructors), and
//  - it does not throw.
// The setjmp itself sits in run_frame(), a frame with no RAII objects.
//
// Threads. mju_user_error / mju_user_warning are process globals in MuJoCo
// 2.2 (not thread-local), so the hooks are installed with a reference count
// under a mutex: the first guarded call in the process saves whatever the
// host had installed and installs the adapter's handlers, the last one to
// leave restores the host's. Concurrent guarded calls on several threads are
// safe: each thread's handler finds that thread's own innermost frame
// (thread-local), so an error longjmps only within the thread that raised
// it. An error raised on a thread that is NOT inside a guarded call (say the
// host's own mj_step) while another thread is inside one goes to the host's
// saved handler if it had one; if it had none, the handler does what MuJoCo
// itself would have done except waiting on stdin: it logs to MUJOCO_LOG.TXT
// (mju_writeLog) and exits(1). Unguarded warnings in that window go to the
// host's saved warning handler, or only to MUJOCO_LOG.TXT. The saved handlers
// are read atomically and kept after the last guarded call leaves, so a host
// thread that entered the adapter's handler just before the hooks were
// restored still reaches the host's own.
// MuJoCo's model compiler (inside mj_loadXML) swaps the same globals to its
// own exception-throwing handlers while it compiles; an error raised on
// another thread during that window would be thrown as a C++ exception
// through MuJoCo's C frames, so do not load models while another thread
// steps (envs are created before they are stepped in practice).
// Nested guarded calls on one thread (a guarded call made from inside a
// MuJoCo callback of another) work: the innermost frame catches.
#ifndef LFD_ADAPTERS_MUJOCO_MJ_GUARD_H_
#define LFD_ADAPTERS_MUJOCO_MJ_GUARD_H_

#include <mujoco/mujoco.h>

#include <csetjmp>

#include "lfd/lfd.h"

namespace lfd_mujoco {

namespace internal {

struct Frame {
  std::jmp_buf env;
  Frame* prev = nullptr;
};

// Push / pop the calling thread's frame and install / restore the hooks.
void enter(Frame* f) noexcept;
void leave(Frame* f) noexcept;
// Throws AdapterError(code, "<what>: MuJoCo error: <message>").
[[noreturn]] void fail(const char* what, lfd_status code);

// The only frame with a setjmp. No RAII objects here, and nothing modified
// between setjmp and longjmp is read afterwards.
template <typename Fn>
__attribute__((noinline)) bool run_frame(Frame* f, Fn* fn) {
  if (setjmp(f->env) != 0) return false;
  (*fn)();
  return true;
}

}  // namespace internal

// Runs fn() with MuJoCo errors turned into AdapterError(code) carrying
// MuJoCo's message; `what` names the call in the message ("mj_step").
template <typename Fn>
void guarded(const char* what, lfd_status code, Fn&& fn) {
  internal::Frame frame;
  internal::enter(&frame);
  bool ok = false;
  try {
    ok = internal::run_frame(&frame, &fn);
  } catch (...) {
    internal::leave(&frame);
    throw;
  }
  internal::leave(&frame);
  if (!ok) internal::fail(what, code);
}

template <typename Fn>
void guarded(const char* what, Fn&& fn) {
  guarded(what, LFD_E_INTERNAL, static_cast<Fn&&>(fn));
}

// The first warning MuJoCo raised on this thread since clear_warning()
// ("" if none). Guarded calls capture warnings here instead of printing.
const char* last_warning() noexcept;
// Number of warnings captured on this thread since clear_warning().
int warning_count() noexcept;
void clear_warning() noexcept;

// The guarded forms of the calls the adapter makes. Each throws
// AdapterError; a failed call on `d` restores d->pstack (MuJoCo's stack
// marks are skipped by the longjmp) so the data stays usable for a reset.
//
// LFD_E_FORMAT with MuJoCo's error buffer when it refuses the file.
mjModel* load_xml(const char* file, const mjVFS* vfs);
mjData* make_data(const mjModel* m);
void reset_data(const mjModel* m, mjData* d);
void forward(const mjModel* m, mjData* d);
// n mj_step calls inside one guard (one setjmp per env step).
void step(const mjModel* m, mjData* d, int n);
// Never throw (a failure while freeing leaves the memory to the process).
void delete_model(mjModel* m) noexcept;
void delete_data(mjData* d) noexcept;

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_MJ_GUARD_H_
