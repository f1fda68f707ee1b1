#include "table.h"

#include <sys/stat.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>

#include "lfd/lfd.h"

namespace lfd::cli {

namespace {

size_t display_width(const std::string& s) {
  size_t width = 0;
  for (unsigned char c : s) {
    if ((c & 0xC0) != 0x80) ++width;  // count code points, not bytes
  }
  return width;
}

}  // namespace

std::string Table::render(const std::string& indent) const {
  std::vector<size_t> widths(header_.size(), 0);
  auto widen = [&widths](const std::vector<std::string>& row) {
    for (size_t i = 0; i < row.size() && i < widths.size(); ++i) {
      widths[i] = std::max(widths[i], display_width(row[i]));
    }
  };
  widen(header_);
  for (const auto& row : rows_) widen(row);
  auto line = [&](const std::vector<std::string>& row) {
    std::string out = indent;
    for (size_t i = 0; i < widths.size(); ++i) {
      const std::string cell = i < row.size() ? row[i] : "";
      const std::string pad(widths[i] - display_width(cell), ' ');
      if (i > 0) out += "  ";
      out += i == 0 ? cell + pad : pad + cell;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out + "\n";
  };
  std::string out = line(header_);
  for (const auto& row : rows_) out += line(row);
  return out;
}

std::string format(const char* fmt, ...) {
  // Any length (an SVG point list runs to many kilobytes).
  va_list args;
  va_start(args, fmt);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  std::string out(n > 0 ? static_cast<size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(&out[0], out.size() + 1, fmt, again);
  va_end(again);
  return out;
}

std::string mean_std(double mean, double std_dev) {
  return format("%.2f \u00b1 %.2f", mean, std_dev);
}

std::string percent(double fraction) { return format("%.1f%%", 100.0 * fraction); }

std::string space_name(uint32_t action_kind, uint32_t act_dim, uint32_t n_actions) {
  if (action_kind == LFD_SPACE_DISCRETE) return format("discrete(%u)", n_actions);
  return format("box(%u)", act_dim);
}

bool file_exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

}  // namespace lfd::cli
