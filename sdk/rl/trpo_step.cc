#include "rl/trpo_step.h"

#include <cmath>
#include <vector>

#include "core/error.h"

namespace lfd::rl {

namespace {

void check_options(const TrpoStepOptions& o) {
  if (!(o.max_kl > 0) || !std::isfinite(o.max_kl))
    fail(LFD_E_INVALID_ARGUMENT, "trpo step: max_kl is %g; expected a finite value > 0",
         o.max_kl);
  if (!(o.damping >= 0.0f) || !std::isfinite(o.damping))
    fail(LFD_E_INVALID_ARGUMENT, "trpo step: damping is %g; expected a finite value >= 0",
         static_cast<double>(o.damping));
  if (o.line_search_steps < 1)
    fail(LFD_E_INVALID_ARGUMENT, "trpo step: line_search_steps is %d; expected >= 1",
         o.line_search_steps);
  // backtrack / accept_ratio / CG options are checked by their consumers.
}

}  // namespace

StepDirection trpo_direction(const StepContext& c) {
  const nn::Vector hx = c.hvp(c.hinv_g);
  const double shs = static_cast<double>(c.hinv_g.dot(hx));
  const double beta = trust_region_scale(shs, c.max_kl);
  StepDirection d;
  d.full_step = static_cast<float>(beta) * c.hinv_g;
  d.expected_improvement = static_cast<double>(c.g.dot(d.full_step));
  return d;
}

TrpoStepStats trust_region_step(const TrustRegionProblem& p, const TrpoStepOptions& o,
                                const TrpoStepHooks& hooks) {
  check_options(o);
  if (!p.hvp || !p.set_params || !p.evaluate)
    fail(LFD_E_INVALID_ARGUMENT, "trpo step: hvp, set_params and evaluate are required");
  if (p.g.size() != p.theta0.size() || p.theta0.size() == 0)
    fail(LFD_E_DIMENSION, "trpo step: gradient has %lld values, parameters %lld (must match, "
         "> 0)", static_cast<long long>(p.g.size()), static_cast<long long>(p.theta0.size()));
  if (!p.g.allFinite() || !std::isfinite(p.surrogate0))
    fail(LFD_E_NUMERIC, "trpo step: the surrogate (%g) or its gradient is not finite",
         p.surrogate0);
  TrpoStepStats st;
  st.surrogate_before = st.surrogate_after = p.surrogate0;
  st.grad_norm = static_cast<double>(p.g.norm());
  if (st.grad_norm == 0) return st;  // nothing to gain to first order

  CgStats cg;
  const nn::Vector x = conjugate_gradient(p.hvp, p.g, o.cg, &cg);
  st.cg_iterations = cg.iterations;
  st.cg_relative_residual = cg.relative_residual;
  const std::function<nn::Vector(const nn::Vector&)> solve = [&](const nn::Vector& b) {
    return conjugate_gradient(p.hvp, b, o.cg);
  };
  const StepContext ctx{p.g, x, p.hvp, solve, o.max_kl};
  const StepDirection dir = hooks.direction ? hooks.direction(ctx) : trpo_direction(ctx);
  if (dir.full_step.size() != p.theta0.size())
    fail(LFD_E_DIMENSION, "trpo step: the direction rule gave %lld values for %lld parameters",
         static_cast<long long>(dir.full_step.size()),
         static_cast<long long>(p.theta0.size()));
  st.expected_improvement = dir.expected_improvement;

  LineSearchOptions ls;
  ls.max_backtracks = o.line_search_steps;
  ls.backtrack_ratio = o.backtrack;
  ls.accept_ratio = o.accept_ratio;
  ls.max_kl = o.max_kl;
  ls.require_improvement = dir.require_improvement;
  std::function<TrialResult()> evaluate = p.evaluate;
  if (hooks.feasible)
    evaluate = [&]() {
      TrialResult r = p.evaluate();
      r.feasible = r.feasible && hooks.feasible();
      return r;
    };
  const LineSearchResult r = backtracking_line_search(
      p.theta0, dir.full_step, p.surrogate0, dir.expected_improvement, p.set_params, evaluate, ls);
  st.accepted = r.accepted;
  st.step_fraction = r.step_fraction;
  st.trials = r.trials;
  st.surrogate_after = r.surrogate;
  st.improvement = r.improvement;
  st.kl = r.kl;
  return st;
}

TrpoStepStats trpo_step(const PolicyRef& policy, const SurrogateBatch& batch,
                        const TrpoStepOptions& o, const TrpoStepHooks& hooks,
                        const Collective* coll) {
  check_options(o);
  check_policy(policy, "trpo step");
  const bool dist = coll != nullptr && coll->distributed();
  // The mean over the ranks of a vector and some scalars, in place.
  const auto mean = [&](nn::Vector* v, double* s, size_t ns, const char* what) {
    coll->mean(v ? v->data() : nullptr, v ? static_cast<size_t>(v->size()) : 0, s, ns, what);
  };
  TrustRegionProblem p;
  p.theta0 = policy_get_params(policy);
  p.surrogate0 = policy_surrogate(policy, batch, &p.g);
  if (hooks.objective_term) {
    nn::Vector gt;
    p.surrogate0 += hooks.objective_term(&gt);
    if (gt.size() != p.g.size())
      fail(LFD_E_DIMENSION, "trpo step: the objective term's gradient has %lld values, the "
           "policy %lld", static_cast<long long>(gt.size()), static_cast<long long>(p.g.size()));
    p.g += gt;
  }
  if (dist) mean(&p.g, &p.surrogate0, 1, "trpo surrogate gradient");
  FisherVectorProduct fvp(policy, batch.obs, o.damping);
  p.hvp = [&](const nn::Vector& v) {
    nn::Vector hv = fvp.apply(v);
    if (dist) mean(&hv, nullptr, 0, "trpo Fisher-vector product");
    return hv;
  };
  p.set_params = [&](const nn::Vector& t) { policy_set_params(policy, t); };
  p.evaluate = [&]() {
    TrialResult r;
    r.surrogate = policy_surrogate(policy, batch, nullptr);
    if (hooks.objective_term) r.surrogate += hooks.objective_term(nullptr);
    r.kl = policy_mean_kl(policy, batch.obs, fvp.old_distribution(), nullptr);
    if (dist) {
      double s[2] = {r.surrogate, r.kl};
      mean(nullptr, s, 2, "trpo line-search surrogate and KL");
      r.surrogate = s[0];
      r.kl = s[1];
    }
    return r;
  };
  try {
    return trust_region_step(p, o, hooks);
  } catch (...) {
    policy_set_params(policy, p.theta0);
    throw;
  }
}

}  // namespace lfd::rl
