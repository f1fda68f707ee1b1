// An Env over a host simulator given as lfd_env_callbacks (the public C
// struct). See docs/envs.md, "Host environments".
#ifndef LFD_SDK_ENV_CALLBACK_ENV_H_
#define LFD_SDK_ENV_CALLBACK_ENV_H_

#include <memory>

#include "env/env.h"
#include "lfd/lfd.h"

namespace lfd {

// Validates and copies the callback table (bounds and name are copied too;
// `user` is not owned and must outlive the env). Throws
// LFD_E_INVALID_ARGUMENT naming the bad field. The returned env calls
// cb.destroy(user) exactly once, from its destructor. A callback returning
// non-zero (or throwing) makes the call fail with LFD_E_CALLBACK.
std::unique_ptr<Env> make_callback_env(const lfd_env_callbacks& cb, void* user);

}  // namespace lfd

#endif  // LFD_SDK_ENV_CALLBACK_ENV_H_
