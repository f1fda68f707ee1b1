// The one-constraint dual of soft expert guidance (rl/constrained_step.h)
// against an independent solution of the linearized problem, in every case.
#include "rl/constrained_step.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "core/error.h"
#include "core/rng.h"

namespace lfd::rl {
namespace {

// A random instance: H = M M' + 0.3 I (n x n), g, b, c, delta.
struct Instance {
  Eigen::MatrixXd H;
  Eigen::VectorXd g, b;
  double c = 0, delta = 0;
};

Instance random_instance(Rng& rng, int n, double c_scale) {
  Instance in;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = rng.normal();
  in.H = M * M.transpose() + 0.3 * Eigen::MatrixXd::Identity(n, n);
  in.g.resize(n);
  in.b.resize(n);
  for (int i = 0; i < n; ++i) {
    in.g[i] = rng.normal();
    in.b[i] = rng.normal();
  }
  in.delta = 0.01 + 0.1 * rng.uniform(0, 1);
  in.c = c_scale * rng.normal();
  return in;
}

// The optimum by geometry in whitened coordinates y = L'x (H = L L'):
// maximize g~'y over the ball |y|^2 <= 2 delta cut by b~'y <= c. Returns
// false when the cut misses the ball (infeasible).
bool geometric_optimum(const Instance& in, Eigen::VectorXd* x) {
  const Eigen::LLT<Eigen::MatrixXd> llt(in.H);
  const Eigen::MatrixXd L = llt.matrixL();
  const Eigen::VectorXd gt = L.triangularView<Eigen::Lower>().solve(in.g);
  const Eigen::VectorXd bt = L.triangularView<Eigen::Lower>().solve(in.b);
  const double R = std::sqrt(2 * in.delta);
  Eigen::VectorXd y = R * gt.normalized();
  if (bt.dot(y) > in.c) {
    const double dist = in.c / bt.norm();
    if (std::fabs(dist) > R) {
      if (in.c < 0) return false;
    } else {
      const Eigen::VectorXd bn = bt.normalized();
      Eigen::VectorXd u = gt - gt.dot(bn) * bn;
      u.normalize();
      y = dist * bn + std::sqrt(R * R - dist * dist) * u;
    }
  }
  *x = L.transpose().triangularView<Eigen::Upper>().solve(y);
  return true;
}

TEST(ConstrainedStep, DualSolutionEqualsTheGeometricOptimumInEveryCase) {
  Rng rng(11);
  int counts[3] = {0, 0, 0};
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 2 + trial % 4;
    // Tolerance room from far inside to far outside the trust region.
    const Instance in = random_instance(rng, n, trial % 3 == 0 ? 2.0 : 0.3);
    const Eigen::MatrixXd Hinv = in.H.inverse();
    const double q = in.g.dot(Hinv * in.g), r = in.g.dot(Hinv * in.b), s = in.b.dot(Hinv * in.b);
    const DualSolution d = solve_constrained_dual(q, r, s, in.c, in.delta);
    ++counts[static_cast<int>(d.which)];
    Eigen::VectorXd x_geo;
    const bool feasible = geometric_optimum(in, &x_geo);
    ASSERT_EQ(feasible, d.which != ConstraintCase::kInfeasible) << trial;
    if (!feasible) continue;
    double a = 0, beta = 0;
    constrained_step_coefficients(d, &a, &beta);
    const Eigen::VectorXd x = a * (Hinv * in.g) + beta * (Hinv * in.b);
    const double scale = std::sqrt(2 * in.delta / in.H.diagonal().minCoeff()) + 1;
    EXPECT_LT((x - x_geo).norm(), 1e-6 * scale) << trial << " case "
                                                 << constraint_case_name(d.which);
    // Strong duality: the dual's value is the primal optimum.
    EXPECT_NEAR(d.dual_value, in.g.dot(x_geo), 1e-7 * (1 + std::fabs(in.g.dot(x_geo)))) << trial;
    // Feasible: in the trust region and under the linearized constraint.
    EXPECT_LE(0.5 * x.dot(in.H * x), in.delta * (1 + 1e-9)) << trial;
    EXPECT_LE(in.b.dot(x), in.c + 1e-9) << trial;
    // No random feasible point does better (a brute-force check of optimality).
    if (trial % 50 == 0) {
      const Eigen::LLT<Eigen::MatrixXd> llt(in.H);
      const Eigen::MatrixXd L = llt.matrixL();
      for (int k = 0; k < 2000; ++k) {
        Eigen::VectorXd y(n);
        for (int i = 0; i < n; ++i) y[i] = rng.normal();
        y *= std::sqrt(2 * in.delta) * std::pow(rng.uniform(0, 1), 1.0 / n) / y.norm();
        const Eigen::VectorXd z = L.transpose().triangularView<Eigen::Upper>().solve(y);
        if (in.b.dot(z) <= in.c) {
          EXPECT_LE(in.g.dot(z), in.g.dot(x) + 1e-9);
        }
      }
    }
  }
  // Every case was exercised.
  EXPECT_GT(counts[0], 100);
  EXPECT_GT(counts[1], 100);
  EXPECT_GT(counts[2], 100);
}

TEST(ConstrainedStep, EdgeCasesAndBadInput) {
  // b = 0: the constraint does not move with x.
  EXPECT_EQ(solve_constrained_dual(1, 0, 0, 0.5, 0.01).which, ConstraintCase::kInactive);
  EXPECT_EQ(solve_constrained_dual(1, 0, 0, -0.5, 0.01).which, ConstraintCase::kInfeasible);
  EXPECT_THROW(solve_constrained_dual(-1, 0, 1, 0, 0.01), Error);
  EXPECT_THROW(solve_constrained_dual(1, 0, 1, 0, 0), Error);
  EXPECT_THROW(solve_constrained_dual(1, NAN, 1, 0, 0.01), Error);
}

// Through the line search: every accepted step keeps the KL bound and the
// linearized constraint (exact here: a quadratic KL and a linear D).
TEST(ConstrainedStep, AcceptedStepsKeepTheTrustRegionAndTheConstraint) {
  Rng rng(5);
  int accepted = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Instance in = random_instance(rng, 4, 0.3);
    TrustRegionProblem p;
    p.theta0 = nn::Vector::Zero(4);
    p.g = in.g.cast<float>();
    const Eigen::MatrixXf H = in.H.cast<float>();
    const nn::Vector b = in.b.cast<float>();
    p.hvp = [&](const nn::Vector& v) -> nn::Vector { return H * v; };
    nn::Vector theta = p.theta0;
    p.set_params = [&](const nn::Vector& t) { theta = t; };
    p.evaluate = [&] {
      TrialResult t;
      t.surrogate = static_cast<double>(p.g.dot(theta));
      t.kl = 0.5 * static_cast<double>(theta.dot(H * theta));
      return t;
    };
    TrpoStepOptions o;
    o.max_kl = in.delta;
    o.damping = 0;
    DualSolution sol;
    TrpoStepHooks hooks;
    hooks.direction = constrained_direction(b, in.c, &sol);
    hooks.feasible = [&] { return static_cast<double>(b.dot(theta)) <= in.c + 1e-6; };
    const TrpoStepStats st = trust_region_step(p, o, hooks);
    if (sol.which == ConstraintCase::kInfeasible) {
      EXPECT_FALSE(st.accepted && st.improvement > 0);
      continue;
    }
    if (!st.accepted) continue;
    ++accepted;
    EXPECT_LE(0.5 * static_cast<double>(theta.dot(H * theta)), in.delta * (1 + 1e-4));
    EXPECT_LE(static_cast<double>(b.dot(theta)), in.c + 1e-5);
  }
  EXPECT_GT(accepted, 50);
}

}  // namespace
}  // namespace lfd::rl
