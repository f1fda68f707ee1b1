#include "nn/lbfgs.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include "core/error.h"

namespace lfd::nn {

namespace {

using VecD = Eigen::VectorXd;

// One evaluated point on the search line x0 + t d.
struct Point {
  double t = 0.0, f = 0.0, dg = 0.0;  // step, value, directional derivative g'd
  VecD x, g;
  bool ok = false;                     // value and gradient finite
};

class Solver {
 public:
  Solver(const LbfgsObjective& f, const LbfgsOptions& o, int max_evals)
      : f_(f), o_(o), max_evals_(max_evals) {}

  int evals() const { return evals_; }
  bool out_of_evals() const { return evals_ >= max_evals_; }

  Point eval(const VecD& x) {
    xf_ = x.cast<float>();
    Point p;
    p.x = xf_.cast<double>();
    gf_.resize(xf_.size());
    p.f = f_(xf_, &gf_);
    ++evals_;
    if (gf_.size() != xf_.size())
      fail(LFD_E_DIMENSION, "lbfgs: the objective wrote a gradient of %lld values for %lld "
           "parameters", static_cast<long long>(gf_.size()), static_cast<long long>(xf_.size()));
    p.g = gf_.cast<double>();
    p.ok = std::isfinite(p.f) && p.g.allFinite();
    return p;
  }

  Point eval_on_line(const VecD& x0, const VecD& d, double t) {
    Point p = eval(x0 + t * d);
    p.t = t;
    p.dg = p.ok ? p.g.dot(d) : std::numeric_limits<double>::quiet_NaN();
    return p;
  }

  // Strong Wolfe line search from `start` (t = 0) along d (g'd < 0). Returns
  // false when no point with sufficient decrease was found.
  bool line_search(const Point& start, const VecD& d, double t, Point* out) {
    const double f0 = start.f, dg0 = start.dg;
    Point prev = start;
    int n = 0;
    while (n < o_.max_line_search && !out_of_evals()) {
      Point cur = eval_on_line(start.x, d, t);
      ++n;
      if (!cur.ok) {  // blown up: shrink towards the last good point
        t = prev.t + 0.5 * (t - prev.t);
        continue;
      }
      if (cur.f > f0 + o_.c1 * t * dg0 || (prev.t > 0 && cur.f >= prev.f))
        return zoom(start, prev, cur, d, n, out);
      if (std::abs(cur.dg) <= -o_.c2 * dg0) {
        *out = cur;
        return true;
      }
      if (cur.dg >= 0) return zoom(start, cur, prev, d, n, out);
      prev = cur;
      t *= 2.0;  // still descending: extrapolate
    }
    if (prev.t > 0) {  // sufficient decrease without the curvature condition
      *out = prev;
      return true;
    }
    return false;
  }

 private:
  // The minimiser of the cubic through (a.t, a.f, a.dg) and (b.t, b.f, b.dg),
  // safeguarded to the middle 80 % of the interval (bisection otherwise).
  static double interpolate(const Point& a, const Point& b) {
    const double lo = std::min(a.t, b.t), hi = std::max(a.t, b.t), w = hi - lo;
    const double mid = 0.5 * (lo + hi);
    if (!a.ok || !b.ok) return mid;
    const double d1 = a.dg + b.dg - 3.0 * (a.f - b.f) / (a.t - b.t);
    const double disc = d1 * d1 - a.dg * b.dg;
    if (!(disc >= 0)) return mid;
    const double d2 = std::copysign(std::sqrt(disc), b.t - a.t);
    const double den = b.dg - a.dg + 2.0 * d2;
    if (den == 0) return mid;
    const double t = b.t - (b.t - a.t) * (b.dg + d2 - d1) / den;
    if (!(t >= lo + 0.1 * w && t <= hi - 0.1 * w)) return mid;
    return t;
  }

  // N&W Alg. 3.6: lo has sufficient decrease (or is the start) and the
  // lowest value so far; the minimiser is bracketed between lo and hi.
  bool zoom(const Point& start, Point lo, Point hi, const VecD& d, int n, Point* out) {
    const double f0 = start.f, dg0 = start.dg;
    const double dinf = d.lpNorm<Eigen::Infinity>();
    while (n < o_.max_line_search && !out_of_evals()) {
      const double w = std::abs(hi.t - lo.t);
      // Steps below float resolution of x change nothing.
      if (w * dinf <= 1e-7 * std::max(1.0, start.x.lpNorm<Eigen::Infinity>())) break;
      const double t = interpolate(lo, hi);
      Point cur = eval_on_line(start.x, d, t);
      ++n;
      if (!cur.ok || cur.f > f0 + o_.c1 * t * dg0 || cur.f >= lo.f) {
        hi = cur;
      } else {
        if (std::abs(cur.dg) <= -o_.c2 * dg0) {
          *out = cur;
          return true;
        }
        if (cur.dg * (hi.t - lo.t) >= 0) hi = lo;
        lo = cur;
      }
    }
    if (lo.t > 0) {
      *out = lo;
      return true;
    }
    return false;
  }

  const LbfgsObjective& f_;
  const LbfgsOptions& o_;
  int max_evals_;
  int evals_ = 0;
  Vector xf_, gf_;
};

}  // namespace

const char* lbfgs_status_name(LbfgsStatus s) {
  switch (s) {
    case LbfgsStatus::kGradient: return "gradient tolerance";
    case LbfgsStatus::kChange: return "change tolerance";
    case LbfgsStatus::kMaxIterations: return "max_iter";
    case LbfgsStatus::kMaxEvaluations: return "max_evals";
    case LbfgsStatus::kLineSearchFailed: return "line search failed";
  }
  return "?";
}

LbfgsResult lbfgs_minimize(const LbfgsObjective& f, Vector* x, const LbfgsOptions& o) {
  if (x == nullptr || x->size() == 0)
    fail(LFD_E_INVALID_ARGUMENT, "lbfgs: x must be a non-empty vector");
  if (!f) fail(LFD_E_INVALID_ARGUMENT, "lbfgs: the objective is empty");
  if (o.max_iter < 1 || o.history < 1 || o.max_evals < 0 || o.max_line_search < 1)
    fail(LFD_E_INVALID_ARGUMENT, "lbfgs: max_iter (%d), history (%d) and max_line_search (%d) "
         "must be >= 1 and max_evals (%d) >= 0", o.max_iter, o.history, o.max_line_search,
         o.max_evals);
  if (!(o.grad_tol >= 0) || !(o.change_tol >= 0) || !std::isfinite(o.grad_tol) ||
      !std::isfinite(o.change_tol))
    fail(LFD_E_INVALID_ARGUMENT, "lbfgs: grad_tol (%g) and change_tol (%g) must be finite and "
         ">= 0", o.grad_tol, o.change_tol);
  if (!(o.c1 > 0 && o.c1 < o.c2 && o.c2 < 1))
    fail(LFD_E_INVALID_ARGUMENT, "lbfgs: Wolfe constants must satisfy 0 < c1 (%g) < c2 (%g) < 1",
         o.c1, o.c2);
  if (!x->allFinite()) fail(LFD_E_NUMERIC, "lbfgs: the starting point is not finite");

  const int max_evals = o.max_evals > 0 ? o.max_evals : 25 * o.max_iter;
  Solver solver(f, o, max_evals);
  Point cur = solver.eval(x->cast<double>());
  if (!cur.ok)
    fail(LFD_E_NUMERIC, "lbfgs: the objective's value (%g) or gradient at the start is not "
         "finite", cur.f);

  LbfgsResult res;
  res.initial_value = cur.f;
  std::deque<VecD> S, Y;
  std::deque<double> rho;
  std::vector<double> alpha;
  res.status = LbfgsStatus::kMaxIterations;
  for (int iter = 0; iter < o.max_iter; ++iter) {
    if (cur.g.lpNorm<Eigen::Infinity>() <= o.grad_tol) {
      res.status = LbfgsStatus::kGradient;
      break;
    }
    if (solver.out_of_evals()) {
      res.status = LbfgsStatus::kMaxEvaluations;
      break;
    }
    // Two-loop recursion: d = -H g.
    VecD q = cur.g;
    alpha.assign(S.size(), 0.0);
    for (size_t i = S.size(); i-- > 0;) {
      alpha[i] = rho[i] * S[i].dot(q);
      q -= alpha[i] * Y[i];
    }
    if (!S.empty()) q *= S.back().dot(Y.back()) / Y.back().squaredNorm();
    for (size_t i = 0; i < S.size(); ++i) {
      const double beta = rho[i] * Y[i].dot(q);
      q += (alpha[i] - beta) * S[i];
    }
    VecD d = -q;
    double dg = cur.g.dot(d);
    if (!(dg < 0)) {  // not a descent direction (rounding): restart from steepest descent
      S.clear();
      Y.clear();
      rho.clear();
      d = -cur.g;
      dg = cur.g.dot(d);
    }
    const double t0 = S.empty() ? std::min(1.0, 1.0 / cur.g.lpNorm<1>()) : 1.0;
    Point start = cur;
    start.t = 0;
    start.dg = dg;
    Point next;
    if (!solver.line_search(start, d, t0, &next)) {
      res.status = solver.out_of_evals() ? LbfgsStatus::kMaxEvaluations
                                         : LbfgsStatus::kLineSearchFailed;
      break;
    }
    VecD s = next.x - cur.x, y = next.g - cur.g;
    const double sy = s.dot(y);
    if (sy > 1e-10 * s.norm() * y.norm()) {
      if (static_cast<int>(S.size()) == o.history) {
        S.pop_front();
        Y.pop_front();
        rho.pop_front();
      }
      S.push_back(s);
      Y.push_back(y);
      rho.push_back(1.0 / sy);
    }
    const double f_old = cur.f;
    cur = std::move(next);
    ++res.iterations;
    if (std::abs(cur.f - f_old) <= o.change_tol * std::max(1.0, std::abs(f_old)) ||
        s.lpNorm<Eigen::Infinity>() <= o.change_tol) {
      res.status = LbfgsStatus::kChange;
      break;
    }
  }
  res.value = cur.f;
  res.grad_norm = cur.g.lpNorm<Eigen::Infinity>();
  res.evaluations = solver.evals();
  *x = cur.x.cast<float>();
  return res;
}

}  // namespace lfd::nn
