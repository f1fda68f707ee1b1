// lfd_mujoco_recorder's view of the host's simulation: the RecordSource
// (adapters/common/adapter_recorder.h) that reads the host's model and data
// through a mapping after each of its steps, and tells a failed step (a
// non-finite or huge state, or MuJoCo's own silent reset) from a normal
// one. The episode protocol, the dataset and the handles are the shared
// Recorder's.
#ifndef LFD_ADAPTERS_MUJOCO_RECORDER_H_
#define LFD_ADAPTERS_MUJOCO_RECORDER_H_

#include <memory>

#include "adapter_options.h"
#include "adapter_recorder.h"
#include "mj_mapping.h"

namespace lfd_mujoco {

// LFD_E_INVALID_ARGUMENT (NULL model, data or mapping), LFD_E_FORMAT
// (mapping), and the Recorder's errors (dataset, options).
std::unique_ptr<lfd_adapter::Recorder> make_recorder(const mjModel* m, mjData* d,
                                                     const char* mapping,
                                                     lfd_adapter::Options& opts,
                                                     lfd_dataset* ds);

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_RECORDER_H_
