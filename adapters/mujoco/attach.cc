#include "attach.h"

#include "adapter_error.h"

namespace lfd_mujoco {

std::unique_ptr<MappedEnv> make_attached_env(mjModel* m, mjData* d, const char* mapping,
                                             lfd_adapter::Options& opts) {
  if (m == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'model' is NULL");
  if (d == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'data' is NULL");
  if (mapping == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'mapping' is NULL");
  return std::make_unique<MappedEnv>(m, d, false, mapping, opts, "mujoco:attached");
}

}  // namespace lfd_mujoco
