#include "rl/constrained_step.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace lfd::rl {
namespace {

// The dual, minimized over nu >= 0 for a given lambda > 0 (convex in lambda):
//   G(lambda) = (q - 2 nu r + nu^2 s) / (2 lambda) + nu c + lambda delta,
//   nu*(lambda) = max(0, (r - lambda c) / s).
double nu_of(double lambda, double r, double s, double c) {
  return std::max(0.0, (r - lambda * c) / s);
}
double dual_of(double lambda, double q, double r, double s, double c, double delta) {
  const double nu = nu_of(lambda, r, s, c);
  return (q - 2 * nu * r + nu * nu * s) / (2 * lambda) + nu * c + lambda * delta;
}

}  // namespace

const char* constraint_case_name(ConstraintCase c) {
  switch (c) {
    case ConstraintCase::kInactive: return "inactive";
    case ConstraintCase::kDual: return "dual";
    case ConstraintCase::kInfeasible: return "infeasible";
  }
  return "?";
}

DualSolution solve_constrained_dual(double q, double r, double s, double c, double delta) {
  if (!std::isfinite(q) || !std::isfinite(r) || !std::isfinite(s) || !std::isfinite(c) ||
      !std::isfinite(delta) || q < 0 || s < 0 || !(delta > 0))
    fail(LFD_E_INVALID_ARGUMENT, "constrained step: q=%g r=%g s=%g c=%g delta=%g (q, s >= 0, "
         "delta > 0, all finite)", q, r, s, c, delta);
  DualSolution d;
  const double tiny = 1e-300;
  const auto inactive = [&] {
    d.which = ConstraintCase::kInactive;
    d.lambda = std::sqrt(std::max(q, tiny) / (2 * delta));
    d.nu = 0;
    d.dual_value = std::sqrt(2 * q * delta);
    return d;
  };
  if (s <= 0) {
    if (c >= 0) return inactive();
    d.which = ConstraintCase::kInfeasible;
    return d;
  }
  if (c * c / s > 2 * delta) {
    if (c >= 0) return inactive();
    d.which = ConstraintCase::kInfeasible;
    return d;
  }
  d.which = ConstraintCase::kDual;
  // The two pieces of G: nu > 0 (region A: r - lambda c > 0) and nu = 0
  // (region B). Each piece's unconstrained minimizer, projected into its
  // region; G is convex, so the smaller of the two is the minimum.
  const double A = std::max(0.0, q - r * r / s);
  const double B = 2 * delta - c * c / s;  // >= 0 here
  const double big = 1e300;
  const double lambda_a = B > 0 ? std::sqrt(std::max(A, tiny) / B) : big;
  const double lambda_b = std::sqrt(std::max(q, tiny) / (2 * delta));
  // Region A as an interval (lo, hi) of lambda > 0.
  double a_lo = 0, a_hi = big, b_lo = 0, b_hi = big;
  bool a_empty = false, b_empty = false;
  if (c > 0) {
    if (r <= 0) {
      a_empty = true;
    } else {
      a_hi = r / c;
      b_lo = r / c;
    }
  } else if (c < 0) {
    const double m = r / c;  // region A: lambda > m
    if (m > 0) {
      a_lo = m;
      b_hi = m;
    } else {
      b_empty = true;
    }
  } else {
    if (r > 0) b_empty = true;
    else a_empty = true;
  }
  double best = std::numeric_limits<double>::infinity(), best_lambda = lambda_b;
  const auto consider = [&](double lambda) {
    lambda = std::max(lambda, tiny);
    const double v = dual_of(lambda, q, r, s, c, delta);
    if (v < best) {
      best = v;
      best_lambda = lambda;
    }
  };
  if (!a_empty) consider(std::min(std::max(lambda_a, a_lo), a_hi));
  if (!b_empty) consider(std::min(std::max(lambda_b, b_lo), b_hi));
  d.lambda = best_lambda;
  d.nu = nu_of(best_lambda, r, s, c);
  d.dual_value = best;
  return d;
}

void constrained_step_coefficients(const DualSolution& d, double* a, double* beta) {
  if (d.which == ConstraintCase::kInfeasible || !(d.lambda > 0)) {
    *a = *beta = 0;
    return;
  }
  *a = 1.0 / d.lambda;
  *beta = -d.nu / d.lambda;
}

DirectionRule constrained_direction(const nn::Vector& b, double c, DualSolution* solution) {
  return [&b, c, solution](const StepContext& ctx) {
    const nn::Vector hinv_b = ctx.solve(b);
    const double q = static_cast<double>(ctx.g.dot(ctx.hinv_g));
    const double r = static_cast<double>(ctx.g.dot(hinv_b));
    const double s = static_cast<double>(b.dot(hinv_b));
    const DualSolution d = solve_constrained_dual(std::max(0.0, q), r, std::max(0.0, s), c,
                                                  ctx.max_kl);
    if (solution) *solution = d;
    if (d.which == ConstraintCase::kInactive) return trpo_direction(ctx);
    StepDirection dir;
    double a = 0, beta = 0;
    constrained_step_coefficients(d, &a, &beta);
    dir.full_step = static_cast<float>(a) * ctx.hinv_g + static_cast<float>(beta) * hinv_b;
    dir.expected_improvement = static_cast<double>(ctx.g.dot(dir.full_step));
    // Over the tolerance (c < 0) the step must first get back under it, at
    // the surrogate's expense if need be.
    dir.require_improvement = c >= 0 && dir.expected_improvement > 0;
    return dir;
  };
}

}  // namespace lfd::rl
