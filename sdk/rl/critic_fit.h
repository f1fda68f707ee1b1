// Fitting the value network of an ActorCritic to value targets, as the
// trust-region learners do after each policy step (SEEDS.md S0, RLFrame's
// TRPO/MCPO): the loss is
//   L(w) = mean_i (V_w(s_i) - R_i)^2 + l2 * sum over weight matrices ||W||_F^2
// (biases are not penalised; RLFrame's torch code sums over every parameter,
// biases included — with l2 = 1e-3 the difference is immaterial).
//
// Methods:
//   kLbfgs  full batch, nn::lbfgs_minimize with max_iter / history (RLFrame:
//           25 and 5, l2 1e-3); deterministic, no RNG.
//   kAdam   `epochs` passes over a random permutation in minibatches of
//           `minibatch` samples, one Adam step each (the caller's Adam, so its
//           moments persist across fits and can be checkpointed).
#ifndef LFD_SDK_RL_CRITIC_FIT_H_
#define LFD_SDK_RL_CRITIC_FIT_H_

#include <cstdint>

#include "core/collective.h"
#include "core/rng.h"
#include "nn/adam.h"
#include "nn/mlp.h"
#include "nn/tensor.h"
#include "rl/actor_critic.h"
#include "rl/rollout.h"

namespace lfd::rl {

enum class CriticMethod { kLbfgs, kAdam };

struct CriticFitOptions {
  CriticMethod method = CriticMethod::kLbfgs;
  float l2 = 1e-3f;          // weight penalty (both methods)
  int lbfgs_iters = 25;      // kLbfgs: L-BFGS iterations
  int lbfgs_history = 5;     // kLbfgs: (s, y) pairs
  uint32_t epochs = 5;       // kAdam
  uint32_t minibatch = 64;   // kAdam (clamped to the batch size)
  float lr = 1e-3f;          // kAdam: the learning rate used for this fit
};

struct CriticFitStats {
  double loss_before = 0.0;  // full-batch L (with the penalty) before the fit
  double loss_after = 0.0;   // and after
  double mse_after = 0.0;    // the MSE part after (what a curve's value_loss shows)
  int iterations = 0;        // L-BFGS iterations or Adam steps
  int evaluations = 0;       // full-batch loss evaluations (L-BFGS) or minibatches
};

// L(w) at the network's current parameters on obs (input_dim x B) and
// targets (1 x B); when grad is not null writes dL/dw (num_params). Runs the
// training forward (and backward with grad), overwriting vf.grads(). Throws
// LFD_E_DIMENSION for mismatched shapes or a network with output_dim != 1,
// LFD_E_INVALID_ARGUMENT for a negative or non-finite l2.
double critic_loss(nn::Mlp& vf, const nn::Matrix& obs, const nn::RowVector& targets, float l2,
                   nn::Vector* grad, double* mse = nullptr);

// Fits vf in place. `adam` (size vf.num_params(), its lr is set to o.lr) and
// `rng` (minibatch order) are required for kAdam and unused for kLbfgs.
// Throws as critic_loss, LFD_E_INVALID_ARGUMENT for bad options or a missing
// adam/rng, LFD_E_NUMERIC when the loss is not finite (vf unchanged then).
// With a distributed `coll` (core/collective.h; not owned), every loss and
// gradient is the mean over the ranks of their own batches' (equal sizes),
// so L-BFGS and Adam take the same steps on every rank.
CriticFitStats fit_critic(nn::Mlp& vf, const nn::Matrix& obs, const nn::RowVector& targets,
                          const CriticFitOptions& o, nn::Adam* adam = nullptr,
                          Rng* rng = nullptr, const Collective* coll = nullptr);

// The same for an ActorCritic's "vf" on a filled buffer: observations
// buf.obs, targets buf.ret (after compute_advantages).
CriticFitStats fit_critic(ActorCritic& ac, const RolloutBuffer& buf, const CriticFitOptions& o,
                          nn::Adam* adam = nullptr, Rng* rng = nullptr,
                          const Collective* coll = nullptr);

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_CRITIC_FIT_H_
