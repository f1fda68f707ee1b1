// Plain-text output helpers: aligned tables and number formatting.
#ifndef LFD_SDK_CLI_TABLE_H_
#define LFD_SDK_CLI_TABLE_H_

#include <cstdint>
#include <string>
#include <vector>

namespace lfd::cli {

// A table printed with columns padded to their widest cell (UTF-8 aware, so
// "±" counts as one column). The first column is left-aligned, the others
// right-aligned, as numbers read best.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void add_row(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  std::string render(const std::string& indent = "") const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string mean_std(double mean, double std_dev);  // "12.34 ± 0.56"
std::string percent(double fraction);               // "95.0%"
std::string space_name(uint32_t action_kind, uint32_t act_dim, uint32_t n_actions);
bool file_exists(const std::string& path);

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_TABLE_H_
