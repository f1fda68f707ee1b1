#include "progress_printer.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstddef>
#include <cstdio>
#include <cstring>

namespace lfd::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
volatile std::sig_atomic_t g_pausable = 0;  // a training call is running

void say(const char* text) {
  // write(2) is async-signal-safe; stdio is not.
  ssize_t ignored = write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

void on_sigint(int) {
  if (g_interrupted == 0) {
    g_interrupted = 1;
    if (g_pausable) say("\nlfd: Ctrl-C: stopping at the next resume point (Ctrl-C again to stop at once)\n");
  } else if (g_interrupted == 1) {
    g_interrupted = 2;
    if (g_pausable) say("\nlfd: Ctrl-C again: stopping at once, nothing will be saved\n");
  }
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

std::string format_rate(double per_second) {
  char buf[32];
  if (per_second >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.1fM", per_second / 1e6);
  } else if (per_second >= 1e4) {
    std::snprintf(buf, sizeof buf, "%.1fk", per_second / 1e3);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f", per_second);
  }
  return buf;
}

}  // namespace

int interrupted() { return static_cast<int>(g_interrupted); }

void install_interrupt_handler() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
}

ProgressPrinter::ProgressPrinter(std::string label, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), enabled_(isatty(STDERR_FILENO) == 1) {}

ProgressPrinter::~ProgressPrinter() {
  finish();
  if (pausable_) g_pausable = 0;
}

void ProgressPrinter::set_pausable(bool pausable) {
  pausable_ = pausable;
  g_pausable = pausable ? 1 : 0;
}

bool ProgressPrinter::paused() const { return paused_ && g_interrupted < 2; }

void ProgressPrinter::note(const std::string& message) {
  if (enabled_ && drawn_) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    drawn_ = false;
  }
  std::printf("%s\n", message.c_str());
  std::fflush(stdout);
}

int32_t ProgressPrinter::callback(const lfd_progress* progress, void* self) {
  auto* printer = static_cast<ProgressPrinter*>(self);
  if (progress != nullptr && printer != nullptr) printer->update(*progress);
  const int sigints = static_cast<int>(g_interrupted);
  const bool pausable = printer != nullptr && printer->pausable_;
  if (sigints >= 2 || (sigints == 1 && !pausable)) return 1;
  const bool mark = pausable && printer->pause_after_ > 0 && progress != nullptr &&
                    progress->done >= printer->pause_after_;
  if (sigints == 1 || mark) {
    printer->paused_ = true;
    return LFD_PROGRESS_PAUSE;
  }
  return 0;
}

std::string ProgressPrinter::format_line(const std::string& label, const std::string& unit,
                                         const std::string& phase, uint64_t done, uint64_t total,
                                         double elapsed, const Numbers& numbers) {
  std::string line = label;
  if (!numbers.stage.empty()) line += " [" + numbers.stage + "]";
  char buf[96];
  const std::string units = unit.empty() ? "" : " " + unit;
  if (total > 0) {
    std::snprintf(buf, sizeof buf, "  %llu/%llu%s (%3.0f%%)", static_cast<unsigned long long>(done),
                  static_cast<unsigned long long>(total), units.c_str(),
                  100.0 * static_cast<double>(done) / static_cast<double>(total));
  } else {
    std::snprintf(buf, sizeof buf, "  %llu%s", static_cast<unsigned long long>(done),
                  units.c_str());
  }
  line += buf;
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  if (elapsed > 0) line += "  " + format_rate(rate) + "/s";
  if (std::isfinite(numbers.loss)) {
    std::snprintf(buf, sizeof buf, " %.4g", numbers.loss);
    line += "  " + (numbers.loss_name.empty() ? std::string("loss") : numbers.loss_name) + buf;
  }
  if (std::isfinite(numbers.value)) {
    // Unnamed: record and eval report a return; a learner names its own.
    std::snprintf(buf, sizeof buf, " %.4g", numbers.value);
    const std::string name = !numbers.value_name.empty() ? numbers.value_name
                             : phase == "train"          ? "value"
                                                         : "return";
    line += "  " + name + buf;
  }
  line += "  " + format_duration(elapsed) + " elapsed";
  if (total > 0 && done < total && rate > 0) {
    line += ", " + format_duration(static_cast<double>(total - done) / rate) + " left";
  }
  return line;
}

void ProgressPrinter::update(const lfd_progress& progress) {
  done_ = progress.done;
  total_ = progress.total;
  phase_ = progress.phase != nullptr ? progress.phase : "";
  elapsed_ = progress.elapsed_seconds;
  // The 1.2 fields, when the library that called is new enough to send them.
  const bool named = progress.struct_size >= offsetof(lfd_progress, value_name) + sizeof(char*);
  const char* stage = named ? progress.stage : nullptr;
  stage_ = stage != nullptr ? stage : "";
  if (std::isfinite(progress.loss)) {
    loss_ = progress.loss;
    loss_name_ = named && progress.loss_name != nullptr ? progress.loss_name : "";
  }
  if (std::isfinite(progress.value)) {
    value_ = progress.value;
    value_name_ = named && progress.value_name != nullptr ? progress.value_name : "";
  }
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const bool last = progress.total > 0 && progress.done >= progress.total;
  if (drawn_ && !last && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const std::string phase = progress.phase != nullptr ? progress.phase : "";
  std::string unit = unit_;
  if (unit.empty() && phase == "train") unit = "steps";
  if (unit.empty() && (phase == "eval" || phase == "record")) unit = "episodes";
  const uint64_t shown_total = planned_ > 0 ? planned_ : base_ + progress.total;
  // After a checkpoint pause the call's own clock restarts: count from the first.
  const double elapsed =
      base_ > 0 ? std::chrono::duration<double>(now - start_).count() : progress.elapsed_seconds;
  const std::string line = format_line(label_, unit, phase, base_ + progress.done, shown_total,
                                       elapsed,
                                       {stage_, loss_, loss_name_, value_, value_name_});
  // A line longer than the terminal would wrap, and \r would then redraw
  // only its last row: cut it to the width.
  struct winsize ws {};
  std::string shown = line;
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1 && shown.size() >= ws.ws_col)
    shown.resize(ws.ws_col - 1u);
  // \r returns to the start, \033[K clears what a longer earlier line left.
  std::fprintf(stderr, "\r%s\033[K", shown.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressPrinter::complete() {
  if (!enabled_ || !drawn_ || total_ == 0 || done_ >= total_) return;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  lfd_progress last{};
  last.struct_size = sizeof last;
  last.done = last.total = total_;
  last.elapsed_seconds = std::max(elapsed_, wall);
  last.loss = loss_;
  last.value = value_;
  drawn_ = false;  // bypass the rate limit
  const std::string phase = phase_, stage = stage_, loss_name = loss_name_,
                    value_name = value_name_;
  last.phase = phase.c_str();
  last.stage = stage.empty() ? nullptr : stage.c_str();
  last.loss_name = loss_name.empty() ? nullptr : loss_name.c_str();
  last.value_name = value_name.empty() ? nullptr : value_name.c_str();
  update(last);
}

void ProgressPrinter::finish() {
  // The last state stays visible; the summary follows on stdout.
  if (enabled_ && drawn_) {
    std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  drawn_ = false;
}

}  // namespace lfd::cli
