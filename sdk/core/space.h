// Observation fields and action spaces shared by datasets, envs and policies.
#ifndef LFD_SDK_CORE_SPACE_H_
#define LFD_SDK_CORE_SPACE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "lfd/lfd.h"

namespace lfd {

// A named slice [offset, offset+size) of the observation vector.
struct ObsField {
  std::string name;
  uint32_t offset = 0;
  uint32_t size = 0;
  bool operator==(const ObsField& o) const {
    return name == o.name && offset == o.offset && size == o.size;
  }
};

struct ActionSpace {
  uint32_t kind = LFD_SPACE_BOX;  // LFD_SPACE_BOX or LFD_SPACE_DISCRETE
  uint32_t dim = 0;               // floats per action (1 for discrete)
  uint32_t n = 0;                 // choices (discrete), 0 for box
  // Box bounds, dim values each; empty = unbounded. May hold +-inf entries.
  std::vector<float> low, high;

  static ActionSpace box(uint32_t dim, std::vector<float> low = {},
                         std::vector<float> high = {});
  static ActionSpace discrete(uint32_t n);

  bool is_discrete() const { return kind == LFD_SPACE_DISCRETE; }
  // True when every coordinate has finite low and high.
  bool bounded() const;
  // Same kind, dim and n (bounds are not compared).
  bool compatible(const ActionSpace& o) const {
    return kind == o.kind && dim == o.dim && n == o.n;
  }
  // Clips a box action into bounds in place; no-op for discrete/unbounded.
  void clip(float* act) const;
  // Throws LFD_E_NUMERIC / LFD_E_INVALID_ARGUMENT for NaN or a bad discrete
  // index; `what` names the argument in the message.
  void validate_action(const float* act, const char* what) const;
  // "box(3)" or "discrete(5)".
  std::string describe() const;
};

// Throws LFD_E_DIMENSION when `fields` do not fit into obs_dim, or
// LFD_E_INVALID_ARGUMENT for an empty or duplicate name, or (strict_names, for
// fields defined now rather than read from a file of an earlier version) a
// name with other characters than letters, digits and _ . : - [ ].
bool is_field_name_char(char c);
void validate_fields(const std::vector<ObsField>& fields, uint32_t obs_dim,
                     bool strict_names = true);

// Index of the field called `name` or -1.
int find_field(const std::vector<ObsField>& fields, const std::string& name);

}  // namespace lfd

#endif  // LFD_SDK_CORE_SPACE_H_
