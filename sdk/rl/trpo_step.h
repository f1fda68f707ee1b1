// One trust-region policy step (TRPO, Schulman et al., 2015, as RLFrame's
// trpo/mcpo step does it; SEEDS.md S0, docs/rl_trust_region.md):
//   1. g = grad of the surrogate L at theta_old (maximised),
//   2. x = (F + damping I)^-1 g by conjugate gradient over Fisher products,
//   3. a full step Delta from a DIRECTION RULE (TRPO's: beta x with
//      beta = sqrt(2 max_kl / x'(F + damping I)x), expected gain g'Delta),
//   4. the backtracking line search of rl/line_search.h over
//      theta_old + backtrack^k Delta, accepting the first trial with
//      mean KL(old || trial) <= max_kl, improvement >= accept_ratio * f * g'Delta,
//      improvement > 0 (unless the rule says otherwise) and `feasible`.
//
// Extension point for soft expert guidance (one linear constraint, SEEDS.md
// §1.2 step 8): TrpoStepHooks::direction replaces step 3. It gets g, H^-1 g,
// the product v -> Hv and a CG solver b -> H^-1 b with the same options (so
// it can form H^-1 b for its constraint gradient b, the dual's q, r, s and
// Delta = (H^-1 g - nu H^-1 b) / lambda in this maximising convention), and
// may switch off require_improvement (recovery steps). TrpoStepHooks::feasible
// adds the check D_c(theta) <= d to every line-search trial. (Its infeasible
// case, a recovery by direct minimisation of D_c without a line search, does
// not go through this step at all.)
#ifndef LFD_SDK_RL_TRPO_STEP_H_
#define LFD_SDK_RL_TRPO_STEP_H_

#include <functional>

#include "core/collective.h"
#include "nn/tensor.h"
#include "rl/conjugate_gradient.h"
#include "rl/fisher.h"
#include "rl/line_search.h"

namespace lfd::rl {

struct TrpoStepOptions {
  double max_kl = 0.01;       // delta (SEEDS.md: 0.01)
  float damping = 0.01f;      // added to F (SEEDS.md: 1e-2)
  CgOptions cg;               // 20 iterations (SEEDS.md)
  int line_search_steps = 10; // fractions backtrack^k, k = 0..steps-1
  double backtrack = 0.5;
  double accept_ratio = 0.1;  // actual / expected improvement must reach this
};

// What a direction rule is given; everything is at theta_old. H = F + damping I.
struct StepContext {
  const nn::Vector& g;                              // surrogate gradient
  const nn::Vector& hinv_g;                         // H^-1 g (CG)
  const MatVecF& hvp;                               // v -> H v
  const std::function<nn::Vector(const nn::Vector&)>& solve;  // b -> H^-1 b (CG)
  double max_kl;
};

struct StepDirection {
  nn::Vector full_step;               // Delta
  double expected_improvement = 0.0;  // g' Delta (linear model's gain at fraction 1)
  bool require_improvement = true;    // line search: demand improvement > 0
};

using DirectionRule = std::function<StepDirection(const StepContext&)>;

// TRPO's rule: Delta = sqrt(2 max_kl / x'Hx) x with x = H^-1 g. Throws
// LFD_E_NUMERIC when x'Hx is not positive and finite.
StepDirection trpo_direction(const StepContext& c);

struct TrpoStepHooks {
  DirectionRule direction;         // empty: trpo_direction
  std::function<bool()> feasible;  // empty: always; called with a trial installed
  // trpo_step only: a term added to the maximized surrogate (the penalty
  // baselines' -lambda D, imitation's -D), evaluated with the parameters
  // installed; with a non-null grad also its gradient (called so once, at
  // theta_old, in policy_get_params layout).
  std::function<double(nn::Vector* grad)> objective_term;
};

struct TrpoStepStats {
  bool accepted = false;
  double step_fraction = 0.0;         // accepted f (0 when none)
  int trials = 0;                     // line-search trials evaluated
  double surrogate_before = 0.0;
  double surrogate_after = 0.0;       // at the final parameters
  double improvement = 0.0;           // surrogate_after - surrogate_before
  double expected_improvement = 0.0;  // g'Delta of the full step
  double kl = 0.0;                    // measured mean KL of the accepted trial (0 when none)
  double grad_norm = 0.0;             // ||g||
  int cg_iterations = 0;
  double cg_relative_residual = 0.0;
};

// The step over abstract parameters (tests, other parameterisations).
// set_params installs a parameter vector; evaluate reports surrogate and KL
// (to theta0's policy) for the installed one. On return the accepted trial's
// parameters are installed, or theta0 exactly. A zero g gives no step
// (accepted false, no trial). Throws LFD_E_DIMENSION for inconsistent sizes,
// LFD_E_INVALID_ARGUMENT for bad options, LFD_E_NUMERIC for a non-finite g,
// surrogate0 or direction (theta0 is installed again before any throw that
// happens after a trial).
struct TrustRegionProblem {
  nn::Vector theta0;
  nn::Vector g;
  double surrogate0 = 0.0;
  MatVecF hvp;  // v -> (F + damping I) v; the damping is the caller's
  std::function<void(const nn::Vector&)> set_params;
  std::function<TrialResult()> evaluate;
};
TrpoStepStats trust_region_step(const TrustRegionProblem& p, const TrpoStepOptions& o,
                                const TrpoStepHooks& hooks = TrpoStepHooks());

// The step on a policy: surrogate and its gradient from policy_surrogate,
// Fisher products on batch.obs (FisherVectorProduct with o.damping), KL
// from policy_mean_kl against theta_old's distributions on batch.obs.
// Overwrites policy.net->grads(). With a distributed `coll` (not owned;
// every rank's batch of the same size): the surrogate and its gradient, every
// Fisher-vector product and every trial's surrogate and KL are the means
// over the ranks, so CG and the line search take the same step on every
// rank. Hooks are not averaged (replicated learners use none).
TrpoStepStats trpo_step(const PolicyRef& policy, const SurrogateBatch& batch,
                        const TrpoStepOptions& o, const TrpoStepHooks& hooks = TrpoStepHooks(),
                        const Collective* coll = nullptr);

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_TRPO_STEP_H_
