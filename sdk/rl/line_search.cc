#include "rl/line_search.h"

#include <cmath>

#include "core/error.h"

namespace lfd::rl {

LineSearchResult backtracking_line_search(const nn::Vector& theta0, const nn::Vector& full_step,
                                          double surrogate0, double expected_improvement,
                                          const std::function<void(const nn::Vector&)>& set_params,
                                          const std::function<TrialResult()>& evaluate,
                                          const LineSearchOptions& o) {
  if (o.max_backtracks < 1)
    fail(LFD_E_INVALID_ARGUMENT, "backtracking_line_search: max_backtracks is %d, expected >= 1",
         o.max_backtracks);
  if (!(o.backtrack_ratio > 0.0 && o.backtrack_ratio < 1.0))
    fail(LFD_E_INVALID_ARGUMENT,
         "backtracking_line_search: backtrack_ratio is %g, expected in (0, 1)", o.backtrack_ratio);
  if (!std::isfinite(o.accept_ratio))
    fail(LFD_E_INVALID_ARGUMENT, "backtracking_line_search: accept_ratio must be finite");
  if (!(o.max_kl > 0.0) || !std::isfinite(o.max_kl))
    fail(LFD_E_INVALID_ARGUMENT, "backtracking_line_search: max_kl is %g, expected finite > 0",
         o.max_kl);
  if (!set_params || !evaluate)
    fail(LFD_E_INVALID_ARGUMENT, "backtracking_line_search: set_params and evaluate are required");
  if (theta0.size() != full_step.size())
    fail(LFD_E_DIMENSION, "backtracking_line_search: theta0 has %ld values, full_step %ld",
         static_cast<long>(theta0.size()), static_cast<long>(full_step.size()));
  if (!theta0.allFinite() || !full_step.allFinite())
    fail(LFD_E_NUMERIC, "backtracking_line_search: theta0 or full_step is not finite");
  if (!std::isfinite(surrogate0) || !std::isfinite(expected_improvement))
    fail(LFD_E_NUMERIC,
         "backtracking_line_search: surrogate0 (%g) or expected_improvement (%g) "
         "is not finite",
         surrogate0, expected_improvement);

  LineSearchResult res;
  res.surrogate = surrogate0;
  double frac = 1.0;
  for (int k = 0; k < o.max_backtracks; ++k, frac *= o.backtrack_ratio) {
    set_params(theta0 + static_cast<float>(frac) * full_step);
    const TrialResult t = evaluate();
    ++res.trials;
    if (!std::isfinite(t.surrogate) || !std::isfinite(t.kl) || !t.feasible) continue;
    const double improvement = t.surrogate - surrogate0;
    const double expected = frac * expected_improvement;
    if (t.kl > o.max_kl) continue;
    if (improvement < o.accept_ratio * expected) continue;
    if (o.require_improvement && !(improvement > 0.0)) continue;
    res.accepted = true;
    res.step_fraction = frac;
    res.surrogate = t.surrogate;
    res.improvement = improvement;
    res.expected_improvement = expected;
    res.kl = t.kl;
    return res;
  }
  set_params(theta0);
  return res;
}

double trust_region_scale(double shs, double max_kl) {
  if (!(max_kl > 0.0) || !std::isfinite(max_kl))
    fail(LFD_E_INVALID_ARGUMENT, "trust_region_scale: max_kl is %g, expected finite > 0", max_kl);
  if (!(shs > 0.0) || !std::isfinite(shs))
    fail(LFD_E_NUMERIC, "trust_region_scale: s^T F s is %g, expected finite > 0", shs);
  return std::sqrt(2.0 * max_kl / shs);
}

}  // namespace lfd::rl
