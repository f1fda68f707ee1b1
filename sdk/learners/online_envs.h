// The vector of env copies an online learner collects on: env 0 a view of
// the host's env (not owned), the others made from its name.
#ifndef LFD_SDK_LEARNERS_ONLINE_ENVS_H_
#define LFD_SDK_LEARNERS_ONLINE_ENVS_H_

#include <cstdint>
#include <memory>
#include <string>

#include "env/vec_env.h"
#include "learners/env_shape.h"
#include "rl/env_view.h"

namespace lfd {

// num_envs copies of the host's env: env 0 is a view of it (not owned), the
// others are made with make_env from its name, so num_envs > 1 needs an env
// made from a spec. Rebuilt only when the env's name changes.
class OnlineEnvs {
 public:
  // LFD_E_CONFIG when a copy cannot be made or has other dimensions.
  VecEnv& bind(Env* env, uint32_t num_envs, uint32_t num_threads, const EnvShape& shape,
               const char* owner);
  void set_target(Env* env);  // the view follows env (nullptr detaches)
  void drop();                // forget the copies (after a checkpoint load)

 private:
  std::unique_ptr<VecEnv> vec_;
  rl::EnvView* view_ = nullptr;  // owned by vec_
  std::string name_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_ONLINE_ENVS_H_
