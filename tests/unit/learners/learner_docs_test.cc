// Every learner's documented config keys and defaults (the "key | default"
// table of docs/learners/NAME.md) are exactly the keys it reads and the
// defaults it uses: a default changed in code or in the docs alone fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "learners/learner_registry.h"

namespace lfd {
namespace {

// The rows of the first table whose header begins "| key | default".
std::map<std::string, std::string> documented_defaults(const std::string& path) {
  std::ifstream f(path);
  EXPECT_TRUE(f.good()) << "cannot read " << path;
  std::map<std::string, std::string> out;
  std::string line;
  bool in_table = false;
  while (std::getline(f, line)) {
    if (!in_table) {
      in_table = line.rfind("| key | default", 0) == 0;
      continue;
    }
    if (line.rfind("|---", 0) == 0) continue;
    if (line.rfind("|", 0) != 0) break;
    std::vector<std::string> cols = split(line, '|');
    if (cols.size() < 3) continue;
    // Column 1: `a` or `a`, `b`; column 2: the defaults, one per key.
    std::vector<std::string> keys, defs;
    for (const std::string& k : split(cols[1], ',')) keys.push_back(trim(k));
    if (keys.size() == 1) {
      defs.push_back(trim(cols[2]));
    } else {
      for (const std::string& d : split(cols[2], ',')) defs.push_back(trim(d));
    }
    for (size_t i = 0; i < keys.size(); ++i) {
      std::string k = keys[i];
      if (k.size() < 2 || k.front() != '`' || k.back() != '`') continue;
      k = k.substr(1, k.size() - 2);
      if (k.find('<') != std::string::npos) continue;  // a family such as bc_<key>
      // One default for several keys applies to each.
      std::string d = defs.size() == 1 ? defs[0] : i < defs.size() ? defs[i] : "?";
      if (d.size() >= 2 && d.front() == '`' && d.back() == '`') d = d.substr(1, d.size() - 2);
      if (d == "\"\"") d.clear();
      out[k] = d;
    }
  }
  return out;
}

bool is_number(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// Same text, or the same numbers (one or a comma list).
bool same_value(const std::string& a, const std::string& b) {
  if (a == b) return true;
  const std::vector<std::string> x = split(a, ','), y = split(b, ',');
  if (x.size() != y.size()) return false;
  for (size_t i = 0; i < x.size(); ++i) {
    double u, v;
    if (!is_number(trim(x[i]), &u) || !is_number(trim(y[i]), &v)) return false;
    if (!(std::fabs(u - v) <= 1e-12 * std::fmax(1.0, std::fabs(u)))) return false;
  }
  return true;
}

// Values the docs describe in words rather than give (the key must still be
// documented).
bool described_in_words(const std::string& d) {
  return d.empty() ? false : d.front() == '(' || d == "—";
}

TEST(LearnerDocs, EveryKeyAndDefaultIsTheOneTheLearnerUses) {
  for (const LearnerInfo& info : learner_registry()) {
    SCOPED_TRACE(info.name);
    const std::string path = std::string(LFD_SOURCE_DIR) + "/docs/learners/" + info.name + ".md";
    const std::map<std::string, std::string> doc = documented_defaults(path);
    ASSERT_FALSE(doc.empty()) << path << " has no '| key | default' table";
    const Config used = make_learner(info.name, Config())->resolved_config();
    for (const auto& kv : used) {
      auto it = doc.find(kv.first);
      if (it == doc.end()) {
        ADD_FAILURE() << "key '" << kv.first << "' (default '" << kv.second
                      << "') is not documented in " << path;
        continue;
      }
      if (described_in_words(it->second)) continue;
      EXPECT_TRUE(same_value(kv.second, it->second))
          << "'" << kv.first << "': the learner uses '" << kv.second << "', " << path
          << " says '" << it->second << "'";
    }
    for (const auto& kv : doc) {
      if (used.count(kv.first)) continue;
      // A key read only when given (bc's and vins's curve keys): given its
      // documented default, the learner must accept it and resolve it.
      std::string value = described_in_words(kv.second) ? "" : kv.second;
      if (value == "\"\"") value = "";
      bool read = false;
      try {
        read = make_learner(info.name, Config{{kv.first, value}})->resolved_config().count(kv.first);
      } catch (const Error&) {
      }
      EXPECT_TRUE(read) << path << " documents '" << kv.first << "', which the learner does not read";
    }
  }
}

}  // namespace
}  // namespace lfd
