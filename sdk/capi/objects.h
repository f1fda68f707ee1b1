// What each handle kind holds.
#ifndef LFD_SDK_CAPI_OBJECTS_H_
#define LFD_SDK_CAPI_OBJECTS_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "capi/boundary.h"
#include "core/config.h"
#include "data/dataset.h"
#include "env/env.h"
#include "env/vec_env.h"
#include "capi/policy_object.h"
#include "learners/learner.h"

namespace lfd::capi {

// Each env handle stages its outputs in buffers of its own, never in one shared
// by the thread: an env's callbacks may call lfd_env_step on another env (a
// wrapper env), and that nested call must not touch the outer call's staging.
// The handle's exclusive access keeps a call on the same env out meanwhile.
struct EnvObject {
  std::unique_ptr<Env> env;
  std::vector<float> staging;  // one observation
};
struct VecEnvObject {
  std::unique_ptr<VecEnv> venv;
  std::vector<float> obs, final_obs;  // obs: observations, then rewards
  std::vector<uint32_t> flags;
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
