// Central finite differences for the gradient tests of lfd::nn.
#ifndef LFD_TESTS_UNIT_NN_FD_CHECK_H_
#define LFD_TESTS_UNIT_NN_FD_CHECK_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>

#include "core/rng.h"

namespace lfd::nn::testing {

constexpr double kFdTol = 1e-2;

// Max |analytic - numeric| over max |numeric| (floored at 1e-4), where numeric
// is the central difference of f with step h at each of the n values of x
// (changed in place and restored). f is evaluated in float, differenced in double.
inline double fd_rel_error(float* x, size_t n, const std::function<double()>& f,
                           const float* analytic, double h = 1e-3) {
  double max_err = 0.0, max_num = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const float save = x[i];
    const float xp = static_cast<float>(save + h), xm = static_cast<float>(save - h);
    x[i] = xp;
    const double fp = f();
    x[i] = xm;
    const double fm = f();
    x[i] = save;
    const double num = (fp - fm) / (static_cast<double>(xp) - static_cast<double>(xm));
    max_err = std::max(max_err, std::abs(num - static_cast<double>(analytic[i])));
    max_num = std::max(max_num, std::abs(num));
  }
  return max_err / std::max(max_num, 1e-4);
}

// The same check with the largest analytic entry made 20 % too big: a test
// asserts this FAILS, so that the check itself is shown to be able to fail.
inline double fd_rel_error_of_wrong(float* x, size_t n, const std::function<double()>& f,
                                    const float* analytic, double h = 1e-3) {
  Eigen::VectorXf wrong = Eigen::Map<const Eigen::VectorXf>(analytic, static_cast<long>(n));
  Eigen::Index k = 0;
  wrong.cwiseAbs().maxCoeff(&k);
  wrong(k) *= 1.2f;
  return fd_rel_error(x, n, f, wrong.data(), h);
}

inline Eigen::MatrixXf random_matrix(Eigen::Index r, Eigen::Index c, Rng& rng, double lo = -1.0,
                                     double hi = 1.0) {
  Eigen::MatrixXf m(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = static_cast<float>(rng.uniform(lo, hi));
  return m;
}

}  // namespace lfd::nn::testing

#endif  // LFD_TESTS_UNIT_NN_FD_CHECK_H_
