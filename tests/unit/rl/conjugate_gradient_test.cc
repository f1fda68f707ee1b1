#include "rl/conjugate_gradient.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <Eigen/QR>
#include <cmath>

#include "core/error.h"
#include "core/rng.h"

namespace lfd::rl {
namespace {

// Q diag(eigs) Q^T with a random orthogonal Q.
Eigen::MatrixXd spd(const Eigen::VectorXd& eigs, Rng& rng) {
  const Eigen::Index n = eigs.size();
  Eigen::MatrixXd g(n, n);
  for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = rng.normal();
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(g).householderQ();
  return q * eigs.asDiagonal() * q.transpose();
}

// Eigenvalues spread log-uniformly over [1, cond].
Eigen::VectorXd log_spaced(Eigen::Index n, double cond) {
  Eigen::VectorXd e(n);
  for (Eigen::Index i = 0; i < n; ++i)
    e(i) = std::pow(cond, n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1));
  return e;
}

Eigen::VectorXd random_vector(Eigen::Index n, Rng& rng) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = rng.normal();
  return v;
}

using lfd::testing::code_of;

TEST(ConjugateGradient, SolvesRandomSpdSystemsOfSeveralSizesAndConditions) {
  Rng rng(11);
  for (Eigen::Index n : {3, 10, 40}) {
    for (double cond : {1.0, 10.0, 1e3, 1e5}) {
      const Eigen::MatrixXd a = spd(log_spaced(n, cond), rng);
      const Eigen::VectorXd b = random_vector(n, rng);
      CgOptions opt;
      opt.max_iterations = static_cast<int>(4 * n);  // round-off may need more than n
      opt.tolerance = 1e-10;
      CgStats st;
      const Eigen::VectorXd x = conjugate_gradient(
          [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return a * v; }, b, opt, &st);
      SCOPED_TRACE(::testing::Message() << "n=" << n << " cond=" << cond);
      EXPECT_EQ(st.status, CgStatus::kConverged);
      EXPECT_LE(st.relative_residual, 1e-10);
      EXPECT_GE(st.iterations, 1);
      EXPECT_LE(st.iterations, opt.max_iterations);
      // The TRUE residual, not just the recursive one.
      EXPECT_LE((a * x - b).norm() / b.norm(), 1e-8);
      const Eigen::VectorXd exact = a.ldlt().solve(b);
      EXPECT_LE((x - exact).norm() / exact.norm(), 1e-8 * cond);
      if (cond == 1.0) {
        EXPECT_EQ(st.iterations, 1);  // A = I: one step
      }
    }
  }
}

TEST(ConjugateGradient, ConvergesInAsManyStepsAsDistinctEigenvalues) {
  Rng rng(5);
  Eigen::VectorXd e(30);
  for (Eigen::Index i = 0; i < e.size(); ++i) e(i) = 1.0 + 4.0 * static_cast<double>(i % 3);
  const Eigen::MatrixXd a = spd(e, rng);
  const Eigen::VectorXd b = random_vector(30, rng);
  CgStats st;
  CgOptions opt;
  opt.max_iterations = 30;
  opt.tolerance = 1e-9;
  const Eigen::VectorXd x = conjugate_gradient(
      [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return a * v; }, b, opt, &st);
  EXPECT_EQ(st.status, CgStatus::kConverged);
  EXPECT_EQ(st.iterations, 3);
  EXPECT_LE((a * x - b).norm() / b.norm(), 1e-8);
}

TEST(ConjugateGradient, FloatOverloadSolvesToFloatPrecision) {
  Rng rng(7);
  const Eigen::MatrixXd a = spd(log_spaced(25, 20.0), rng);
  const Eigen::MatrixXf af = a.cast<float>();
  const Eigen::VectorXf b = random_vector(25, rng).cast<float>();
  CgOptions opt;
  opt.max_iterations = 100;
  opt.tolerance = 1e-5;
  CgStats st;
  const Eigen::VectorXf x = conjugate_gradient(
      [&](const Eigen::VectorXf& v) -> Eigen::VectorXf { return af * v; }, b, opt, &st);
  EXPECT_EQ(st.status, CgStatus::kConverged);
  EXPECT_LE((af * x - b).norm() / b.norm(), 1e-4f);
}

TEST(ConjugateGradient, StopsAtMaxIterationsDefaultTwenty) {
  Rng rng(3);
  const Eigen::MatrixXd a = spd(log_spaced(60, 1e4), rng);
  const Eigen::VectorXd b = random_vector(60, rng);
  int calls = 0;
  CgStats st;
  const Eigen::VectorXd x = conjugate_gradient(
      [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
        ++calls;
        return a * v;
      },
      b, CgOptions(), &st);
  EXPECT_EQ(CgOptions().max_iterations, 20);
  EXPECT_EQ(st.status, CgStatus::kMaxIterations);
  EXPECT_EQ(st.iterations, 20);
  EXPECT_EQ(calls, 20);
  EXPECT_GT(st.relative_residual, 1e-10);
  // The recursive residual tracks the true one, and CG made progress.
  EXPECT_NEAR(st.residual_norm, (a * x - b).norm(), 1e-6 * b.norm());
  // CG decreases the A-norm of the error monotonically (not the residual).
  const Eigen::VectorXd exact = a.ldlt().solve(b);
  const auto a_norm = [&](const Eigen::VectorXd& e) { return std::sqrt(e.dot(a * e)); };
  CgOptions ten;
  ten.max_iterations = 10;
  const Eigen::VectorXd x10 = conjugate_gradient(
      [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return a * v; }, b, ten);
  EXPECT_LT(a_norm(x - exact), a_norm(x10 - exact));
  EXPECT_LT(a_norm(x10 - exact), a_norm(exact));
}

TEST(ConjugateGradient, ZeroRightHandSideGivesZeroWithoutProducts) {
  int calls = 0;
  CgStats st;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(4);
  const Eigen::VectorXd x = conjugate_gradient(
      [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
        ++calls;
        return v;
      },
      zero, CgOptions(), &st);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(st.iterations, 0);
  EXPECT_EQ(st.status, CgStatus::kConverged);
  EXPECT_EQ(x, Eigen::VectorXd::Zero(4));
}

TEST(ConjugateGradient, ReportsIndefiniteOperator) {
  const Eigen::Vector2d d(1.0, -3.0);
  CgStats st;
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(2);
  conjugate_gradient([&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return d.cwiseProduct(v); },
                     b, CgOptions(), &st);
  EXPECT_EQ(st.status, CgStatus::kNotPositiveDefinite);
  EXPECT_EQ(st.iterations, 1);
}

TEST(ConjugateGradient, RejectsBadArgumentsAndProducts) {
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(3);
  auto ident = [](const Eigen::VectorXd& v) -> Eigen::VectorXd { return v; };
  CgOptions bad;
  bad.max_iterations = 0;
  EXPECT_EQ(code_of([&] { conjugate_gradient(ident, b, bad); }), LFD_E_INVALID_ARGUMENT);
  bad = CgOptions();
  bad.tolerance = -1.0;
  EXPECT_EQ(code_of([&] { conjugate_gradient(ident, b, bad); }), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(code_of([&] {
              conjugate_gradient(
                  [](const Eigen::VectorXd&) -> Eigen::VectorXd { return Eigen::VectorXd(2); }, b);
            }),
            LFD_E_DIMENSION);
  EXPECT_EQ(code_of([&] {
              conjugate_gradient(
                  [](const Eigen::VectorXd& v) -> Eigen::VectorXd { return v * NAN; }, b);
            }),
            LFD_E_NUMERIC);
  Eigen::VectorXd nan_b = b;
  nan_b(1) = NAN;
  EXPECT_EQ(code_of([&] { conjugate_gradient(ident, nan_b); }), LFD_E_NUMERIC);
}

}  // namespace
}  // namespace lfd::rl
