// Initialization of an actor-critic's policy by behavior cloning on
// demonstrations, before its RL (the bc_init_* keys of the online learners,
// docs/learners/ppo.md "Initialization from demonstrations"): Adam on the
// policy network alone, MSE between the Gaussian mean (in the env's action
// units, what the rollout feeds the env before clipping) and the demonstrated
// actions clipped into the action bounds, or cross-entropy on the logits for
// discrete actions. The log-std and the value network are left as they are.
//
// The Gaussian-likelihood form (loss nll, what IRPO's BC phase uses, as the
// `imitation` library's BC): -log pi(a|s) - entropy_coef H with the free
// log-std trained too, and, with val_fraction > 0, a held-out split whose
// loss is measured after every epoch, the parameters with the lowest one
// kept at the end.
#ifndef LFD_SDK_LEARNERS_BC_INIT_H_
#define LFD_SDK_LEARNERS_BC_INIT_H_

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/normalizer.h"
#include "core/space.h"
#include "data/dataset.h"
#include "data/transitions.h"
#include "nn/tensor.h"
#include "rl/actor_critic.h"

namespace lfd {

struct BcInitOptions {
  enum class Loss { kMse, kNll };
  uint64_t steps = 0;    // Adam steps; 0 = off
  double lr = 1e-3;
  uint32_t batch = 256;  // transitions per step (fewer at the end of an epoch)
  Loss loss = Loss::kMse;     // box actions (discrete: always cross-entropy)
  double entropy_coef = 0.0;  // kNll only
  double val_fraction = 0.0;  // held out for best-validation selection; 0 = none
};

// Reads bc_init_steps, bc_init_lr and bc_init_batch. With `likelihood` (a
// learner whose BC is its own phase, as irpo) also bc_init_loss,
// bc_init_entropy and bc_init_val_fraction, all with defaults from `def`.
BcInitOptions read_bc_init_options(ConfigReader& r, const BcInitOptions& def = BcInitOptions(),
                                   bool likelihood = false);

// What initialization did (loss over every demonstrated transition).
struct BcInitStats {
  bool done = false;
  uint64_t steps = 0, transitions = 0;
  double loss_before = NAN, loss_after = NAN;
  double best_val_loss = NAN;  // with a validation split: the kept parameters' loss
};

// Before cloning: LFD_E_STATE when there are no demonstrations,
// LFD_E_DIMENSION (naming both) when a dataset has another observation size
// or action space than the env `env_name`.
void check_bc_init_demos(const std::vector<Dataset>& demos, uint32_t obs_dim,
                         const ActionSpace& act_space, const std::string& env_name,
                         const char* owner);

// The training data: observations normalized with `norm` (when not null,
// exactly as the collector normalizes them), box actions clipped into
// act_space's bounds, discrete actions as labels.
struct BcInitData {
  nn::Matrix obs;               // obs_dim x N
  nn::Matrix act;               // act_dim x N (box)
  std::vector<int32_t> labels;  // N (discrete)
  bool discrete = false;
  size_t size() const { return static_cast<size_t>(obs.cols()); }
};
BcInitData bc_init_data(const Transitions& t, const ActionSpace& act_space,
                        const RunningNormalizer* norm);

// The mean loss of ac's policy on every sample of d (MSE of the mean, or
// cross-entropy of the logits; with loss kNll the Gaussian negative
// log-likelihood minus entropy_coef times the entropy). With idx, only on the
// samples idx[0..n).
double bc_init_loss(const rl::ActorCritic& ac, const BcInitData& d,
                    const BcInitOptions& o = BcInitOptions());
double bc_init_loss(const rl::ActorCritic& ac, const BcInitData& d, const BcInitOptions& o,
                    const uint32_t* idx, size_t n);

// o.steps Adam steps (lr o.lr, fresh moments) on ac->pi() (and, with kNll,
// its log-std) over minibatches of d drawn epoch by epoch with an Rng seeded
// from `seed`; with a validation split, the best-validation parameters at
// the end. LFD_E_NUMERIC when the loss stops being finite (*ac is then left
// as it was).
BcInitStats bc_init_train(const BcInitOptions& o, const BcInitData& d, uint64_t seed,
                          rl::ActorCritic* ac, const char* owner);

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_BC_INIT_H_
