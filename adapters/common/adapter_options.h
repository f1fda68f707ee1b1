// Task options (the "key=value" settings of an env spec or an lfd_config),
// read with typed getters that register each key they are asked for, so
// finish() can refuse an unknown key naming the valid ones, and describe()
// can list every option with its default for lfd_env_describe.
#ifndef LFD_ADAPTERS_COMMON_ADAPTER_OPTIONS_H_
#define LFD_ADAPTERS_COMMON_ADAPTER_OPTIONS_H_

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "lfd/lfd.h"

namespace lfd_adapter {

class Options {
 public:
  Options() = default;
  // From the arrays of an lfd_adapter create call.
  Options(uint32_t n, const char* const* keys, const char* const* values);
  // From a host's config (NULL = empty). Throws AdapterError.
  static Options from_config(const lfd_config* cfg);

  // `owner` names the env in messages, e.g. "mujoco:hopper".
  void set_owner(const std::string& owner) { owner_ = owner; }
  void set(const std::string& key, const std::string& value) { values_[key] = value; }
  bool has(const std::string& key) const { return values_.count(key) != 0; }

  // Each getter returns the value, or `def` when unset; a malformed or
  // out-of-range value is LFD_E_CONFIG naming the key, value and range.
  double get_double(const std::string& key, double def, double min, double max,
                    const char* meaning);
  int64_t get_int(const std::string& key, int64_t def, int64_t min, int64_t max,
                  const char* meaning);
  bool get_bool(const std::string& key, bool def, const char* meaning);
  std::string get_choice(const std::string& key, const std::string& def,
                         const std::vector<std::string>& choices, const char* meaning);
  std::string get_string(const std::string& key, const std::string& def, const char* meaning);

  // LFD_E_CONFIG for any key set but never asked for, listing the valid keys.
  void finish() const;
  // "key=default (a|b): meaning; key=default [min..max]: meaning; ..." of every
  // key asked for so far, in the order asked.
  std::string describe() const;

 private:
  const std::string* find(const std::string& key);
  void note(const std::string& key, const std::string& def, const std::string& range,
            const char* meaning);

  std::string owner_ = "env";
  std::map<std::string, std::string> values_;
  std::set<std::string> asked_;
  std::vector<std::string> described_;
};

}  // namespace lfd_adapter

#endif  // LFD_ADAPTERS_COMMON_ADAPTER_OPTIONS_H_
