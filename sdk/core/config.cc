#include "core/config.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "core/text.h"

namespace lfd {

bool valid_config_key(const std::string& key) {
  if (key.empty() || key.size() > 64) return false;
  for (char c : key)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.'))
      return false;
  return true;
}

void parse_config_text(const std::string& text, Config& cfg) {
  Config out = cfg;
  size_t i = 0;
  while (i <= text.size()) {
    size_t j = text.find_first_of(";&\n", i);
    if (j == std::string::npos) j = text.size();
    std::string pair = text.substr(i, j - i);
    while (!pair.empty() && (pair.back() == ' ' || pair.back() == '\r')) pair.pop_back();
    size_t k = 0;
    while (k < pair.size() && pair[k] == ' ') ++k;
    pair = pair.substr(k);
    if (!pair.empty()) {
      const size_t eq = pair.find('=');
      if (eq == std::string::npos)
        fail(LFD_E_INVALID_ARGUMENT, "config pair '%s' has no '='; expected key=value",
             pair.c_str());
      const std::string key = pair.substr(0, eq), value = pair.substr(eq + 1);
      if (!valid_config_key(key))
        fail(LFD_E_INVALID_ARGUMENT,
             "config key '%s' is not valid; keys are 1..64 characters of [a-z0-9_.]",
             key.c_str());
      out[key] = value;
    }
    i = j + 1;
  }
  cfg.swap(out);
}

std::string config_to_text(const Config& cfg) {
  std::string s;
  for (const auto& kv : cfg) {
    if (!s.empty()) s += ';';
    s += kv.first + "=" + kv.second;
  }
  return s;
}

std::string shortest_double_text(double v) {
  // Integers print plainly ("50", not "5e+01").
  if (v == std::floor(v) && std::fabs(v) < 1e15) return strformat("%.0f", v);
  for (int precision = 1; precision <= 17; ++precision) {
    std::string t = strformat("%.*g", precision, v);
    if (std::strtod(t.c_str(), nullptr) == v) return t;
  }
  return strformat("%.17g", v);
}

ConfigReader::ConfigReader(const Config& cfg, std::string owner)
    : cfg_(cfg), owner_(std::move(owner)) {}

// The number grammar of config values, strict: an optional sign, decimal
// digits with an optional fraction, an optional exponent; nothing else (no
// spaces, no hex, no "inf" or "nan").
static bool is_decimal_number(const std::string& s) {
  size_t i = 0, n = s.size();
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  size_t digits = 0;
  while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    size_t exp_digits = 0;
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == n;
}

// Integers: an optional sign and decimal digits only.
static bool is_decimal_integer(const std::string& s) {
  size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  if (i == s.size()) return false;
  for (; i < s.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  return true;
}

static bool parse_double(const std::string& s, double* out) {
  if (!is_decimal_number(s)) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

static bool parse_int(const std::string& s, int64_t* out) {
  if (!is_decimal_integer(s)) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

namespace {
thread_local OptionCatalog* t_catalog = nullptr;
}  // namespace

OptionCatalog::OptionCatalog() : outer_(t_catalog) { t_catalog = this; }
OptionCatalog::~OptionCatalog() { t_catalog = outer_; }

std::string OptionCatalog::text() const {
  std::string s;
  for (const auto& e : entries_) s += (s.empty() ? "" : "; ") + e;
  return s;
}

void OptionCatalog::note(const std::string& key, const std::string& def,
                         const std::string& range) {
  if (t_catalog == nullptr) return;
  for (const auto& e : t_catalog->entries_)
    if (e.compare(0, key.size() + 1, key + "=") == 0) return;
  t_catalog->entries_.push_back(key + "=" + def + (range.empty() ? "" : " " + range));
}

double ConfigReader::get_double(const std::string& key, double def, double lo, double hi) {
  known_.insert(key);
  OptionCatalog::note(key, shortest_double_text(def),
                      "[" + shortest_double_text(lo) + ".." + shortest_double_text(hi) + "]");
  double v = def;
  auto it = cfg_.find(key);
  if (it != cfg_.end()) {
    if (!parse_double(it->second, &v))
      fail(LFD_E_CONFIG,
           "%s: '%s' = '%s' is not a number (decimal digits with an optional sign, fraction "
           "and exponent, e.g. 3e-4; no spaces)",
           owner_.c_str(), key.c_str(), it->second.c_str());
    if (v < lo || v > hi)
      fail(LFD_E_CONFIG, "%s: '%s' = %g is outside [%g, %g]", owner_.c_str(), key.c_str(),
           v, lo, hi);
  }
  resolved_[key] = shortest_double_text(v);
  return v;
}

int64_t ConfigReader::get_int(const std::string& key, int64_t def, int64_t lo, int64_t hi) {
  known_.insert(key);
  OptionCatalog::note(key, std::to_string(def),
                      "[" + std::to_string(lo) + ".." + std::to_string(hi) + "]");
  int64_t v = def;
  auto it = cfg_.find(key);
  if (it != cfg_.end()) {
    if (!parse_int(it->second, &v))
      fail(LFD_E_CONFIG,
           "%s: '%s' = '%s' is not an integer (decimal digits with an optional sign, e.g. "
           "1000000; no exponent, no spaces)",
           owner_.c_str(), key.c_str(), it->second.c_str());
    if (v < lo || v > hi)
      fail(LFD_E_CONFIG, "%s: '%s' = %lld is outside [%lld, %lld]", owner_.c_str(),
           key.c_str(), static_cast<long long>(v), static_cast<long long>(lo),
           static_cast<long long>(hi));
  }
  resolved_[key] = std::to_string(v);
  return v;
}

bool ConfigReader::get_bool(const std::string& key, bool def) {
  known_.insert(key);
  OptionCatalog::note(key, def ? "true" : "false", "(true|false)");
  bool v = def;
  auto it = cfg_.find(key);
  if (it != cfg_.end()) {
    const std::string& s = it->second;
    if (s == "1" || s == "true" || s == "yes" || s == "on")
      v = true;
    else if (s == "0" || s == "false" || s == "no" || s == "off")
      v = false;
    else
      fail(LFD_E_CONFIG, "%s: '%s' = '%s' is not a boolean (true/false/1/0)",
           owner_.c_str(), key.c_str(), s.c_str());
  }
  resolved_[key] = v ? "true" : "false";
  return v;
}

std::string ConfigReader::get_string(const std::string& key, const std::string& def) {
  known_.insert(key);
  OptionCatalog::note(key, def.empty() ? "\"\"" : def, "");
  auto it = cfg_.find(key);
  std::string v = it != cfg_.end() ? it->second : def;
  resolved_[key] = v;
  return v;
}

std::string ConfigReader::get_choice(const std::string& key, const std::string& def,
                                     const std::vector<std::string>& choices) {
  std::string alternatives;
  for (const auto& c : choices) alternatives += (alternatives.empty() ? "" : "|") + c;
  OptionCatalog::note(key, def, "(" + alternatives + ")");
  std::string v = get_string(key, def);
  for (const auto& c : choices)
    if (c == v) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(LFD_E_CONFIG, "%s: '%s' = '%s' is not one of: %s", owner_.c_str(), key.c_str(),
       v.c_str(), list.c_str());
}

std::vector<int64_t> ConfigReader::get_int_list(const std::string& key,
                                                const std::vector<int64_t>& def,
                                                int64_t lo, int64_t hi) {
  known_.insert(key);
  {
    std::string d;
    for (auto x : def) d += (d.empty() ? "" : ",") + std::to_string(x);
    OptionCatalog::note(key, d.empty() ? "none" : d, "");
  }
  std::vector<int64_t> v = def;
  auto it = cfg_.find(key);
  if (it != cfg_.end()) {
    v.clear();
    // Empty and "none" both mean an empty list: checkpoints and snapshot
    // metadata since 1.0 store a resolved empty list as "".
    if (!it->second.empty() && it->second != "none") {
      for (const auto& p : split(it->second, ',')) {
        int64_t x;
        if (!parse_int(p, &x) || x < lo || x > hi)
          fail(LFD_E_CONFIG,
               "%s: '%s' = '%s' must be a comma-separated list of integers in [%lld, %lld]",
               owner_.c_str(), key.c_str(), it->second.c_str(), static_cast<long long>(lo),
               static_cast<long long>(hi));
        v.push_back(x);
      }
    }
  }
  std::string text;
  for (auto x : v) text += (text.empty() ? "" : ",") + std::to_string(x);
  resolved_[key] = text;
  return v;
}

std::vector<double> ConfigReader::get_double_list(const std::string& key,
                                                  const std::vector<double>& def) {
  known_.insert(key);
  {
    std::string d;
    for (auto x : def) d += (d.empty() ? "" : ",") + shortest_double_text(x);
    OptionCatalog::note(key, d.empty() ? "\"\"" : d, "");
  }
  std::vector<double> v = def;
  auto it = cfg_.find(key);
  if (it != cfg_.end()) {
    v.clear();
    if (!it->second.empty()) {
      for (const auto& p : split(it->second, ',')) {
        double x;
        if (!parse_double(p, &x))
          fail(LFD_E_CONFIG, "%s: '%s' = '%s' must be a comma-separated list of numbers",
               owner_.c_str(), key.c_str(), it->second.c_str());
        v.push_back(x);
      }
    }
  }
  std::string text;
  for (auto x : v) text += (text.empty() ? "" : ",") + shortest_double_text(x);
  resolved_[key] = text;
  return v;
}

void ConfigReader::finish() const {
  for (const auto& kv : cfg_) {
    if (known_.count(kv.first)) continue;
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    fail(LFD_E_CONFIG, "%s: unknown config key '%s'; valid keys: %s", owner_.c_str(),
         kv.first.c_str(), list.c_str());
  }
}

}  // namespace lfd
