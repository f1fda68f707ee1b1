#include "rl/conjugate_gradient.h"

#include <cmath>

#include "core/error.h"

namespace lfd::rl {
namespace {

template <typename Vec>
void check_product(const Vec& ap, Eigen::Index n) {
  if (ap.size() != n)
    fail(LFD_E_DIMENSION, "conjugate_gradient: the product returned %ld values, expected %ld",
         static_cast<long>(ap.size()), static_cast<long>(n));
  if (!ap.allFinite()) fail(LFD_E_NUMERIC, "conjugate_gradient: the product A p is not finite");
}

template <typename Vec, typename MatVec>
Vec solve(const MatVec& apply_a, const Vec& b, const CgOptions& opt, CgStats* stats) {
  using Scalar = typename Vec::Scalar;
  if (opt.max_iterations < 1)
    fail(LFD_E_INVALID_ARGUMENT, "conjugate_gradient: max_iterations is %d, expected >= 1",
         opt.max_iterations);
  if (!(opt.tolerance >= 0.0) || !std::isfinite(opt.tolerance))
    fail(LFD_E_INVALID_ARGUMENT, "conjugate_gradient: tolerance is %g, expected finite >= 0",
         opt.tolerance);
  if (!b.allFinite()) fail(LFD_E_NUMERIC, "conjugate_gradient: b is not finite");
  CgStats st;
  const Eigen::Index n = b.size();
  Vec x = Vec::Zero(n);
  Vec r = b;  // r = b - A x with x = 0
  Vec p = r;
  const double b_norm = static_cast<double>(b.norm());
  const double stop = opt.tolerance * b_norm;
  double rr = static_cast<double>(r.squaredNorm());
  st.status = CgStatus::kMaxIterations;
  if (std::sqrt(rr) <= stop || b_norm == 0.0) {
    st.status = CgStatus::kConverged;
  } else {
    for (int it = 0; it < opt.max_iterations; ++it) {
      const Vec ap = apply_a(p);
      check_product(ap, n);
      ++st.iterations;
      const double pap = static_cast<double>(p.dot(ap));
      if (!(pap > 0.0)) {
        st.status = CgStatus::kNotPositiveDefinite;
        break;
      }
      const double alpha = rr / pap;
      x += static_cast<Scalar>(alpha) * p;
      r -= static_cast<Scalar>(alpha) * ap;
      const double rr_new = static_cast<double>(r.squaredNorm());
      if (std::sqrt(rr_new) <= stop) {
        rr = rr_new;
        st.status = CgStatus::kConverged;
        break;
      }
      p = r + static_cast<Scalar>(rr_new / rr) * p;
      rr = rr_new;
    }
  }
  st.residual_norm = std::sqrt(rr);
  st.relative_residual = b_norm > 0.0 ? st.residual_norm / b_norm : 0.0;
  if (stats) *stats = st;
  return x;
}

}  // namespace

Eigen::VectorXf conjugate_gradient(const MatVecF& apply_a, const Eigen::VectorXf& b,
                                   const CgOptions& options, CgStats* stats) {
  return solve<Eigen::VectorXf>(apply_a, b, options, stats);
}

Eigen::VectorXd conjugate_gradient(const MatVecD& apply_a, const Eigen::VectorXd& b,
                                   const CgOptions& options, CgStats* stats) {
  return solve<Eigen::VectorXd>(apply_a, b, options, stats);
}

}  // namespace lfd::rl
