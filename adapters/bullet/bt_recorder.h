// lfd_bullet_recorder's view of a host's world: the RecordSource
// (adapters/common/adapter_recorder.h) that reads the world through a
// Bullet mapping after each of the host's own steps (lfd steps nothing), and
// tells a failed step (a body non-finite or beyond the bounds) from a normal
// one. The episode protocol, the dataset and the handles are the shared
// Recorder's.
#ifndef LFD_ADAPTERS_BULLET_BT_RECORDER_H_
#define LFD_ADAPTERS_BULLET_BT_RECORDER_H_

#include <btBulletDynamicsCommon.h>

#include <memory>
#include <string>

#include "adapter_options.h"
#include "adapter_recorder.h"

namespace lfd_bullet {

// Options: horizon, max_position, max_velocity. LFD_E_FORMAT (mapping, or a
// reference the world does not have), LFD_E_CONFIG, and the Recorder's
// errors (dataset).
std::unique_ptr<lfd_adapter::Recorder> make_recorder(btDiscreteDynamicsWorld* world,
                                                     const std::string& mapping,
                                                     lfd_adapter::Options& opts, lfd_dataset* ds);

}  // namespace lfd_bullet

#endif  // LFD_ADAPTERS_BULLET_BT_RECORDER_H_
