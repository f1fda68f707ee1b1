// Meaning checks shared by datasets, snapshots and checkpoints: limits on
// sizes and strings, and action-space sanity. All throw lfd::Error with the
// code given (LFD_E_FORMAT when checking a loaded file).
#ifndef LFD_SDK_DATA_CHECKS_H_
#define LFD_SDK_DATA_CHECKS_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/space.h"

namespace lfd {

constexpr uint32_t kMaxDim = 65536;           // obs_dim, act_dim, n choices
constexpr size_t kMaxNameBytes = 127;         // LFD_NAME_MAX - 1: names, algorithm
constexpr size_t kMaxKeyBytes = 1024;         // metadata / config / slot keys
constexpr size_t kMaxSourceBytes = 4096;      // an episode's source tag
constexpr size_t kMaxValueBytes = 16u << 20;  // a metadata or config value
constexpr int32_t kMaxQualityLevel = 1000;

// True when `s` is valid UTF-8 without NUL bytes.
bool is_clean_text(const std::string& s);

// Throws `code` unless `s` is clean text of min_bytes..max_bytes bytes;
// `what` names it in the message.
void check_text(const std::string& s, const char* what, size_t min_bytes, size_t max_bytes,
                lfd_status code);

// Keys 1..kMaxKeyBytes, values 0..kMaxValueBytes, all clean text.
void check_string_map(const std::map<std::string, std::string>& m, const char* what,
                      lfd_status code);

// Kind, dim and n in range (box: 1..kMaxDim floats, n == 0; discrete: dim 1,
// 2..kMaxDim choices, no bounds), bounds empty or dim values each, no NaN,
// low <= high.
void check_action_space(const ActionSpace& s, const char* what, lfd_status code);

// Box bounds of n values each, or both empty: no NaN, no low of +inf or
// high of -inf, low <= high. `what` names them ("observation").
void check_bounds(const std::vector<float>& low, const std::vector<float>& high, uint32_t n,
                  const char* what, lfd_status code);

// validate_fields with every error turned into `code`.
void check_fields(const std::vector<ObsField>& fields, uint32_t obs_dim, const char* what,
                  lfd_status code);

}  // namespace lfd

#endif  // LFD_SDK_DATA_CHECKS_H_
