// A learner's complete state as plain data, stored in a .lfdc file
// (schemas/checkpoint.fbs). Learners put whatever they need into named
// slots; the format knows nothing of any learner.
#ifndef LFD_SDK_DATA_CHECKPOINT_H_
#define LFD_SDK_DATA_CHECKPOINT_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "nn/network_data.h"

namespace lfd {

struct LearnerState {
  static constexpr uint32_t kFormatVersion = 1;
  uint32_t format_version = kFormatVersion;
  std::string algorithm;
  std::map<std::string, std::string> config;        // resolved config
  std::vector<NetworkData> networks;                // by name
  std::map<std::string, std::vector<float>> floats;     // Adam moments, ...
  std::map<std::string, std::vector<double>> doubles;   // normalizer stats, ...
  std::map<std::string, std::vector<uint64_t>> u64s;    // counters, RNG state
  std::map<std::string, std::string> strings;
  std::vector<Dataset> datasets;                    // demonstrations held
};

// A learner that holds another learner (vins holds bc, vins_rl holds vins)
// stores the inner state's slots in its own under a name prefix.
// nest_state copies inner's networks, floats, doubles, u64s and strings into
// *outer with `prefix` before each name (not its algorithm, config or
// datasets); unnest_state returns the slots of `outer` whose names start with
// `prefix`, the prefix removed, with the given algorithm, config and
// datasets.
void nest_state(const LearnerState& inner, const std::string& prefix, LearnerState* outer);
LearnerState unnest_state(const LearnerState& outer, const std::string& prefix,
                          const std::string& algorithm,
                          const std::map<std::string, std::string>& config,
                          const std::vector<Dataset>& datasets);

}  // namespace lfd

#endif  // LFD_SDK_DATA_CHECKPOINT_H_
