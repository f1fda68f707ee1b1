// An env over a dynamics world the host owns (lfd_bullet_env_attach): the
// mapping (mapping.h) says what forms the observation and how the action
// drives the bodies; lfd steps the host's world with stepSimulation, checks
// every body after each call, and restores the state captured at attach
// time on reset. It never adds, removes, deletes or re-creates a body,
// shape or constraint; hinge motors it drives are put back as they were
// when the env is destroyed.
#ifndef LFD_ADAPTERS_BULLET_ATTACHED_ENV_H_
#define LFD_ADAPTERS_BULLET_ATTACHED_ENV_H_

#include <btBulletDynamicsCommon.h>

#include <memory>
#include <string>

#include "adapter_env.h"
#include "adapter_options.h"

namespace lfd_bullet {

// Parses the mapping, resolves its references against the world
// (LFD_E_FORMAT naming the line for an index out of range or a body of the
// wrong kind) and reads the options horizon, max_position, max_velocity.
std::unique_ptr<lfd_adapter::AdapterEnv> make_attached_env(btDiscreteDynamicsWorld* world,
                                                           const std::string& mapping,
                                                           lfd_adapter::Options& opts);

}  // namespace lfd_bullet

#endif  // LFD_ADAPTERS_BULLET_ATTACHED_ENV_H_
