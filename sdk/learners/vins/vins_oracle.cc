#include "learners/vins/vins_oracle.h"

#include <vector>

#include "core/error.h"

namespace lfd {
namespace {

// Puts the env back where the search started: set_state restarts the
// horizon's count unless the task's state holds it, hence continue_episode_at.
void restore(Env& env, const std::vector<double>& state, uint32_t t, float* scratch) {
  env.set_state(state.data(), scratch);
  env.continue_episode_at(t);
}

}  // namespace

void vins_shoot_oracle(const VinsShootParams& p, const nn::Mlp& value, Env& env, const float* obs,
                       const float* base, float* act, Rng& rng) {
  const EnvSpec& sp = env.spec();
  if (sp.state_dim == 0)
    fail(LFD_E_UNSUPPORTED,
         "the VINS oracle model needs an env with get_state/set_state; env '%s' has none",
         sp.name.c_str());
  if (!env.episode_active())
    fail(LFD_E_STATE, "the VINS oracle model needs an active episode of env '%s'; call reset",
         sp.name.c_str());
  if (sp.act_space.is_discrete())
    fail(LFD_E_DIMENSION, "the VINS oracle model needs box actions; env '%s' has %s",
         sp.name.c_str(), sp.act_space.describe().c_str());
  if (obs == nullptr || act == nullptr || (!p.zero_base && base == nullptr))
    fail(LFD_E_INVALID_ARGUMENT, "vins_shoot_oracle: obs, act and (without zero_base) base "
         "must not be NULL");
  const Eigen::Index k = p.k, m = sp.act_space.dim;
  const Eigen::Index dv = static_cast<Eigen::Index>(p.value_pos.size());
  if (k == 0) fail(LFD_E_INVALID_ARGUMENT, "vins_shoot_oracle: k is 0, expected at least 1");
  if (value.input_dim() != dv || value.output_dim() != 1)
    fail(LFD_E_DIMENSION, "vins_shoot_oracle: 'value' maps %u to %u values, expected %u to 1",
         value.input_dim(), value.output_dim(), static_cast<uint32_t>(dv));
  for (uint32_t q : p.value_pos)
    if (q >= p.model_idx.size() || p.model_idx[q] >= sp.obs_dim)
      fail(LFD_E_DIMENSION, "vins_shoot_oracle: value position %u does not name one of the %u "
           "observation values of env '%s'", q, sp.obs_dim, sp.name.c_str());

  // Candidates, drawn as vins_shoot draws them.
  nn::Matrix cand(m, k);
  for (Eigen::Index i = 0; i < k; ++i)
    vins_candidate(p, sp.act_space, base, rng, cand.col(i).data());

  std::vector<double> saved(sp.state_dim);
  env.get_state(saved.data());
  const uint32_t t = env.steps_in_episode();
  std::vector<float> next(sp.obs_dim);
  nn::Matrix xv(dv, k), yv;
  try {
    for (Eigen::Index i = 0; i < k; ++i) {
      if (i > 0) restore(env, saved, t, next.data());
      env.step(cand.col(i).data(), next.data());
      for (Eigen::Index j = 0; j < dv; ++j) xv(j, i) = next[p.model_idx[p.value_pos[j]]];
    }
  } catch (...) {
    restore(env, saved, t, next.data());
    throw;
  }
  restore(env, saved, t, next.data());

  value.infer_batch(xv, yv);
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < k; ++i)
    if (yv(0, i) > yv(0, best)) best = i;
  for (Eigen::Index d = 0; d < m; ++d) act[d] = cand(d, best);
}

}  // namespace lfd
