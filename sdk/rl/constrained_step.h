// The linearized trust-region problem with one constraint (soft expert
// guidance, Jing et al. AAAI 2020, Eq. 5-7; the CPO dual of Achiam et al.,
// 2017, with a single constraint; SEEDS.md §1.1-1.2):
//
//   maximize g'x  subject to  b'x <= c  and  1/2 x'Hx <= delta,
//
// with c = d - D(theta_k) (the room left under the tolerance). In terms of
// q = g'H^-1 g, r = g'H^-1 b, s = b'H^-1 b:
//   kInactive    c >= 0 and c^2/s > 2 delta: every point of the trust region
//                is feasible; the TRPO step x = sqrt(2 delta / q) H^-1 g;
//   kInfeasible  c < 0 and c^2/s > 2 delta: no point of the trust region is
//                feasible; the caller recovers (minimizes D) instead;
//   kDual        otherwise: lambda*, nu* >= 0 maximize the dual
//                  -1/(2 lambda) (q - 2 r nu + s nu^2) + nu c - lambda delta
//                and x = (H^-1 g - nu* H^-1 b) / lambda*.
// (With s = 0 the constraint does not depend on x: inactive when c >= 0,
// infeasible otherwise.)
#ifndef LFD_SDK_RL_CONSTRAINED_STEP_H_
#define LFD_SDK_RL_CONSTRAINED_STEP_H_

#include "nn/tensor.h"
#include "rl/trpo_step.h"

namespace lfd::rl {

enum class ConstraintCase { kInactive, kDual, kInfeasible };
const char* constraint_case_name(ConstraintCase c);

struct DualSolution {
  ConstraintCase which = ConstraintCase::kInactive;
  double lambda = 0.0, nu = 0.0;  // kDual (kInactive: lambda = sqrt(q / 2 delta), nu = 0)
  double dual_value = 0.0;        // the dual's value at (lambda, nu) (kDual, kInactive)
};

// Throws LFD_E_INVALID_ARGUMENT for q < 0, s < 0, delta <= 0 or a
// non-finite input.
DualSolution solve_constrained_dual(double q, double r, double s, double c, double delta);

// The full step x of the solution: coefficients of H^-1 g and H^-1 b
// (x = a H^-1 g + beta H^-1 b). kInfeasible gives zeros.
void constrained_step_coefficients(const DualSolution& d, double* a, double* beta);

// A direction rule for trust_region_step (rl/trpo_step.h) with the
// constraint gradient b and room c: solves the dual and writes the case into
// *solution. In the infeasible case it returns a zero step (the caller should
// not call the step then; see solve_constrained_dual).
DirectionRule constrained_direction(const nn::Vector& b, double c, DualSolution* solution);

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_CONSTRAINED_STEP_H_
