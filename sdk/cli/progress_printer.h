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
// stop, so Ctrl-C ends a long call cleanly with LFD_E_CANCELLED: training
// (a pausable printer) at its next resume point, anything else at once; a
// second Ctrl-C stops training at once too.
void install_interrupt_handler();
// How many times SIGINT arrived (0, 1, or 2 for "twice or more").
int interrupted();
// The exit code of a command stopped by Ctrl-C (128 + SIGINT, as shells use).
constexpr int kExitInterrupted = 130;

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

  // Training: Ctrl-C and the pause_after mark answer LFD_PROGRESS_PAUSE, so
  // the learner stops at its next resume point.
  void set_pausable(bool pausable);
  // The next call's reports count from `base` units already done, out of
  // `planned` in all (0 = the call's own total), for the line only.
  void set_base(uint64_t base, uint64_t planned) {
    base_ = base;
    planned_ = planned;
  }
  // Pause once the call has done `units` (0 = never); clears paused().
  void set_pause_after(uint64_t units) {
    pause_after_ = units;
    paused_ = false;
  }
  // The last call was asked to pause (and not, by a second Ctrl-C, to stop at once).
  bool paused() const;
  // Prints `message` on stdout as a line of its own (the progress line, if
  // drawn, is cleared first and redrawn by the next report).
  void note(const std::string& message);

  bool enabled() const { return enabled_; }
  uint64_t done() const { return done_; }
  uint64_t total() const { return total_; }
  double loss() const { return loss_; }
  double value() const { return value_; }
  // What lfd called them ("" when it did not say).
  const std::string& loss_name() const { return loss_name_; }
  const std::string& value_name() const { return value_name_; }
  double elapsed_seconds() const { return elapsed_; }

  // What a line shows besides the counts.
  struct Numbers {
    std::string stage;       // the learner's stage, "" = none
    double loss = NAN;
    std::string loss_name;   // "" = "loss"
    double value = NAN;
    std::string value_name;  // "" = "return" (eval, record) or "value"
  };
  // The line update() would draw; public so that it can be reasoned about
  // without a terminal.
  static std::string format_line(const std::string& label, const std::string& unit,
                                 const std::string& phase, uint64_t done, uint64_t total,
                                 double elapsed, const Numbers& numbers);

 private:
  std::string label_;
  std::string unit_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::string phase_;
  std::string stage_, loss_name_, value_name_;
  bool pausable_ = false;
  bool paused_ = false;
  uint64_t pause_after_ = 0;
  uint64_t base_ = 0, planned_ = 0;
  uint64_t total_ = 0;
  uint64_t done_ = 0;
  double loss_ = NAN;
  double value_ = NAN;
  double elapsed_ = 0.0;
};

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_PROGRESS_PRINTER_H_
