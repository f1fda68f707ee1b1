// VINS's action selection (Luo, Xu, Ma, ICLR 2020, Alg. 2 POLICY): k
// candidates a0 + alpha xi_i, xi_i ~ U[-1, 1]^m, around the BC action (option
// "bc") or around 0 (option "zero"), clipped to the action bounds; the one
// whose predicted next state has the highest value wins,
//   i* = argmax_i V(M(s, a_i)).
// The networks "value" and "model" take raw (unnormalized) observation
// coordinates; the model predicts the change of its coordinates. The
// candidate noise is drawn from an Rng seeded with a hash of the snapshot's
// seed and the observation's bytes, so one observation always gets one action.
#ifndef LFD_SDK_POLICY_VINS_SHOOT_H_
#define LFD_SDK_POLICY_VINS_SHOOT_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/space.h"
#include "nn/mlp.h"

namespace lfd {

constexpr const char* kVinsShootProcedure = "vins_shoot";

struct VinsShootParams {
  uint32_t k = 64;         // candidates per call
  float alpha = 0.1f;      // half-width of the candidate box
  bool zero_base = false;  // option "zero": candidates around 0, not the BC action
  uint64_t seed = 0;       // < 2^53 (stored as a double)
  // Observation coordinates the model sees and predicts (ascending).
  std::vector<uint32_t> model_idx;
  // For each value input, its position in model_idx.
  std::vector<uint32_t> value_pos;

  // Procedure parameters: k, alpha, option (0 bc, 1 zero), seed, model_dims,
  // value_dims, model.<j> (obs coordinate), value.<j> (position in model_idx).
  void to_params(std::map<std::string, double>* out) const;
  // LFD_E_FORMAT for a missing or out-of-range entry.
  static VinsShootParams from_params(const std::map<std::string, double>& p, uint32_t obs_dim);
};

// Chooses the action for raw observation `obs` (obs_dim floats); `base` is
// the BC action (ignored with zero_base). Batched over the k candidates;
// thread-local scratch, so allocation-free after a thread's first call.
// The candidates' noise comes from `rng` when given (online collection),
// else from an Rng seeded with hash(p.seed, obs) (the snapshot's rule).
void vins_shoot(const VinsShootParams& p, const nn::Mlp& value, const nn::Mlp& model,
                const ActionSpace& as, const float* obs, uint32_t obs_dim, const float* base,
                float* act, Rng* rng = nullptr);
// The Rng the snapshot's rule seeds for observation `obs`.
Rng vins_obs_rng(uint64_t seed, const float* obs, uint32_t obs_dim);
// Writes candidate a0 + alpha xi, xi ~ U[-1, 1]^m (a0 = base, or 0 with
// zero_base), clipped to the action bounds, into out (as.dim floats).
void vins_candidate(const VinsShootParams& p, const ActionSpace& as, const float* base, Rng& rng,
                    float* out);

class ActProcedure;
class Policy;
struct PolicySnapshot;
// The "vins_shoot" ActProcedure of a snapshot (its entry in
// policy/act_procedures.cc); LFD_E_FORMAT for bad parameters or networks.
std::unique_ptr<ActProcedure> make_vins_shoot(const PolicySnapshot& snap, const Policy& policy);

}  // namespace lfd

#endif  // LFD_SDK_POLICY_VINS_SHOOT_H_
