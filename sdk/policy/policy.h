// A loaded, immutable policy: the runtime behind lfd_policy_*. Built from a
// PolicySnapshot; acting is const and thread-safe (scratch is thread-local),
// and allocation-free after a thread's first call at a given size.
#ifndef LFD_SDK_POLICY_POLICY_H_
#define LFD_SDK_POLICY_POLICY_H_

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "data/policy_snapshot.h"
#include "nn/mlp.h"

namespace lfd {

class Policy;

// A named action-selection procedure (LFD_ACT_PROCEDURE), e.g. VINS's
// value-guided shooting. Built once per policy from its snapshot; the known
// ones are the fixed table of policy/act_procedures.h.
class ActProcedure {
 public:
  virtual ~ActProcedure() = default;
  // obs_norm: normalized observation; base: the "pi" network's action for it
  // (already squashed/clipped). Writes the chosen action.
  virtual void act(const Policy& policy, const float* obs, const float* obs_norm,
                   const float* base, float* act) const = 0;
};

class Policy {
 public:
  // Validates the snapshot (LFD_E_FORMAT) and builds the networks.
  explicit Policy(PolicySnapshot snapshot);
  ~Policy();

  const PolicySnapshot& snapshot() const { return snap_; }
  uint32_t obs_dim() const { return snap_.obs_dim; }
  uint32_t act_dim() const { return snap_.act_space.dim; }
  const nn::Mlp& network(const std::string& name) const;  // LFD_E_NOT_FOUND
  const nn::Mlp& pi() const { return *pi_; }

  // Deterministic action for one observation. Throws LFD_E_NUMERIC for a
  // non-finite observation.
  void act(const float* obs, float* act) const;
  // n observations, row after row.
  void act_batch(uint32_t n, const float* obs, float* act) const;

  // Helpers shared with learners: normalize an observation, and map the
  // pi network's raw output to the deterministic action.
  void normalize(const float* obs, float* out) const;
  void output_to_action(const float* out, float* act) const;

 private:
  PolicySnapshot snap_;
  std::vector<std::string> names_;
  std::vector<nn::Mlp> nets_;
  const nn::Mlp* pi_ = nullptr;
  std::unique_ptr<ActProcedure> procedure_;
  size_t scratch_floats_ = 0;
};

}  // namespace lfd

#endif  // LFD_SDK_POLICY_POLICY_H_
