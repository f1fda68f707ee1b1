#include "learners/env_shape.h"

#include "core/error.h"

namespace lfd {

EnvShape EnvShape::of(const EnvSpec& spec) {
  EnvShape s;
  s.obs_dim = spec.obs_dim;
  s.state_dim = spec.state_dim;
  s.act_space = spec.act_space;
  return s;
}

bool EnvShape::fits(const EnvSpec& spec) const {
  return spec.obs_dim == obs_dim && spec.act_space.compatible(act_space) &&
         spec.state_dim == state_dim;
}

void check_env_fits(const Env* env, bool prepared, const EnvShape& shape, const char* owner) {
  if (env == nullptr || !prepared) return;
  const EnvSpec& s = env->spec();
  if (!shape.fits(s))
    fail(LFD_E_DIMENSION, "%s was trained on %u observation values and %s actions (state_dim "
         "%u); env '%s' has %u, %s, %u", owner, shape.obs_dim, shape.act_space.describe().c_str(),
         shape.state_dim, s.name.c_str(), s.obs_dim, s.act_space.describe().c_str(), s.state_dim);
}

void EnvShape::describe(StateArchive& ar) {
  ar.pack("space", obs_dim, act_space.kind, act_space.dim, act_space.n, state_dim);
  ar.item("act_low", act_space.low);
  ar.item("act_high", act_space.high);
  if (ar.saving()) return;
  const ActionSpace& as = act_space;
  const bool kind_ok = (as.kind == LFD_SPACE_BOX && as.n == 0 && as.dim > 0) ||
                       (as.kind == LFD_SPACE_DISCRETE && as.dim == 1 && as.n >= 2);
  if (!kind_ok || obs_dim == 0 || (!as.low.empty() && as.low.size() != as.dim) ||
      as.low.size() != as.high.size())
    ar.reject("'space' holds an invalid observation or action space");
}

}  // namespace lfd
