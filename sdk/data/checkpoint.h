// A learner's complete state as plain data, stored in a .lfdc file
// (schemas/checkpoint.fbs). Learners fill and read the named slots through
// StateArchive (data/state_archive.h); the format knows nothing of any
// learner.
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
  std::map<std::string, std::string> strings;  // "summary.*" entries are shown by lfd info
  std::vector<Dataset> datasets;                    // demonstrations held
};

}  // namespace lfd

#endif  // LFD_SDK_DATA_CHECKPOINT_H_
