#include "progress_printer.h"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>

namespace lfd::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

void on_sigint(int) { g_interrupted = 1; }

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

void install_interrupt_handler() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
}

ProgressPrinter::ProgressPrinter(std::string label, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), enabled_(isatty(STDERR_FILENO) == 1) {}

ProgressPrinter::~ProgressPrinter() { finish(); }

int32_t ProgressPrinter::callback(const lfd_progress* progress, void* self) {
  if (progress != nullptr && self != nullptr) {
    static_cast<ProgressPrinter*>(self)->update(*progress);
  }
  return g_interrupted ? 1 : 0;
}

std::string ProgressPrinter::format_line(const std::string& label, const std::string& unit,
                                         const std::string& phase, uint64_t done, uint64_t total,
                                         double elapsed, double loss, double value) {
  std::string line = label;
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
  if (std::isfinite(loss)) {
    std::snprintf(buf, sizeof buf, "  loss %.4g", loss);
    line += buf;
  }
  if (std::isfinite(value)) {
    // Training reports a validation loss there; record and eval a return.
    std::snprintf(buf, sizeof buf, phase == "train" ? "  val %.4g" : "  return %.4g", value);
    line += buf;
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
  if (std::isfinite(progress.loss)) loss_ = progress.loss;
  if (std::isfinite(progress.value)) value_ = progress.value;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const bool last = progress.total > 0 && progress.done >= progress.total;
  if (drawn_ && !last && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const std::string phase = progress.phase != nullptr ? progress.phase : "";
  std::string unit = unit_;
  if (unit.empty() && phase == "train") unit = "steps";
  if (unit.empty() && (phase == "eval" || phase == "record")) unit = "episodes";
  const std::string line = format_line(label_, unit, phase, progress.done, progress.total,
                                       progress.elapsed_seconds, loss_, value_);
  // \r returns to the start, \033[K clears what a longer earlier line left.
  std::fprintf(stderr, "\r%s\033[K", line.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressPrinter::complete() {
  if (!enabled_ || !drawn_ || total_ == 0 || done_ >= total_) return;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  lfd_progress last = {sizeof(lfd_progress),     0,     total_, total_,
                       std::max(elapsed_, wall), loss_, value_, nullptr};
  drawn_ = false;  // bypass the rate limit
  const std::string phase = phase_;
  last.phase = phase.c_str();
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
