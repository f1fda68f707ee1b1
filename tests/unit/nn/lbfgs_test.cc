// Tests of the L-BFGS minimiser (sdk/nn/lbfgs.h).
#include "nn/lbfgs.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/rng.h"

namespace lfd::nn {
namespace {

double rosenbrock(const Vector& x, Vector* g) {
  // sum_i 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2, computed in double.
  double f = 0;
  g->setZero(x.size());
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i], b = x[i + 1];
    const double u = b - a * a, v = 1 - a;
    f += 100 * u * u + v * v;
    (*g)[i] += static_cast<float>(-400 * u * a - 2 * v);
    (*g)[i + 1] += static_cast<float>(200 * u);
  }
  return f;
}

using lfd::testing::code_of;

TEST(LbfgsTest, MinimisesRosenbrock) {
  Vector x(2);
  x << -1.2f, 1.0f;
  LbfgsOptions o;
  o.max_iter = 200;
  o.history = 5;
  const LbfgsResult r = lbfgs_minimize(rosenbrock, &x, o);
  EXPECT_NEAR(x[0], 1.0, 1e-3) << lbfgs_status_name(r.status);
  EXPECT_NEAR(x[1], 1.0, 2e-3);
  EXPECT_LT(r.value, 1e-6);
  EXPECT_NEAR(r.initial_value, 24.2, 1e-4);
  EXPECT_LT(r.iterations, 200);  // stopped by a tolerance, not the cap
  EXPECT_NE(r.status, LbfgsStatus::kMaxIterations);
}

TEST(LbfgsTest, MinimisesAHigherDimensionalRosenbrock) {
  Vector x = Vector::Constant(6, -0.5f);
  LbfgsOptions o;
  o.max_iter = 500;
  const LbfgsResult r = lbfgs_minimize(rosenbrock, &x, o);
  for (Eigen::Index i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], 1.0, 5e-3) << i;
  EXPECT_LT(r.value, 1e-5);
}

TEST(LbfgsTest, MinimisesARandomConvexQuadratic) {
  // f = 1/2 x'Ax - b'x with A = Q diag(1..50) Q' (condition 50): x* = A^-1 b.
  const int n = 12;
  Rng rng(7);
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = rng.normal();
  Eigen::MatrixXd a = m * m.transpose() + Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b[i] = rng.normal();
  const Eigen::VectorXd xstar = a.ldlt().solve(b);
  auto f = [&](const Vector& xf, Vector* g) {
    const Eigen::VectorXd x = xf.cast<double>();
    const Eigen::VectorXd ax = a * x;
    *g = (ax - b).cast<float>();
    return 0.5 * x.dot(ax) - b.dot(x);
  };
  Vector x = Vector::Zero(n);
  LbfgsOptions o;
  o.max_iter = 300;
  o.history = 8;
  const LbfgsResult r = lbfgs_minimize(f, &x, o);
  const double fstar = -0.5 * b.dot(xstar);
  EXPECT_NEAR(r.value, fstar, 1e-5 * std::max(1.0, std::abs(fstar)));
  EXPECT_LT((x.cast<double>() - xstar).norm() / xstar.norm(), 1e-3)
      << lbfgs_status_name(r.status);
  // The returned value is the objective at the returned x.
  Vector g;
  EXPECT_DOUBLE_EQ(f(x, &g), r.value);
}

TEST(LbfgsTest, RespectsMaxIterAndMaxEvals) {
  int calls = 0;
  auto f = [&](const Vector& x, Vector* g) {
    ++calls;
    return rosenbrock(x, g);
  };
  Vector x(2);
  x << -1.2f, 1.0f;
  LbfgsOptions o;
  o.max_iter = 3;
  LbfgsResult r = lbfgs_minimize(f, &x, o);
  EXPECT_EQ(r.status, LbfgsStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_EQ(r.evaluations, calls);
  EXPECT_LT(r.value, r.initial_value);
  EXPECT_GT(x[0], -1.3f);

  calls = 0;
  x << -1.2f, 1.0f;
  o.max_iter = 100;
  o.max_evals = 7;
  r = lbfgs_minimize(f, &x, o);
  EXPECT_EQ(calls, 7);
  EXPECT_EQ(r.status, LbfgsStatus::kMaxEvaluations);
}

TEST(LbfgsTest, StopsAtOnceAtAStationaryPoint) {
  Vector x = Vector::Ones(3);
  const LbfgsResult r = lbfgs_minimize(rosenbrock, &x, LbfgsOptions());
  EXPECT_EQ(r.status, LbfgsStatus::kGradient);
  EXPECT_EQ(r.evaluations, 1);
  EXPECT_EQ(r.iterations, 0);
}

TEST(LbfgsTest, NonFiniteObjectiveThrowsAndLeavesXUnchanged) {
  Vector x(2);
  x << 0.25f, -0.5f;
  const Vector before = x;
  auto nan_f = [](const Vector& xv, Vector* g) {
    g->setZero(xv.size());
    return std::numeric_limits<double>::quiet_NaN();
  };
  EXPECT_EQ(code_of([&] { lbfgs_minimize(nan_f, &x); }), LFD_E_NUMERIC);
  EXPECT_EQ(x, before);
  auto inf_grad = [](const Vector& xv, Vector* g) {
    *g = Vector::Constant(xv.size(), std::numeric_limits<float>::infinity());
    return 1.0;
  };
  EXPECT_EQ(code_of([&] { lbfgs_minimize(inf_grad, &x); }), LFD_E_NUMERIC);
  EXPECT_EQ(x, before);
  // An objective that throws part-way also leaves x alone.
  int calls = 0;
  auto throws = [&](const Vector& xv, Vector* g) {
    if (++calls == 3) fail(LFD_E_NUMERIC, "blown up");
    return rosenbrock(xv, g);
  };
  EXPECT_EQ(code_of([&] { lbfgs_minimize(throws, &x); }), LFD_E_NUMERIC);
  EXPECT_EQ(x, before);
}

TEST(LbfgsTest, ShrinksPastTrialPointsWhereTheObjectiveBlowsUp) {
  // f = (x - 3)^2 for x < 4, NaN beyond: the first steps overshoot into NaN.
  auto f = [](const Vector& x, Vector* g) {
    g->resize(1);
    if (x[0] >= 4.0f) {
      (*g)[0] = NAN;
      return std::numeric_limits<double>::quiet_NaN();
    }
    (*g)[0] = 2 * (x[0] - 3.0f);
    return static_cast<double>((x[0] - 3.0f) * (x[0] - 3.0f));
  };
  Vector x = Vector::Constant(1, -20.0f);
  LbfgsOptions o;
  o.max_iter = 50;
  const LbfgsResult r = lbfgs_minimize(f, &x, o);
  EXPECT_NEAR(x[0], 3.0f, 1e-3) << lbfgs_status_name(r.status);
}

TEST(LbfgsTest, RejectsBadArguments) {
  Vector x = Vector::Zero(2), empty;
  LbfgsOptions o;
  EXPECT_EQ(code_of([&] { lbfgs_minimize(rosenbrock, &empty); }), LFD_E_INVALID_ARGUMENT);
  o.history = 0;
  EXPECT_EQ(code_of([&] { lbfgs_minimize(rosenbrock, &x, o); }), LFD_E_INVALID_ARGUMENT);
  o = LbfgsOptions();
  o.c1 = 0.95;
  EXPECT_EQ(code_of([&] { lbfgs_minimize(rosenbrock, &x, o); }), LFD_E_INVALID_ARGUMENT);
  auto wrong = [](const Vector&, Vector* g) {
    g->resize(5);
    g->setZero();
    return 0.0;
  };
  EXPECT_EQ(code_of([&] { lbfgs_minimize(wrong, &x); }), LFD_E_DIMENSION);
}

}  // namespace
}  // namespace lfd::nn
