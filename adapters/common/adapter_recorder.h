// The recorder of a host's own loop, shared by the adapters
// (lfd_mujoco_recorder_*, lfd_bullet_recorder_*): after each of the host's
// steps, step() reads the observation through the adapter's mapping,
// computes reward and end flags, and appends the transition to an
// lfd_dataset. What differs per simulator (how to read the host's state and
// tell that its physics failed) is a RecordSource; the episode protocol,
// the dataset's spaces, the horizon and the handles are here once.
//
// The handles a host holds are numbers, never addresses: the table keeps the
// live recorders so a destroyed or forged handle is refused with
// LFD_E_INVALID_HANDLE without ever being dereferenced, and a second thread
// using a recorder in use gets LFD_E_BUSY.
#ifndef LFD_ADAPTERS_COMMON_ADAPTER_RECORDER_H_
#define LFD_ADAPTERS_COMMON_ADAPTER_RECORDER_H_

#include <memory>
#include <string>
#include <vector>

#include "adapter_env.h"
#include "adapter_options.h"
#include "lfd/lfd.h"

namespace lfd_adapter {

// A host's simulation seen through a mapping.
class RecordSource {
 public:
  virtual ~RecordSource() = default;
  // obs_dim, act_dim, fields, action bounds (empty: none), horizon (the
  // mapping's; 0 = none).
  virtual const EnvShape& shape() const = 0;
  // LFD_E_NUMERIC when the host's state cannot start an episode (not
  // finite, or beyond the simulator's bounds).
  virtual void check_start() const = 0;
  // A new episode begins at the host's current state (held-success
  // streaks restart).
  virtual void begin() = 0;
  // Remembers what the next transition is measured against (positions of
  // velocity terms, time, failure counters): called at begin and after
  // every recorded step that did not end the episode.
  virtual void mark() = 0;
  // True when the physics went bad since mark() (the transition is then
  // not recorded).
  virtual bool failed() const = 0;
  virtual void observe(float* obs) = 0;
  // Reward and LFD_END_TERMINATED / LFD_END_SUCCESS of the transition
  // since mark() for action act (horizon excluded).
  virtual void evaluate(const float* act, float* reward, uint32_t* end_flags) = 0;
  // The mapping's goal `name` (see adapter_goals.h's Goals::set).
  virtual void set_goal(const char* name, const double* values, uint32_t n) = 0;
};

class Recorder {
 public:
  // `api` names the adapter's calls in messages ("lfd_bullet_recorder").
  // Options: horizon (default: the mapping's). ds must match the mapping:
  // LFD_E_INVALID_HANDLE (ds), LFD_E_DIMENSION (other dims, a discrete
  // dataset, or action bounds other than the mapping's); the mapping's
  // fields and bounds are given to ds when it has none.
  Recorder(std::unique_ptr<RecordSource> source, Options& opts, lfd_dataset* ds,
           const std::string& api);
  ~Recorder();  // discards an open episode

  // LFD_E_STATE when an episode is open (or as lfd_dataset_begin_episode),
  // LFD_E_NUMERIC when the host's state is not finite.
  void begin(int32_t quality_level);
  // One transition for the action the host applied: LFD_E_STATE (no
  // episode), LFD_E_INVALID_ARGUMENT (NULL act), LFD_E_NUMERIC (NaN/Inf
  // act, or a non-finite observation). Physics that failed since the last
  // call closes the episode as TRUNCATED | SIM_FAILURE without recording
  // the bad transition (an episode left with no step is discarded).
  void step(const float* act, float* reward_out, uint32_t* end_flags_out);
  // LFD_E_STATE (no episode), or as lfd_dataset_end_episode.
  void end(uint32_t end_flags);
  void set_goal(const char* name, const double* values, uint32_t n);

  RecordSource& source() { return *source_; }

 private:
  std::unique_ptr<RecordSource> source_;
  lfd_dataset* ds_;
  std::string api_;
  uint32_t horizon_ = 0;
  bool open_ = false;
  uint32_t steps_ = 0;
  std::vector<float> obs_;   // the observation before the next action
  std::vector<float> next_;  // scratch
};

// The live recorders of this adapter library: takes ownership and returns
// the new handle. `family` ('M' MuJoCo, 'B' Bullet) is part of every handle,
// so one adapter never takes another's recorder for its own.
void* add_recorder(std::unique_ptr<Recorder> r, char family);
// Removes and destroys the recorder of handle h (NULL: nothing):
// LFD_E_INVALID_HANDLE, LFD_E_BUSY.
void destroy_recorder(const void* h);

// The recorder of a handle, marked busy for the life of this object:
// LFD_E_INVALID_HANDLE (NULL, unknown or destroyed), LFD_E_BUSY.
class RecorderUse {
 public:
  explicit RecorderUse(const void* h);
  ~RecorderUse();
  RecorderUse(const RecorderUse&) = delete;
  RecorderUse& operator=(const RecorderUse&) = delete;
  Recorder* operator->() const { return r_; }

 private:
  const void* h_;
  Recorder* r_;
};

}  // namespace lfd_adapter

#endif  // LFD_ADAPTERS_COMMON_ADAPTER_RECORDER_H_
