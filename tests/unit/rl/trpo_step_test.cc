// Tests of the trust-region step (sdk/rl/trpo_step.h) on hand-made quadratic
// problems, where the natural direction and the KL are known exactly, and on
// a small categorical policy.
#include "rl/trpo_step.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/rng.h"

namespace lfd::rl {
namespace {

using nn::Vector;

using lfd::testing::code_of;

// theta in R^n; KL(theta) = kl_scale * 1/2 d'Fd and
// L(theta) = g'd - 1/2 d'Qd with d = theta - theta0.
struct Quadratic {
  int n = 6;
  Eigen::MatrixXd F, Q;
  Vector theta0, g, theta;
  double kl_scale = 1.0;
  float damping = 1e-3f;
  int evaluations = 0;

  explicit Quadratic(uint64_t seed, double curvature = 0.0) {
    Rng rng(seed);
    Eigen::MatrixXd m(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) m(i, j) = rng.normal();
    F = m * m.transpose() / n + 0.2 * Eigen::MatrixXd::Identity(n, n);
    Q = curvature * F;
    theta0.resize(n);
    g.resize(n);
    for (int i = 0; i < n; ++i) {
      theta0[i] = static_cast<float>(rng.normal());
      g[i] = static_cast<float>(rng.normal());
    }
    theta = theta0;
  }
  Eigen::VectorXd d() const { return (theta - theta0).cast<double>(); }
  double kl() const { return kl_scale * 0.5 * d().dot(F * d()); }
  double surrogate() const { return g.cast<double>().dot(d()) - 0.5 * d().dot(Q * d()); }

  TrustRegionProblem problem() {
    TrustRegionProblem p;
    p.theta0 = theta0;
    p.g = g;
    p.surrogate0 = 0.0;
    p.hvp = [this](const Vector& v) -> Vector {
      return (F * v.cast<double>()).cast<float>() + damping * v;
    };
    p.set_params = [this](const Vector& t) { theta = t; };
    p.evaluate = [this]() {
      ++evaluations;
      return TrialResult{surrogate(), kl(), true};
    };
    return p;
  }
  Eigen::MatrixXd h() const { return F + double(damping) * Eigen::MatrixXd::Identity(n, n); }
};

TEST(TrpoStep, LinearSurrogateTakesTheNaturalStepToTheKlBoundary) {
  Quadratic q(1);
  TrpoStepOptions o;
  const TrpoStepStats st = trust_region_step(q.problem(), o);
  ASSERT_TRUE(st.accepted);
  EXPECT_EQ(st.step_fraction, 1.0);
  EXPECT_EQ(st.trials, 1);
  // Direction: H^-1 g (exact CG in n = 6 < 20 iterations), scaled so that
  // 1/2 d'Hd = max_kl; the measured KL (F, without damping) is just below.
  const Eigen::VectorXd x = q.h().ldlt().solve(q.g.cast<double>());
  const Eigen::VectorXd want = std::sqrt(2 * o.max_kl / x.dot(q.h() * x)) * x;
  EXPECT_LT((q.d() - want).norm() / want.norm(), 1e-4);
  // 1/2 d'Fd = max_kl - 1/2 damping ||d||^2.
  EXPECT_NEAR(q.kl(), o.max_kl - 0.5 * q.damping * want.squaredNorm(), 1e-4 * o.max_kl);
  EXPECT_LE(q.kl(), o.max_kl);
  EXPECT_GT(q.kl(), 0.99 * o.max_kl);
  EXPECT_NEAR(st.kl, q.kl(), 1e-12);
  EXPECT_NEAR(st.expected_improvement, std::sqrt(2 * o.max_kl * x.dot(q.g.cast<double>())),
              1e-4 * st.expected_improvement);
  EXPECT_NEAR(st.improvement, st.expected_improvement, 1e-4 * st.expected_improvement);
  EXPECT_LE(st.cg_iterations, 20);
  EXPECT_LT(st.cg_relative_residual, 1e-5);
}

TEST(TrpoStep, BacktracksWhenTheTrueKlExceedsTheModel) {
  Quadratic q(2);
  q.kl_scale = 3.0;  // the full step has KL 3 delta, half of it 0.75 delta
  const TrpoStepStats st = trust_region_step(q.problem(), TrpoStepOptions());
  ASSERT_TRUE(st.accepted);
  EXPECT_EQ(st.step_fraction, 0.5);
  EXPECT_EQ(st.trials, 2);
  EXPECT_LE(q.kl(), 0.01);
  EXPECT_NEAR(q.kl(), 0.75 * 0.01, 0.01 * 0.75 * 0.01);
}

TEST(TrpoStep, BacktracksPastOvershootOfACurvedSurrogate) {
  // With curvature Q = c F the surrogate along the step is
  // f E - c f^2 * delta (E = expected gain); large c makes f = 1 lose.
  Quadratic q(3, 400.0);
  const TrpoStepStats st = trust_region_step(q.problem(), TrpoStepOptions());
  ASSERT_TRUE(st.accepted);
  EXPECT_LT(st.step_fraction, 1.0);
  EXPECT_GT(st.improvement, 0.0);
  EXPECT_GE(st.improvement, 0.1 * st.step_fraction * st.expected_improvement);
  EXPECT_NEAR(q.surrogate(), st.surrogate_after, 1e-9);
}

TEST(TrpoStep, RestoresTheParametersExactlyWhenNoTrialPasses) {
  Quadratic q(4);
  q.kl_scale = 1e6;  // every fraction down to 0.5^9 violates the bound
  const TrpoStepStats st = trust_region_step(q.problem(), TrpoStepOptions());
  EXPECT_FALSE(st.accepted);
  EXPECT_EQ(st.trials, 10);
  EXPECT_EQ(st.step_fraction, 0.0);
  EXPECT_EQ(q.theta, q.theta0);
  EXPECT_EQ(st.surrogate_after, 0.0);
}

TEST(TrpoStep, ZeroGradientTakesNoStep) {
  Quadratic q(5);
  q.g.setZero();
  const TrpoStepStats st = trust_region_step(q.problem(), TrpoStepOptions());
  EXPECT_FALSE(st.accepted);
  EXPECT_EQ(st.trials, 0);
  EXPECT_EQ(q.evaluations, 0);
  EXPECT_EQ(q.theta, q.theta0);
}

TEST(TrpoStep, FeasibilityHookRejectsTrials) {
  Quadratic q(6);
  TrpoStepHooks hooks;
  // E.g. a demonstration constraint that allows at most a quarter of the step.
  hooks.feasible = [&]() { return q.kl() <= 0.01 / 16 + 1e-12; };
  const TrpoStepStats st = trust_region_step(q.problem(), TrpoStepOptions(), hooks);
  ASSERT_TRUE(st.accepted);
  EXPECT_EQ(st.step_fraction, 0.25);
  EXPECT_EQ(st.trials, 3);
}

TEST(TrpoStep, DirectionRuleCanAddALinearConstraint) {
  // The extension point soft expert guidance uses: a rule that keeps the
  // step on b'Delta = 0 (the natural gradient projected in the H metric):
  // Delta ~ H^-1 g - (b'H^-1 g / b'H^-1 b) H^-1 b, scaled to the boundary.
  Quadratic q(7);
  Vector b(q.n);
  Rng rng(99);
  for (int i = 0; i < q.n; ++i) b[i] = static_cast<float>(rng.normal());
  TrpoStepHooks hooks;
  int rule_calls = 0;
  hooks.direction = [&](const StepContext& c) {
    ++rule_calls;
    const Vector hb = c.solve(b);
    // The solver is H^-1 with the same H as the products.
    EXPECT_LT((c.hvp(hb) - b).norm() / b.norm(), 1e-4);
    Vector dir = c.hinv_g - (b.dot(c.hinv_g) / b.dot(hb)) * hb;
    const double shs = dir.dot(c.hvp(dir));
    StepDirection d;
    d.full_step = static_cast<float>(std::sqrt(2 * c.max_kl / shs)) * dir;
    d.expected_improvement = c.g.dot(d.full_step);
    return d;
  };
  const TrpoStepStats st = trust_region_step(q.problem(), TrpoStepOptions(), hooks);
  EXPECT_EQ(rule_calls, 1);
  ASSERT_TRUE(st.accepted);
  const Eigen::VectorXd bd = b.cast<double>();
  EXPECT_LT(std::abs(bd.dot(q.d())), 1e-5 * bd.norm() * q.d().norm());
  EXPECT_LE(q.kl(), 0.01);
  EXPECT_GT(st.improvement, 0.0);
}

TEST(TrpoStep, RequireImprovementFromTheRuleIsHonoured) {
  // A rule stepping slightly against g (e.g. a constraint-recovery move) and
  // allowing a loss of up to its (pessimistic) expected change of -1: the step
  // passes the ratio test but not require_improvement.
  for (bool require : {true, false}) {
    Quadratic q(8);
    TrpoStepHooks hooks;
    hooks.direction = [&](const StepContext& c) {
      Vector v = Vector::Ones(c.g.size());
      v -= (c.g.dot(v) / c.g.dot(c.g) + 0.1f) * c.g;
      StepDirection d;
      d.full_step = static_cast<float>(std::sqrt(2 * c.max_kl / v.dot(c.hvp(v)))) * v;
      EXPECT_LT(c.g.dot(d.full_step), 0.0f);
      d.expected_improvement = -1.0;
      d.require_improvement = require;
      return d;
    };
    const TrpoStepStats st = trust_region_step(q.problem(), TrpoStepOptions(), hooks);
    EXPECT_EQ(st.accepted, !require);
    EXPECT_EQ(q.theta == q.theta0, require);
  }
}

TEST(TrpoStep, RejectsBadInput) {
  Quadratic q(9);
  TrpoStepOptions o;
  o.max_kl = 0;
  EXPECT_EQ(code_of([&] { trust_region_step(q.problem(), o); }), LFD_E_INVALID_ARGUMENT);
  o = TrpoStepOptions();
  o.line_search_steps = 0;
  EXPECT_EQ(code_of([&] { trust_region_step(q.problem(), o); }), LFD_E_INVALID_ARGUMENT);
  TrustRegionProblem p = q.problem();
  p.g.resize(3);
  EXPECT_EQ(code_of([&] { trust_region_step(p, TrpoStepOptions()); }), LFD_E_DIMENSION);
  p = q.problem();
  p.g[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(code_of([&] { trust_region_step(p, TrpoStepOptions()); }), LFD_E_NUMERIC);
  TrpoStepHooks bad;
  bad.direction = [](const StepContext&) { return StepDirection{Vector::Zero(2), 1.0, true}; };
  EXPECT_EQ(code_of([&] { trust_region_step(q.problem(), TrpoStepOptions(), bad); }),
            LFD_E_DIMENSION);
  EXPECT_EQ(q.theta, q.theta0);
}

TEST(TrpoStep, CategoricalPolicyStepStaysInsideTheTrustRegion) {
  Rng rng(31);
  nn::MlpSpec s;
  s.input_dim = 2;
  s.hidden = {8};
  s.output_dim = 3;
  nn::Mlp net(s, rng);
  PolicyRef p;
  p.net = &net;
  p.head.categorical = true;
  SurrogateBatch b;
  const Eigen::Index n = 48;
  b.obs.resize(2, n);
  b.advantages.resize(n);
  b.discrete_actions.resize(n);
  for (Eigen::Index i = 0; i < b.obs.size(); ++i) b.obs.data()[i] = float(rng.normal());
  for (Eigen::Index i = 0; i < n; ++i) {
    b.discrete_actions[i] = static_cast<int32_t>(rng.uniform_int(3));
    b.advantages[i] = b.discrete_actions[i] == (b.obs(0, i) > 0 ? 2 : 0) ? 1.0f : -0.5f;
  }
  b.old_log_prob = policy_log_prob(p, b);
  const Vector theta0 = policy_get_params(p);
  const PolicyDist old = policy_distribution(p, b.obs);
  const double l0 = policy_surrogate(p, b, nullptr);
  TrpoStepOptions o;
  o.max_kl = 0.02;
  const TrpoStepStats st = trpo_step(p, b, o);
  ASSERT_TRUE(st.accepted);
  EXPECT_NE(policy_get_params(p), theta0);
  const double kl = policy_mean_kl(p, b.obs, old, nullptr);
  EXPECT_LE(kl, o.max_kl);
  EXPECT_DOUBLE_EQ(kl, st.kl);
  EXPECT_GT(kl, 0.1 * o.max_kl);  // the step is not trivially small
  EXPECT_GT(policy_surrogate(p, b, nullptr), l0);
  EXPECT_NEAR(st.surrogate_before, l0, 1e-12);
}

}  // namespace
}  // namespace lfd::rl
