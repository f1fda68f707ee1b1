// Reading the learning-curve CSV files the online learners write
// (docs/curves.md): a header line of column names, then one row of numbers
// per iteration, empty cells for "no value".
#ifndef LFD_SDK_CLI_CSV_H_
#define LFD_SDK_CLI_CSV_H_

#include <string>
#include <vector>

namespace lfd::cli {

struct CurveTable {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // NaN for an empty or non-finite cell

  // Index of `name`; a Failure(LFD_E_INVALID_ARGUMENT) naming the file and
  // listing its columns when there is none.
  size_t column(const std::string& name) const;
};

// Throws Failure: LFD_E_IO when the file cannot be read, LFD_E_FORMAT for a
// missing header, a row with the wrong number of cells, a cell that is not a
// number, or a file without data rows.
CurveTable read_curve_table(const std::string& path);

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_CSV_H_
