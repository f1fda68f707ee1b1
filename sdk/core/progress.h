// Rate-limited progress reporting to a host callback, with cancellation.
#ifndef LFD_SDK_CORE_PROGRESS_H_
#define LFD_SDK_CORE_PROGRESS_H_

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

#include "lfd/lfd.h"

namespace lfd {

class ProgressReporter {
 public:
  ProgressReporter(lfd_progress_fn fn, void* user, const char* phase, uint64_t total,
                   double interval_seconds = 0.1);
  // Calls the host at most every interval (and always when force is true);
  // throws Error(LFD_E_CANCELLED) when it asks to stop (when pausable, a
  // LFD_PROGRESS_PAUSE answer is recorded instead: see pause_requested).
  void report(uint64_t done, double loss = NAN, double value = NAN, bool force = false);
  // Calls the host once regardless of the interval, with the loss and value
  // of the latest report() (sent or not), and ignores its answer: the last
  // report of a call that is ending anyway.
  void notify(uint64_t done);
  double elapsed() const;
  // The loss and value of the latest report() (sent or not).
  double last_loss() const { return last_loss_; }
  double last_value() const { return last_value_; }
  void set_total(uint64_t total) { total_ = total; }
  // report(done) passes done - offset to the host (units done in this call).
  void set_offset(uint64_t offset) { offset_ = offset; }

  // What the next reports show: the learner's stage ("" = a learner with
  // one stage) and the names of `loss` and `value` ("" = unnamed). Learners
  // set them where their stage begins; a learner that runs another (vins
  // runs bc) sets the stage and lets the inner one name its numbers.
  void set_stage(std::string stage) { stage_ = std::move(stage); }
  void set_names(std::string loss_name, std::string value_name) {
    loss_name_ = std::move(loss_name);
    value_name_ = std::move(value_name);
  }

  // Learner::train accepts LFD_PROGRESS_PAUSE: the learner stops at the end
  // of the current iteration, a resume point.
  void set_pausable(bool pausable) { pausable_ = pausable; }
  bool pause_requested() const { return pause_requested_; }

 private:
  // Fills and sends one lfd_progress; returns the host's answer.
  int32_t send(uint64_t done, double loss, double value,
               std::chrono::steady_clock::time_point now);
  lfd_progress_fn fn_;
  void* user_;
  const char* phase_;
  uint64_t total_;
  uint64_t offset_ = 0;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_;
  std::string stage_, loss_name_, value_name_;
  double last_loss_ = NAN, last_value_ = NAN;
  bool pausable_ = false;
  bool pause_requested_ = false;
};

}  // namespace lfd

#endif  // LFD_SDK_CORE_PROGRESS_H_
