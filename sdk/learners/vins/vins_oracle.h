// The "VINS w/ oracle model" ablation (Luo, Xu, Ma, ICLR 2020, Table 2): the
// shooting of vins_shoot.h with the environment's own dynamics in place of
// the learned model M. Each candidate is tried on the env from the current
// state (set_state, step), and the value scores the state it really leads
// to. Needs an env with get_state/set_state; the env's episode (state and
// step count) is left as it was, so the caller then steps it with the action.
#ifndef LFD_SDK_LEARNERS_VINS_VINS_ORACLE_H_
#define LFD_SDK_LEARNERS_VINS_VINS_ORACLE_H_

#include "core/rng.h"
#include "env/env.h"
#include "policy/vins_shoot.h"
#include "nn/mlp.h"

namespace lfd {

// Chooses the action for the env's current state. `obs` is its observation
// (kept for symmetry with vins_shoot; the oracle reads the env, not obs);
// `base` is the BC action
// (ignored with p.zero_base). Candidates a0 + alpha xi, xi ~ U[-1, 1]^m from
// `rng`, clipped to the env's action bounds; `value` (raw observation units)
// is evaluated, batched, on the value coordinates of each candidate's true
// next observation (p.model_idx[p.value_pos[j]]). Writes act_dim floats.
// LFD_E_UNSUPPORTED when the env has no state support, LFD_E_STATE without
// an active episode, LFD_E_DIMENSION when `value` or p do not fit the env.
// The env is restored (state and step count) also when a step throws.
void vins_shoot_oracle(const VinsShootParams& p, const nn::Mlp& value, Env& env, const float* obs,
                       const float* base, float* act, Rng& rng);

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_VINS_VINS_ORACLE_H_
