#include "adapter_options.h"

#include "adapter_error.h"
#include "adapter_text.h"

namespace lfd_adapter {

Options::Options(uint32_t n, const char* const* keys, const char* const* values) {
  for (uint32_t i = 0; i < n; ++i) {
    if (keys == nullptr || values == nullptr || keys[i] == nullptr || values[i] == nullptr)
      raise(LFD_E_INVALID_ARGUMENT, "option %u has a NULL key or value", i);
    values_[keys[i]] = values[i];
  }
}

Options Options::from_config(const lfd_config* cfg) {
  Options o;
  if (cfg == nullptr) return o;
  const std::vector<std::string> keys = lfd::cpp::read_list(
      [&](uint32_t i, char* b, size_t c, size_t* l) { return lfd_config_key_at(cfg, i, b, c, l); });
  for (const std::string& key : keys)
    o.values_[key] = lfd::cpp::read_string([&](char* b, size_t c, size_t* l) {
                       return lfd_config_value(cfg, key.c_str(), b, c, l);
                     }).value_or("");
  return o;
}

const std::string* Options::find(const std::string& key) {
  asked_.insert(key);
  auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

void Options::note(const std::string& key, const std::string& def, const std::string& range,
                   const char* meaning) {
  for (const auto& d : described_)
    if (d.compare(0, key.size() + 1, key + "=") == 0) return;
  std::string d = key + "=" + def;
  if (!range.empty()) d += " " + range;
  if (meaning != nullptr && *meaning != '\0') d += std::string(": ") + meaning;
  described_.push_back(d);
}

double Options::get_double(const std::string& key, double def, double min, double max,
                           const char* meaning) {
  note(key, format("%g", def), format("[%g..%g]", min, max), meaning);
  const std::string* v = find(key);
  if (v == nullptr) return def;
  double x = 0;
  if (!parse_finite(*v, &x))
    raise(LFD_E_CONFIG, "%s: option '%s' is '%s'; expected a number in [%g, %g]", owner_.c_str(),
          key.c_str(), v->c_str(), min, max);
  if (x < min || x > max)
    raise(LFD_E_CONFIG, "%s: option '%s' is %g; expected a number in [%g, %g]", owner_.c_str(),
          key.c_str(), x, min, max);
  return x;
}

int64_t Options::get_int(const std::string& key, int64_t def, int64_t min, int64_t max,
                         const char* meaning) {
  note(key, format("%lld", static_cast<long long>(def)),
       format("[%lld..%lld]", static_cast<long long>(min), static_cast<long long>(max)), meaning);
  const std::string* v = find(key);
  if (v == nullptr) return def;
  long x = 0;
  if (!parse_long(*v, &x) || x < min || x > max)
    raise(LFD_E_CONFIG, "%s: option '%s' is '%s'; expected an integer in [%lld, %lld]",
          owner_.c_str(), key.c_str(), v->c_str(), static_cast<long long>(min),
          static_cast<long long>(max));
  return x;
}

bool Options::get_bool(const std::string& key, bool def, const char* meaning) {
  note(key, def ? "true" : "false", "(true|false)", meaning);
  const std::string* v = find(key);
  if (v == nullptr) return def;
  if (*v == "true" || *v == "1") return true;
  if (*v == "false" || *v == "0") return false;
  raise(LFD_E_CONFIG, "%s: option '%s' is '%s'; expected true or false", owner_.c_str(),
        key.c_str(), v->c_str());
}

std::string Options::get_choice(const std::string& key, const std::string& def,
                                const std::vector<std::string>& choices, const char* meaning) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
  note(key, def, "(" + list + ")", meaning);
  const std::string* v = find(key);
  if (v == nullptr) return def;
  for (const auto& c : choices)
    if (*v == c) return c;
  raise(LFD_E_CONFIG, "%s: option '%s' is '%s'; expected one of %s", owner_.c_str(), key.c_str(),
        v->c_str(), list.c_str());
}

std::string Options::get_string(const std::string& key, const std::string& def,
                                const char* meaning) {
  note(key, def.empty() ? "\"\"" : def, "", meaning);
  const std::string* v = find(key);
  return v == nullptr ? def : *v;
}

void Options::finish() const {
  for (const auto& kv : values_) {
    if (asked_.count(kv.first)) continue;
    std::string valid;
    for (const auto& k : asked_) valid += (valid.empty() ? "" : ", ") + k;
    raise(LFD_E_CONFIG, "%s: unknown option '%s'; valid options: %s", owner_.c_str(),
          kv.first.c_str(), valid.empty() ? "(none)" : valid.c_str());
  }
}

std::string Options::describe() const {
  std::string s;
  for (const auto& d : described_) s += (s.empty() ? "" : "; ") + d;
  return s;
}

}  // namespace lfd_adapter
