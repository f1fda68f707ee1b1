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

int32_t ProgressReporter::send(uint64_t done, double loss, double value,
                               std::chrono::steady_clock::time_point now) {
  lfd_progress p;
  p.struct_size = sizeof p;
  p.reserved = 0;
  p.done = done >= offset_ ? done - offset_ : 0;
  p.total = total_;
  p.elapsed_seconds = std::chrono::duration<double>(now - start_).count();
  p.loss = loss;
  p.value = value;
  p.phase = phase_;
  p.stage = stage_.empty() ? nullptr : stage_.c_str();
  // A name is given only with its number, so a host never labels a blank.
  p.loss_name = std::isnan(loss) ? nullptr : loss_name_.empty() ? "loss" : loss_name_.c_str();
  p.value_name = std::isnan(value) || value_name_.empty() ? nullptr : value_name_.c_str();
  return fn_(&p, user_);
}

void ProgressReporter::report(uint64_t done, double loss, double value, bool force) {
  if (!fn_) return;
  last_loss_ = loss;
  last_value_ = value;
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  const int32_t answer = send(done, loss, value, now);
  if (answer == 0) return;
  if (answer == LFD_PROGRESS_PAUSE && pausable_) {
    pause_requested_ = true;
    return;
  }
  fail(LFD_E_CANCELLED, "%s cancelled by the progress callback", phase_);
}

void ProgressReporter::notify(uint64_t done) {
  if (!fn_) return;
  last_ = std::chrono::steady_clock::now();
  send(done, last_loss_, last_value_, last_);
}

}  // namespace lfd
