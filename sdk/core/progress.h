// Rate-limited progress reporting to a host callback, with cancellation.
#ifndef LFD_SDK_CORE_PROGRESS_H_
#define LFD_SDK_CORE_PROGRESS_H_

#include <chrono>
#include <cmath>
#include <cstdint>

#include "lfd/lfd.h"

namespace lfd {

class ProgressReporter {
 public:
  ProgressReporter(lfd_progress_fn fn, void* user, const char* phase, uint64_t total,
                   double interval_seconds = 0.1);
  // Calls the host at most every interval (and always when force is true);
  // throws Error(LFD_E_CANCELLED) when it asks to stop.
  void report(uint64_t done, double loss = NAN, double value = NAN, bool force = false);
  double elapsed() const;
  void set_total(uint64_t total) { total_ = total; }
  // report(done) passes done - offset to the host (units done in this call).
  void set_offset(uint64_t offset) { offset_ = offset; }

 private:
  lfd_progress_fn fn_;
  void* user_;
  const char* phase_;
  uint64_t total_;
  uint64_t offset_ = 0;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace lfd

#endif  // LFD_SDK_CORE_PROGRESS_H_
