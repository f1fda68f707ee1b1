// One updating progress line on stderr for long commands (record, train,
// eval), shown only when stderr is a terminal so pipes and CI stay quiet.
#ifndef LFD_SDK_CLI_PROGRESS_PRINTER_H_
#define LFD_SDK_CLI_PROGRESS_PRINTER_H_

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

#include "lfd/lfd.h"

namespace lfd::cli {

// Installs a SIGINT handler that makes every progress callback ask lfd to
// stop, so Ctrl-C ends a long call cleanly with LFD_E_CANCELLED.
void install_interrupt_handler();

class ProgressPrinter {
 public:
  // `label` starts the line ("train", "record level 1"). `unit` names what
  // lfd counts ("steps", "episodes"). Enabled iff stderr is a terminal.
  explicit ProgressPrinter(std::string label, std::string unit = "");
  ~ProgressPrinter();
  ProgressPrinter(const ProgressPrinter&) = delete;
  ProgressPrinter& operator=(const ProgressPrinter&) = delete;

  // An lfd_progress_fn; `self` is a ProgressPrinter*.
  static int32_t callback(const lfd_progress* progress, void* self);

  void update(const lfd_progress& progress);
  // After the call succeeded: redraws the line at done = total, since lfd's
  // reports are sampled and the last one may fall short of the end.
  void complete();
  // Ends the line, if one was drawn.
  void finish();

  bool enabled() const { return enabled_; }
  uint64_t done() const { return done_; }
  double loss() const { return loss_; }
  double value() const { return value_; }
  double elapsed_seconds() const { return elapsed_; }

  // The line update() would draw; public so that it can be reasoned about
  // without a terminal.
  static std::string format_line(const std::string& label, const std::string& unit,
                                 const std::string& phase, uint64_t done, uint64_t total,
                                 double elapsed, double loss, double value);

 private:
  std::string label_;
  std::string unit_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::string phase_;
  uint64_t total_ = 0;
  uint64_t done_ = 0;
  double loss_ = NAN;
  double value_ = NAN;
  double elapsed_ = 0.0;
};

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_PROGRESS_PRINTER_H_
