// lfd_mujoco_recorder: records demonstrations from a loop the host runs on
// its own model and data. After each of the host's steps, step() reads the
// observation through the mapping, computes reward and end flags, and
// appends the transition to an lfd_dataset.
//
// The handles a host holds are plain pointers; RecorderRegistry keeps the
// set of live ones so a destroyed or forged pointer is refused with
// LFD_E_INVALID_HANDLE without ever being dereferenced, and a second thread
// using a recorder in use gets LFD_E_BUSY.
#ifndef LFD_ADAPTERS_MUJOCO_RECORDER_H_
#define LFD_ADAPTERS_MUJOCO_RECORDER_H_

#include <memory>
#include <vector>

#include "adapter_options.h"
#include "lfd/lfd.h"
#include "mj_mapping.h"

namespace lfd_mujoco {

class Recorder {
 public:
  // Options: horizon (default: the mapping's). LFD_E_INVALID_ARGUMENT,
  // LFD_E_INVALID_HANDLE (ds), LFD_E_DIMENSION (ds dims differ from the
  // mapping's), LFD_E_FORMAT (mapping), LFD_E_CONFIG. Sets ds's fields from
  // the mapping when ds has none.
  Recorder(const mjModel* m, mjData* d, const char* mapping, lfd_adapter::Options& opts,
           lfd_dataset* ds);
  ~Recorder();  // discards an open episode

  // LFD_E_STATE when an episode is open (or as lfd_dataset_begin_episode).
  void begin(int32_t quality_level);
  // One transition for the action the host applied. LFD_E_STATE (no
  // episode), LFD_E_NUMERIC (NaN/Inf act). A non-finite state or a MuJoCo
  // auto-reset since the last call closes the episode as
  // TRUNCATED | SIM_FAILURE without recording the bad transition (an
  // episode left with no step is discarded).
  void step(const float* act, float* reward, uint32_t* end_flags);
  void end(uint32_t end_flags);

  const Mapping& mapping() const { return mapping_; }

 private:
  void remember_physics();
  bool physics_failed() const;

  const mjModel* m_;
  mjData* d_;
  Mapping mapping_;
  lfd_dataset* ds_;
  uint32_t horizon_ = 0;
  bool open_ = false;
  uint32_t steps_ = 0;
  std::vector<float> obs_;   // the observation before the next action
  std::vector<float> next_;  // scratch
  int warnings_[4] = {0, 0, 0, 0};
  double time_ = 0.0;
};

// The live recorder handles.
namespace internal {
// Takes ownership; returns the handle.
void* add(std::unique_ptr<Recorder> r);
// The recorder of handle h, marked busy until release(); throws
// LFD_E_INVALID_HANDLE (unknown) or LFD_E_BUSY.
Recorder* acquire(const void* h);
void release(const void* h) noexcept;
// Removes and returns the recorder (LFD_E_INVALID_HANDLE, LFD_E_BUSY).
std::unique_ptr<Recorder> remove(const void* h);
}  // namespace internal

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_RECORDER_H_
