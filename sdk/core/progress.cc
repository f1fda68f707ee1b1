#include "core/progress.h"

#include "core/error.h"

namespace lfd {

ProgressReporter::ProgressReporter(lfd_progress_fn fn, void* user, const char* phase,
                                   uint64_t total, double interval_seconds)
    : fn_(fn), user_(user), phase_(phase), total_(total), interval_(interval_seconds) {
  start_ = last_ = std::chrono::steady_clock::now();
}

double ProgressReporter::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressReporter::report(uint64_t done, double loss, double value, bool force) {
  if (!fn_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  lfd_progress p;
  p.struct_size = sizeof p;
  p.reserved = 0;
  p.done = done >= offset_ ? done - offset_ : 0;
  p.total = total_;
  p.elapsed_seconds = std::chrono::duration<double>(now - start_).count();
  p.loss = loss;
  p.value = value;
  p.phase = phase_;
  if (fn_(&p, user_) != 0) fail(LFD_E_CANCELLED, "%s cancelled by the progress callback", phase_);
}

}  // namespace lfd
