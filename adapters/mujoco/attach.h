// lfd_mujoco_env_attach's env: a MappedEnv over a model and data the host
// owns. lfd never frees or reallocates them (MjEnv with owns = false); the
// host must not step the data while an lfd call on the env runs.
#ifndef LFD_ADAPTERS_MUJOCO_ATTACH_H_
#define LFD_ADAPTERS_MUJOCO_ATTACH_H_

#include <memory>

#include "file_env.h"

namespace lfd_mujoco {

// LFD_E_INVALID_ARGUMENT (NULL model, data or mapping), LFD_E_FORMAT
// (mapping), LFD_E_CONFIG. Default name "mujoco:attached".
std::unique_ptr<MappedEnv> make_attached_env(mjModel* m, mjData* d, const char* mapping,
                                             lfd_adapter::Options& opts);

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_ATTACH_H_
