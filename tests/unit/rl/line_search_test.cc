#include "rl/line_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "rl/conjugate_gradient.h"
#include "rl/fisher.h"

namespace lfd::rl {
namespace {

using nn::Vector;

// A scripted problem on theta in R^n: the caller-side state the line search
// drives through set_params / evaluate.
struct Problem {
  Vector theta;
  std::vector<Vector> installed;  // every set_params call, in order
  std::function<TrialResult(const Vector&)> model;
  std::function<void(const Vector&)> setter() {
    return [this](const Vector& t) {
      theta = t;
      installed.push_back(t);
    };
  }
  std::function<TrialResult()> evaluator() {
    return [this] { return model(theta); };
  }
};

Vector vec(std::initializer_list<float> v) {
  Vector r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (float x : v) r(i++) = x;
  return r;
}

TEST(LineSearch, AcceptsTheFullStepWhenItIsGood) {
  Problem pb;
  // L = 2 t - t^2 near 0, kl = t^2 / 100.
  pb.model = [](const Vector& t) {
    const double x = t(0);
    return TrialResult{2 * x - x * x, x * x / 100, true};
  };
  const Vector theta0 = vec({0.0f});
  const LineSearchResult r =
      backtracking_line_search(theta0, vec({0.5f}), 0.0, 1.0, pb.setter(), pb.evaluator());
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.trials, 1);
  EXPECT_EQ(r.step_fraction, 1.0);
  EXPECT_NEAR(r.improvement, 0.75, 1e-6);
  EXPECT_NEAR(r.expected_improvement, 1.0, 1e-12);
  EXPECT_NEAR(r.kl, 0.0025, 1e-8);
  EXPECT_EQ(pb.theta, vec({0.5f}));
}

TEST(LineSearch, BacktracksUntilTheKlBoundHolds) {
  Problem pb;
  // Linear surrogate (always improves); kl = t^2: 1, 0.25, 0.0625, 0.015625, 0.0039...
  pb.model = [](const Vector& t) {
    const double x = t(0);
    return TrialResult{x, x * x, true};
  };
  LineSearchOptions o;
  o.max_kl = 0.01;
  const LineSearchResult r =
      backtracking_line_search(vec({0.0f}), vec({1.0f}), 0.0, 1.0, pb.setter(), pb.evaluator(), o);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.trials, 5);
  EXPECT_EQ(r.step_fraction, 0.0625);
  EXPECT_LE(r.kl, o.max_kl);
  EXPECT_EQ(pb.theta, vec({0.0625f}));
  ASSERT_EQ(pb.installed.size(), 5u);
  EXPECT_EQ(pb.installed[1], vec({0.5f}));
}

TEST(LineSearch, BacktracksPastOvershootAndSmallImprovementRatios) {
  Problem pb;
  // L = -(t - 1)^2, L(0) = -1, slope 2 at 0; full step 4:
  // f = 1: t = 4, L = -9 (worse); f = 0.5: t = 2, L = -1 (no gain);
  // f = 0.25: t = 1, L = 0, gain 1 vs expected 0.25 * 8 = 2: ratio 0.5.
  pb.model = [](const Vector& t) {
    const double x = t(0);
    return TrialResult{-(x - 1) * (x - 1), 0.0, true};
  };
  LineSearchResult r =
      backtracking_line_search(vec({0.0f}), vec({4.0f}), -1.0, 8.0, pb.setter(), pb.evaluator());
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.step_fraction, 0.25);
  EXPECT_EQ(r.trials, 3);
  EXPECT_NEAR(r.improvement, 1.0, 1e-6);
  EXPECT_NEAR(r.expected_improvement, 2.0, 1e-12);
  // Demanding a ratio above 0.5 rejects f = 0.25 and takes f = 0.125
  // (t = 0.5, gain 0.75 vs expected 1: ratio 0.75).
  LineSearchOptions o;
  o.accept_ratio = 0.6;
  r = backtracking_line_search(vec({0.0f}), vec({4.0f}), -1.0, 8.0, pb.setter(), pb.evaluator(), o);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.step_fraction, 0.125);
}

TEST(LineSearch, RejectsInfeasibleAndNonFiniteTrials) {
  Problem pb;
  // NaN surrogate for t > 0.6, infeasible for t > 0.3.
  pb.model = [](const Vector& t) {
    const double x = t(0);
    return TrialResult{x > 0.6 ? NAN : x, 0.0, x <= 0.3};
  };
  const LineSearchResult r =
      backtracking_line_search(vec({0.0f}), vec({1.0f}), 0.0, 1.0, pb.setter(), pb.evaluator());
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.step_fraction, 0.25);
  EXPECT_EQ(r.trials, 3);
}

TEST(LineSearch, RestoresParametersExactlyWhenNoTrialPasses) {
  Problem pb;
  // A descent direction: every trial makes L worse.
  pb.model = [](const Vector& t) { return TrialResult{-t.sum(), 0.0, true}; };
  const Vector theta0 = vec({0.1f, -0.3f, 0.7f});
  LineSearchOptions o;
  o.max_backtracks = 6;
  const LineSearchResult r = backtracking_line_search(theta0, vec({1.0f, 2.0f, 3.0f}), -0.5, 0.3,
                                                      pb.setter(), pb.evaluator(), o);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.trials, 6);
  EXPECT_EQ(r.step_fraction, 0.0);
  EXPECT_EQ(r.improvement, 0.0);
  EXPECT_EQ(r.surrogate, -0.5);
  ASSERT_EQ(pb.installed.size(), 7u);  // 6 trials, then theta0 again
  EXPECT_EQ(pb.installed.back(), theta0);
  EXPECT_EQ(pb.theta, theta0);

  // Improving but always over the KL bound: also rejected and restored.
  pb.installed.clear();
  pb.model = [](const Vector& t) { return TrialResult{t.sum(), 1.0, true}; };
  const LineSearchResult r2 = backtracking_line_search(theta0, vec({1.0f, 2.0f, 3.0f}), 0.5, 6.0,
                                                       pb.setter(), pb.evaluator());
  EXPECT_FALSE(r2.accepted);
  EXPECT_EQ(r2.trials, 10);
  EXPECT_EQ(pb.theta, theta0);
}

TEST(LineSearch, RequireImprovementCanBeTurnedOff) {
  Problem pb;
  // The step (e.g. a constraint-recovery direction) costs surrogate: 0.1 * expected.
  pb.model = [](const Vector& t) { return TrialResult{-0.05 * t(0), 0.0, true}; };
  LineSearchOptions o;
  EXPECT_FALSE(
      backtracking_line_search(vec({0.0f}), vec({1.0f}), 0.0, -1.0, pb.setter(), pb.evaluator(), o)
          .accepted);
  o.require_improvement = false;
  const LineSearchResult r =
      backtracking_line_search(vec({0.0f}), vec({1.0f}), 0.0, -1.0, pb.setter(), pb.evaluator(), o);
  EXPECT_TRUE(r.accepted);  // -0.05 >= 0.1 * -1
  EXPECT_EQ(r.step_fraction, 1.0);
}

TEST(LineSearch, RejectsBadArguments) {
  Problem pb;
  pb.model = [](const Vector&) { return TrialResult{}; };
  auto code_of = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.code();
    }
    return LFD_OK;
  };
  auto run = [&](const Vector& t0, const Vector& s, double l0, double e,
                 const LineSearchOptions& o) {
    return code_of([&] { backtracking_line_search(t0, s, l0, e, pb.setter(), pb.evaluator(), o); });
  };
  const Vector one = vec({1.0f});
  LineSearchOptions o;
  EXPECT_EQ(run(one, vec({1.0f, 2.0f}), 0, 1, o), LFD_E_DIMENSION);
  EXPECT_EQ(run(vec({NAN}), one, 0, 1, o), LFD_E_NUMERIC);
  EXPECT_EQ(run(one, one, NAN, 1, o), LFD_E_NUMERIC);
  o.max_backtracks = 0;
  EXPECT_EQ(run(one, one, 0, 1, o), LFD_E_INVALID_ARGUMENT);
  o = LineSearchOptions();
  o.backtrack_ratio = 1.0;
  EXPECT_EQ(run(one, one, 0, 1, o), LFD_E_INVALID_ARGUMENT);
  o = LineSearchOptions();
  o.max_kl = 0.0;
  EXPECT_EQ(run(one, one, 0, 1, o), LFD_E_INVALID_ARGUMENT);
  EXPECT_TRUE(pb.installed.empty());  // nothing touched on a bad call
  EXPECT_EQ(code_of([] { trust_region_scale(0.0, 0.01); }), LFD_E_NUMERIC);
  EXPECT_EQ(code_of([] { trust_region_scale(1.0, -1.0); }), LFD_E_INVALID_ARGUMENT);
}

TEST(LineSearch, TrustRegionScalePutsTheStepOnTheKlBoundary) {
  const double shs = 3.7, delta = 0.02;
  const double beta = trust_region_scale(shs, delta);
  EXPECT_NEAR(0.5 * beta * beta * shs, delta, 1e-12);
}

// The whole TRPO update on a small Gaussian policy: g by backprop, F^-1 g by
// CG over analytic Fisher products, scaling to the KL boundary, line search.
TEST(LineSearch, TrpoStepOnAPolicyImprovesTheSurrogateWithinTheKlBound) {
  Rng rng(2024);
  nn::MlpSpec s;
  s.input_dim = 3;
  s.hidden = {16, 16};
  s.output_dim = 2;
  s.output_init_scale = 0.1f;
  nn::Mlp net(s, rng);
  Vector log_std = Vector::Constant(2, -0.5f);
  PolicyRef p;
  p.net = &net;
  p.log_std = &log_std;
  p.head.gaussian.act_dim = 2;
  SurrogateBatch b;
  const Eigen::Index n = 64;
  b.obs.resize(3, n);
  b.actions.resize(2, n);
  b.advantages.resize(n);
  for (Eigen::Index i = 0; i < b.obs.size(); ++i) b.obs.data()[i] = float(rng.normal());
  for (Eigen::Index i = 0; i < b.actions.size(); ++i) b.actions.data()[i] = float(rng.normal());
  // Advantage rewards actions aligned with the first observation feature.
  for (Eigen::Index i = 0; i < n; ++i) b.advantages(i) = b.actions(0, i) * b.obs(0, i);
  b.old_log_prob = policy_log_prob(p, b);

  const Vector theta0 = policy_get_params(p);
  Vector g;
  const double l0 = policy_surrogate(p, b, &g);
  FisherVectorProduct fvp(p, b.obs, 1e-2f);
  CgStats st;
  const Vector x = conjugate_gradient([&](const Vector& v) -> Vector { return fvp.apply(v); }, g,
                                      CgOptions(), &st);
  EXPECT_GE(st.iterations, 1);
  EXPECT_LT(st.relative_residual, 0.1);
  const double max_kl = 0.01;
  const double beta = trust_region_scale(static_cast<double>(x.dot(fvp.apply(x))), max_kl);
  const Vector full = static_cast<float>(beta) * x;
  const double expected = static_cast<double>(g.dot(full));
  EXPECT_GT(expected, 0.0);
  // The quadratic model predicts KL ~ max_kl for the full step.
  policy_set_params(p, theta0 + full);
  const double kl_full = policy_mean_kl(p, b.obs, fvp.old_distribution(), nullptr);
  EXPECT_NEAR(kl_full, max_kl, 0.5 * max_kl);
  policy_set_params(p, theta0);

  LineSearchOptions o;
  o.max_kl = 1.5 * max_kl;  // as TRPO implementations allow a margin over the model
  const LineSearchResult r = backtracking_line_search(
      theta0, full, l0, expected, [&](const Vector& t) { policy_set_params(p, t); },
      [&] {
        return TrialResult{policy_surrogate(p, b, nullptr),
                           policy_mean_kl(p, b.obs, fvp.old_distribution(), nullptr), true};
      },
      o);
  ASSERT_TRUE(r.accepted);
  EXPECT_GT(r.improvement, 0.0);
  EXPECT_LE(r.kl, o.max_kl);
  EXPECT_EQ(policy_get_params(p), theta0 + static_cast<float>(r.step_fraction) * full);
  EXPECT_GT(policy_surrogate(p, b, nullptr), l0);
}

}  // namespace
}  // namespace lfd::rl
