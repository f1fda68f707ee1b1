// Reading learning-curve CSV files (see csv.h).
#include "csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "handles.h"

namespace lfd::cli {

namespace {

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

// Every cell, empty ones included.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

size_t CurveTable::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  std::string list;
  for (const std::string& c : columns) list += (list.empty() ? "" : ", ") + c;
  throw Failure(LFD_E_INVALID_ARGUMENT,
                "'" + path + "' has no column '" + name + "'; its columns are: " + list);
}

CurveTable read_curve_table(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Failure(LFD_E_IO, "cannot read '" + path + "': " + std::strerror(errno));
  }
  CurveTable t;
  t.path = path;
  std::string line;
  size_t line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    std::vector<std::string> c = cells(line);
    if (!have_header) {
      for (const std::string& name : c) {
        if (name.empty()) {
          throw Failure(LFD_E_FORMAT, "'" + path + "' line " + std::to_string(line_no) +
                                          ": the header has an empty column name");
        }
      }
      t.columns = std::move(c);
      have_header = true;
      continue;
    }
    if (c.size() != t.columns.size()) {
      throw Failure(LFD_E_FORMAT, "'" + path + "' line " + std::to_string(line_no) + " has " +
                                      std::to_string(c.size()) + " cells; the header has " +
                                      std::to_string(t.columns.size()));
    }
    std::vector<double> row(c.size(), NAN);
    for (size_t i = 0; i < c.size(); ++i) {
      if (c[i].empty()) continue;
      char* end = nullptr;
      const double v = std::strtod(c[i].c_str(), &end);
      if (end == c[i].c_str() || *end != '\0') {
        throw Failure(LFD_E_FORMAT, "'" + path + "' line " + std::to_string(line_no) +
                                        ", column '" + t.columns[i] + "': '" + c[i] +
                                        "' is not a number");
      }
      if (std::isfinite(v)) row[i] = v;
    }
    t.rows.push_back(std::move(row));
  }
  if (!have_header) {
    throw Failure(LFD_E_FORMAT, "'" + path +
                                    "' is empty; expected a header line of column "
                                    "names and rows of numbers (a learning curve, docs/curves.md)");
  }
  if (t.rows.empty()) {
    throw Failure(LFD_E_FORMAT, "'" + path +
                                    "' has a header but no data rows (did the run "
                                    "finish an iteration?)");
  }
  return t;
}

}  // namespace lfd::cli
