// The dimensions an online learner was built for: observation size, action
// space and state size of its env.
#ifndef LFD_SDK_LEARNERS_ENV_SHAPE_H_
#define LFD_SDK_LEARNERS_ENV_SHAPE_H_

#include <cstdint>

#include "core/space.h"
#include "data/state_archive.h"
#include "env/env.h"

namespace lfd {

struct EnvShape {
  uint32_t obs_dim = 0, state_dim = 0;
  ActionSpace act_space;
  static EnvShape of(const EnvSpec& spec);
  bool fits(const EnvSpec& spec) const;
  // Entries "space" (obs_dim, kind, dim, n, state_dim), "act_low" and
  // "act_high". Loading: LFD_E_FORMAT for an invalid space.
  void describe(StateArchive& ar);
};

// For set_env: LFD_E_DIMENSION naming both shapes when a prepared learner
// is given an env of other dimensions (env may be null).
void check_env_fits(const Env* env, bool prepared, const EnvShape& shape, const char* owner);

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_ENV_SHAPE_H_
