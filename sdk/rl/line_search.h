// Backtracking line search under a KL bound (TRPO; soft expert guidance adds
// its demonstration constraint through TrialResult::feasible), and the scaling
// of a natural-gradient direction to the trust region's boundary.
//
// Trials theta = theta0 + f * full_step with f = backtrack_ratio^k,
// k = 0 .. max_backtracks - 1. A trial is accepted, and the search stops, when
//   - surrogate and kl are finite and feasible is true,
//   - kl <= max_kl,
//   - improvement = surrogate - surrogate0 >= accept_ratio * f * expected_improvement
//     (expected_improvement = g^T full_step, the linear model's gain at f = 1),
//   - and, with require_improvement, improvement > 0.
// The surrogate is MAXIMISED. When no trial passes, theta0 is restored.
#ifndef LFD_SDK_RL_LINE_SEARCH_H_
#define LFD_SDK_RL_LINE_SEARCH_H_

#include <functional>

#include "nn/tensor.h"

namespace lfd::rl {

struct LineSearchOptions {
  int max_backtracks = 10;       // trials (SEEDS.md S0: fractions 0.5^j, j = 0..9)
  double backtrack_ratio = 0.5;  // in (0, 1)
  double accept_ratio = 0.1;     // actual / expected improvement must exceed this
  double max_kl = 0.01;          // delta (SEEDS.md: 0.01)
  bool require_improvement = true;
};

// What the caller reports for the parameters it was last given.
struct TrialResult {
  double surrogate = 0.0;  // objective to maximise
  double kl = 0.0;         // mean KL(old || trial)
  bool feasible = true;    // extra constraints (e.g. demonstration discrepancy)
};

struct LineSearchResult {
  bool accepted = false;
  double step_fraction = 0.0;         // f of the accepted trial, 0 when none
  int trials = 0;                     // trials evaluated
  double surrogate = 0.0;             // at the final parameters (surrogate0 when none)
  double improvement = 0.0;           // surrogate - surrogate0 (0 when none)
  double expected_improvement = 0.0;  // f * expected_improvement of the accepted trial
  double kl = 0.0;                    // of the accepted trial (0 when none)
};

// set_params(theta) installs parameters; evaluate() reports on the installed
// ones. On return the installed parameters are the accepted trial's, or theta0
// (set again, exactly) when none was accepted. Throws LFD_E_INVALID_ARGUMENT
// for bad options, LFD_E_DIMENSION when theta0 and full_step differ in size,
// LFD_E_NUMERIC for a non-finite theta0, full_step, surrogate0 or expected
// improvement. Trials with non-finite values are rejected, not thrown.
LineSearchResult backtracking_line_search(const nn::Vector& theta0, const nn::Vector& full_step,
                                          double surrogate0, double expected_improvement,
                                          const std::function<void(const nn::Vector&)>& set_params,
                                          const std::function<TrialResult()>& evaluate,
                                          const LineSearchOptions& options = LineSearchOptions());

// The factor beta = sqrt(2 max_kl / (s^T F s)) that puts beta * s on the
// boundary of the quadratic trust region 1/2 x^T F x <= max_kl (TRPO's full
// step). shs = s^T F s. Throws LFD_E_INVALID_ARGUMENT for max_kl <= 0 and
// LFD_E_NUMERIC for shs <= 0 or not finite.
double trust_region_scale(double shs, double max_kl);

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_LINE_SEARCH_H_
