// A policy snapshot as plain data: everything a host needs to act, as stored
// in a .lfdp file (schemas/policy.fbs).
#ifndef LFD_SDK_DATA_POLICY_SNAPSHOT_H_
#define LFD_SDK_DATA_POLICY_SNAPSHOT_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/space.h"
#include "nn/network_data.h"

namespace lfd {

// How the output of the network named "pi" becomes an action.
enum class HeadKind : uint8_t {
  kDeterministic = 0,  // output = action (act_dim values)
  kGaussian = 1,       // output = mean (act_dim); log-std free (log_std field)
  kGaussianStateStd = 2,  // output = [mean, log_std] (2 * act_dim)
  kCategorical = 3,    // output = logits (n values); act = argmax
};

// Applied to the mean of continuous heads before clipping to the bounds.
enum class Squash : uint8_t {
  kNone = 0,  // clip to bounds only
  kTanh = 1,  // a = low + (tanh(m) + 1) / 2 * (high - low); needs bounds
};

struct PolicySnapshot {
  static constexpr uint32_t kFormatVersion = 1;
  uint32_t format_version = kFormatVersion;
  std::string algorithm;              // "bc", "vins", ...
  uint32_t obs_dim = 0;
  ActionSpace act_space;              // with bounds when the env had them
  std::vector<ObsField> fields;

  // Observation normalizer: x' = clip((x - obs_shift) * obs_scale, +-obs_clip).
  // Empty vectors = no normalization.
  std::vector<float> obs_shift, obs_scale;
  float obs_clip = 10.0f;

  std::vector<NetworkData> networks;  // must contain "pi"
  HeadKind head = HeadKind::kDeterministic;
  Squash squash = Squash::kNone;
  std::vector<float> log_std;         // kGaussian only (act_dim)

  uint32_t act_kind = LFD_ACT_MEAN;   // LFD_ACT_*
  std::string procedure;              // for LFD_ACT_PROCEDURE, e.g. "vins_shoot"
  std::map<std::string, double> procedure_params;

  std::map<std::string, std::string> metadata;  // config, dataset_digest, sdk_version

  const NetworkData* find_network(const std::string& name) const;
  // Checks the whole snapshot's meaning; throws LFD_E_FORMAT.
  void validate() const;
};

}  // namespace lfd

#endif  // LFD_SDK_DATA_POLICY_SNAPSHOT_H_
