#include "core/space.h"

#include <cctype>
#include <cmath>
#include <set>

#include "core/error.h"

namespace lfd {

ActionSpace ActionSpace::box(uint32_t dim, std::vector<float> low,
                             std::vector<float> high) {
  ActionSpace s;
  s.kind = LFD_SPACE_BOX;
  s.dim = dim;
  s.low = std::move(low);
  s.high = std::move(high);
  return s;
}

ActionSpace ActionSpace::discrete(uint32_t n) {
  ActionSpace s;
  s.kind = LFD_SPACE_DISCRETE;
  s.dim = 1;
  s.n = n;
  return s;
}

bool ActionSpace::bounded() const {
  if (is_discrete() || low.size() != dim || high.size() != dim) return false;
  for (uint32_t i = 0; i < dim; ++i)
    if (!std::isfinite(low[i]) || !std::isfinite(high[i])) return false;
  return true;
}

void ActionSpace::clip(float* act) const {
  if (is_discrete() || low.size() != dim || high.size() != dim) return;
  for (uint32_t i = 0; i < dim; ++i) {
    if (act[i] < low[i]) act[i] = low[i];
    if (act[i] > high[i]) act[i] = high[i];
  }
}

void ActionSpace::validate_action(const float* act, const char* what) const {
  require_finite(act, dim, what);
  if (is_discrete()) {
    const float a = act[0];
    if (a < 0.0f || a >= static_cast<float>(n) || a != std::floor(a))
      fail(LFD_E_INVALID_ARGUMENT,
           "%s[0] is %g; a discrete action must be an integer index in 0..%u",
           what, static_cast<double>(a), n - 1);
  }
}

std::string ActionSpace::describe() const {
  return is_discrete() ? strformat("discrete(%u)", n) : strformat("box(%u)", dim);
}

bool is_field_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == ':' ||
         c == '-' || c == '[' || c == ']';
}

void validate_fields(const std::vector<ObsField>& fields, uint32_t obs_dim, bool strict_names) {
  std::set<std::string> names;
  for (const auto& f : fields) {
    if (f.name.empty() || f.name.size() >= LFD_NAME_MAX)
      fail(LFD_E_INVALID_ARGUMENT, "field name must have 1..%d bytes", LFD_NAME_MAX - 1);
    if (strict_names)
      for (char c : f.name)
        if (!is_field_name_char(c))
          fail(LFD_E_INVALID_ARGUMENT,
               "field name '%s' has the character '%c'; names use letters, digits and _ . : - [ ]",
               f.name.c_str(), std::isprint(static_cast<unsigned char>(c)) ? c : '?');
    if (!names.insert(f.name).second)
      fail(LFD_E_INVALID_ARGUMENT, "field '%s' is named twice", f.name.c_str());
    if (f.size == 0 || f.offset > obs_dim || f.size > obs_dim - f.offset)
      fail(LFD_E_DIMENSION,
           "field '%s' covers [%u, %u) but the observation has %u values",
           f.name.c_str(), f.offset, f.offset + f.size, obs_dim);
  }
}

int find_field(const std::vector<ObsField>& fields, const std::string& name) {
  for (size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace lfd
