// Limited-memory BFGS (Nocedal & Wright, "Numerical Optimization", 2nd ed.,
// Alg. 7.4 and 7.5) for small smooth problems over a float parameter vector:
// the L-BFGS critic fit of the trust-region learners (SEEDS.md S0: max_iter
// 25, history 5), and anything else that wants a full-batch quasi-Newton fit.
//
// Each iteration: direction d = -H g from the two-loop recursion over the
// last `history` pairs (s, y) with H0 = (s'y / y'y) I (d = -g on the first
// iteration and after a reset), then a line search along d satisfying the
// strong Wolfe conditions
//   f(x + t d) <= f(x) + c1 t g'd   and   |g(x + t d)'d| <= c2 |g'd|
// (N&W Alg. 3.5/3.6: bracketing, then zoom with safeguarded cubic
// interpolation). The first trial step is min(1, 1 / ||g||_1) on the first
// iteration and 1 afterwards. A pair with s'y <= 1e-10 * ||s|| * ||y|| is
// skipped (keeps H positive definite).
//
// The arithmetic is in double; x is rounded to float (the objective's type)
// at every evaluated point, and s = x_new - x_old uses those rounded points.
// Deterministic: the same objective and start give the same floats.
//
// Non-finite values: a non-finite value or gradient at the starting point
// throws LFD_E_NUMERIC. At a trial point it counts as a failed sufficient-
// decrease test, so the step is shrunk (a point where the objective blows up
// is never accepted). When an exception escapes (from the objective, or
// LFD_E_NUMERIC), *x is left as it was on entry.
#ifndef LFD_SDK_NN_LBFGS_H_
#define LFD_SDK_NN_LBFGS_H_

#include <functional>

#include "nn/tensor.h"

namespace lfd::nn {

struct LbfgsOptions {
  int max_iter = 25;           // iterations (line searches); SEEDS.md critic: 25
  int history = 5;             // (s, y) pairs kept; SEEDS.md critic: 5
  int max_evals = 0;           // objective evaluations in all; 0 = 25 * max_iter
  int max_line_search = 20;    // evaluations per line search
  double grad_tol = 1e-7;      // stop when max_i |g_i| <= grad_tol
  double change_tol = 1e-12;   // stop when |f_new - f_old| <= change_tol * max(1, |f_old|)
                               // or max_i |x_new - x_old| <= change_tol
  double c1 = 1e-4, c2 = 0.9;  // Wolfe constants, 0 < c1 < c2 < 1
};

enum class LbfgsStatus {
  kGradient,          // grad_tol reached (also at the start)
  kChange,            // change_tol reached
  kMaxIterations,     // max_iter line searches done
  kMaxEvaluations,    // max_evals reached
  kLineSearchFailed,  // no point with sufficient decrease along d; x is the best so far
};

struct LbfgsResult {
  double value = 0.0;         // f at the returned x
  double initial_value = 0.0; // f at the start
  double grad_norm = 0.0;     // max_i |g_i| at the returned x
  int iterations = 0;         // line searches that moved x
  int evaluations = 0;        // objective calls
  LbfgsStatus status = LbfgsStatus::kMaxIterations;
};

// f(x, grad): returns the value at x and writes the gradient (resized by f
// or already of x's size) into *grad.
using LbfgsObjective = std::function<double(const Vector& x, Vector* grad)>;

// Minimises f from *x, writing the result into *x (the point with the
// lowest value found, always one where f was evaluated). Throws
// LFD_E_INVALID_ARGUMENT for bad options or an empty x, LFD_E_DIMENSION when
// the gradient's size differs from x's, LFD_E_NUMERIC as described above.
LbfgsResult lbfgs_minimize(const LbfgsObjective& f, Vector* x,
                           const LbfgsOptions& options = LbfgsOptions());

const char* lbfgs_status_name(LbfgsStatus s);

}  // namespace lfd::nn

#endif  // LFD_SDK_NN_LBFGS_H_
