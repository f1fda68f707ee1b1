// In-memory demonstrations: episodes of observations (T+1 rows), actions,
// rewards, end flags, quality level and source.
#ifndef LFD_SDK_DATA_DATASET_H_
#define LFD_SDK_DATA_DATASET_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/space.h"

namespace lfd {

struct Episode {
  int32_t quality_level = -1;   // 0 best, larger worse, -1 unknown
  std::vector<float> obs;       // (steps + 1) * obs_dim, row per time step
  std::vector<float> act;       // steps * act_dim
  std::vector<float> rew;       // steps
  uint32_t end_flags = 0;       // LFD_END_*
  std::string source;           // how it was made ("expert noise=0.3", ...)

  uint32_t steps() const { return static_cast<uint32_t>(rew.size()); }
  bool success() const { return (end_flags & LFD_END_SUCCESS) != 0; }
  double episode_return() const;  // sum of rew, in double
};

struct LevelStats {
  int32_t level = -1;
  uint64_t episodes = 0, steps = 0;
  double mean_return = 0, std_return = 0, success_rate = 0, mean_length = 0;
};

class Dataset {
 public:
  Dataset() = default;
  Dataset(uint32_t obs_dim, ActionSpace act_space);

  uint32_t obs_dim() const { return obs_dim_; }
  const ActionSpace& action_space() const { return act_space_; }
  uint32_t act_dim() const { return act_space_.dim; }
  // Box action bounds (act_dim values each; -inf / +inf where a coordinate
  // is unbounded; both empty = unbounded). LFD_E_UNSUPPORTED for discrete
  // actions; LFD_E_DIMENSION for another size; LFD_E_NUMERIC for NaN;
  // LFD_E_INVALID_ARGUMENT for low > high. Unchanged on error.
  void set_action_bounds(std::vector<float> low, std::vector<float> high);
  // Observation bounds (obs_dim values each, or both empty = unbounded);
  // the same checks.
  const std::vector<float>& obs_low() const { return obs_low_; }
  const std::vector<float>& obs_high() const { return obs_high_; }
  void set_observation_bounds(std::vector<float> low, std::vector<float> high);

  std::vector<ObsField>& fields() { return fields_; }
  const std::vector<ObsField>& fields() const { return fields_; }
  // The env spec the episodes were recorded on ("mujoco:push"), "" unknown.
  const std::string& env() const { return env_; }
  void set_env(std::string env) { env_ = std::move(env); }
  std::map<std::string, std::string>& metadata() { return metadata_; }
  const std::map<std::string, std::string>& metadata() const { return metadata_; }

  const std::vector<Episode>& episodes() const { return episodes_; }
  // Appends a complete episode after checking it (dims, finiteness,
  // discrete indices); throws lfd::Error and leaves the dataset unchanged.
  void add_episode(Episode ep);
  // Replaces episode i with ep after the same checks (LFD_E_INVALID_ARGUMENT
  // for i out of range); unchanged on error.
  void replace_episode(size_t i, Episode ep);
  uint64_t total_steps() const;
  // Appends every complete episode of `other` (same kind, dim and n; fields
  // and metadata of this dataset kept; bounds and env taken from `other`
  // when this dataset has none). LFD_E_DIMENSION when the spaces differ or
  // both have bounds and they differ, LFD_E_STATE when this dataset has an
  // open episode; unchanged on error. The rvalue form moves the episodes out
  // of `other`.
  void append(const Dataset& other);
  void append(Dataset&& other);

  // Recording protocol used by the C API (one open episode at a time).
  bool has_open_episode() const { return open_; }
  void begin_episode(int32_t quality_level);
  void add_step(const float* obs, const float* act, float reward);
  void end_episode(const float* final_obs, uint32_t end_flags);
  void discard_episode();
  // Source tag of the open episode (e.g. "expert noise=0.3").
  void set_open_episode_source(std::string source) { current_.source = std::move(source); }

  // Per-level statistics, levels ascending (-1 first).
  std::vector<LevelStats> level_stats() const;
  // The same over every episode (level -1; all zero without episodes).
  LevelStats summary() const;
  // Sorted distinct levels.
  std::vector<int32_t> levels() const;

  // Checks the whole dataset's meaning (used after loading); throws
  // LFD_E_FORMAT describing the first problem.
  void validate() const;

 private:
  uint32_t obs_dim_ = 0;
  ActionSpace act_space_;
  std::vector<ObsField> fields_;
  std::vector<float> obs_low_, obs_high_;
  std::string env_;
  std::map<std::string, std::string> metadata_;
  std::vector<Episode> episodes_;
  bool open_ = false;
  Episode current_;
};

}  // namespace lfd

#endif  // LFD_SDK_DATA_DATASET_H_
