// What each handle kind holds.
#ifndef LFD_SDK_CAPI_OBJECTS_H_
#define LFD_SDK_CAPI_OBJECTS_H_

#include <memory>

#include "capi/boundary.h"
#include "core/config.h"
#include "data/dataset.h"
#include "env/env.h"
#include "capi/policy_object.h"
#include "learners/learner.h"

namespace lfd::capi {

struct EnvObject {
  std::unique_ptr<Env> env;
};
struct LearnerObject {
  std::unique_ptr<Learner> learner;
  uintptr_t env_handle = 0;  // the env given to set_env (not owned)
};

// An env's lfd_env_info (lfd_env_info, lfd_vec_env_info).
struct lfd_env_info env_info_of(const Env& env);

// Config of a (possibly NULL) handle, copied.
Config config_of(const lfd_config* cfg);

}  // namespace lfd::capi

#endif  // LFD_SDK_CAPI_OBJECTS_H_
