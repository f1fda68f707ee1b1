// Key/value configuration and a typed reader that reports unknown keys and
// bad values with the valid choices.
#ifndef LFD_SDK_CORE_CONFIG_H_
#define LFD_SDK_CORE_CONFIG_H_

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace lfd {

// Ordered so that serialization (snapshot metadata, checkpoints) is stable.
using Config = std::map<std::string, std::string>;

// Parses "a=1;b=2" (separators ';', '&' or newline) into cfg. Throws
// LFD_E_INVALID_ARGUMENT naming the bad pair; cfg unchanged on error.
void parse_config_text(const std::string& text, Config& cfg);
// Validates a key: [a-z0-9_.]+, 1..64 bytes.
bool valid_config_key(const std::string& key);
// The shortest decimal text that reads back as exactly v ("50", "0.1").
std::string shortest_double_text(double v);
// "a=1;b=2" in key order.
std::string config_to_text(const Config& cfg);

// Reads typed values from a Config on behalf of `owner` (e.g. "learner 'bc'").
// Every get_* records the key as known; finish() throws LFD_E_CONFIG for any
// key that was set but never asked for, listing the known keys.
// While one is alive on a thread, every ConfigReader on that thread records
// each option it is asked for as "key=default [lo..hi]" or
// "key=default (a|b)", first ask wins; lfd_env_describe builds a task with
// default options under one to list them.
class OptionCatalog {
 public:
  OptionCatalog();
  ~OptionCatalog();
  OptionCatalog(const OptionCatalog&) = delete;
  OptionCatalog& operator=(const OptionCatalog&) = delete;
  // The entries joined with "; ".
  std::string text() const;
  // Called by ConfigReader.
  static void note(const std::string& key, const std::string& def, const std::string& range);

 private:
  std::vector<std::string> entries_;
  OptionCatalog* outer_;
};

class ConfigReader {
 public:
  ConfigReader(const Config& cfg, std::string owner);

  double get_double(const std::string& key, double def, double lo, double hi);
  int64_t get_int(const std::string& key, int64_t def, int64_t lo, int64_t hi);
  bool get_bool(const std::string& key, bool def);
  std::string get_string(const std::string& key, const std::string& def);
  // One of `choices`.
  std::string get_choice(const std::string& key, const std::string& def,
                         const std::vector<std::string>& choices);
  // Comma-separated list of integers, e.g. "256,256".
  std::vector<int64_t> get_int_list(const std::string& key,
                                    const std::vector<int64_t>& def, int64_t lo,
                                    int64_t hi);
  // Comma-separated list of doubles.
  std::vector<double> get_double_list(const std::string& key,
                                      const std::vector<double>& def);
  bool has(const std::string& key) const { return cfg_.count(key) != 0; }

  void finish() const;
  // The values actually used (defaults filled in), for snapshots/checkpoints.
  const Config& resolved() const { return resolved_; }

 private:
  const Config& cfg_;
  std::string owner_;
  std::set<std::string> known_;
  Config resolved_;
};

}  // namespace lfd

#endif  // LFD_SDK_CORE_CONFIG_H_
