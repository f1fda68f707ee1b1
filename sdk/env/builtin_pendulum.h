// builtin:pendulum -- see docs/envs.md for its dynamics, reward, success rule,
// options and scripted expert.
#ifndef LFD_SDK_ENV_BUILTIN_PENDULUM_H_
#define LFD_SDK_ENV_BUILTIN_PENDULUM_H_

#include <memory>

#include "core/config.h"
#include "env/env.h"

namespace lfd {

// Options are read with ConfigReader (unknown keys: LFD_E_CONFIG).
std::unique_ptr<Env> make_pendulum(const Config& cfg);

}  // namespace lfd

#endif  // LFD_SDK_ENV_BUILTIN_PENDULUM_H_
