#include "rl/fisher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "nn/activation.h"
#include "nn/categorical.h"

namespace lfd::rl {
namespace {

using nn::Matrix;
using nn::RowVector;
using nn::Vector;

enum class HeadKind { kFreeStd, kStateStd, kCategorical };

struct Case {
  HeadKind head;
  bool layer_norm;
  Activation act;
  Activation out_act;
  std::string name() const {
    const char* h = head == HeadKind::kFreeStd    ? "free_std"
                    : head == HeadKind::kStateStd ? "state_std"
                                                  : "categorical";
    return std::string(h) + (layer_norm ? "_ln" : "") + "_" + nn::activation_name(act) + "_out_" +
           nn::activation_name(out_act);
  }
};

constexpr uint32_t kObs = 4, kAct = 3, kChoices = 5;
constexpr Eigen::Index kBatch = 9;

// A small random policy whose every parameter matters (biases, LN gains and
// betas jittered away from their initial values).
struct TestPolicy {
  nn::Mlp net;
  Vector log_std;
  PolicyHead head;
  PolicyRef ref() {
    PolicyRef r;
    r.net = &net;
    r.log_std = log_std.size() ? &log_std : nullptr;
    r.head = head;
    return r;
  }
};

TestPolicy make_policy(const Case& c, uint64_t seed) {
  Rng rng(seed);
  TestPolicy p;
  nn::MlpSpec s;
  s.input_dim = kObs;
  s.hidden = {7, 6};
  s.activation = c.act;
  s.output_activation = c.out_act;
  s.layer_norm = c.layer_norm;
  p.head.categorical = c.head == HeadKind::kCategorical;
  p.head.gaussian.act_dim = kAct;
  p.head.gaussian.state_dependent_std = c.head == HeadKind::kStateStd;
  p.head.gaussian.log_std_min = -5.0f;
  p.head.gaussian.log_std_max = 2.0f;
  s.output_dim = p.head.categorical ? kChoices : p.head.gaussian.net_output_dim();
  p.net = nn::Mlp(s, rng);
  auto prm = p.net.params();
  for (Eigen::Index i = 0; i < prm.size(); ++i)
    prm(i) += static_cast<float>(rng.uniform(-0.3, 0.3));
  if (c.head == HeadKind::kFreeStd) {
    p.log_std.resize(kAct);
    for (Eigen::Index i = 0; i < kAct; ++i) p.log_std(i) = static_cast<float>(rng.uniform(-1, 0.5));
  }
  return p;
}

Matrix random_matrix(Eigen::Index r, Eigen::Index c, Rng& rng) {
  Matrix m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.normal());
  return m;
}

Vector unit_vector(Eigen::Index n, Rng& rng) {
  Vector v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = static_cast<float>(rng.normal());
  return v / v.norm();
}

double rel_err(const Vector& a, const Vector& b) {
  return static_cast<double>((a - b).norm()) / std::max(static_cast<double>(b.norm()), 1e-12);
}

std::vector<Case> all_cases() {
  std::vector<Case> cs;
  for (HeadKind h : {HeadKind::kFreeStd, HeadKind::kStateStd, HeadKind::kCategorical})
    for (bool ln : {false, true})
      for (Activation a : {Activation::kTanh, Activation::kRelu})
        cs.push_back({h, ln, a, Activation::kIdentity});
  cs.push_back({HeadKind::kFreeStd, true, Activation::kTanh, Activation::kTanh});
  return cs;
}

// Hessian-vector product of mean KL(old || theta) at theta_old by central
// differences of the (independently computed, backprop) KL gradient.
Vector fd_kl_hessian_times(PolicyRef p, const Matrix& obs, const PolicyDist& old,
                           const Vector& theta0, const Vector& v, float h) {
  Vector gp, gm;
  policy_set_params(p, theta0 + h * v);
  policy_mean_kl(p, obs, old, &gp);
  policy_set_params(p, theta0 - h * v);
  policy_mean_kl(p, obs, old, &gm);
  policy_set_params(p, theta0);
  return (gp - gm) / (2.0f * h);
}

TEST(Fisher, ProductMatchesFiniteDifferenceHessianOfMeanKl) {
  uint64_t seed = 100;
  for (const Case& c : all_cases()) {
    SCOPED_TRACE(c.name());
    TestPolicy tp = make_policy(c, ++seed);
    PolicyRef p = tp.ref();
    Rng rng(seed * 7);
    const Matrix obs = random_matrix(kObs, kBatch, rng);
    const Vector theta0 = policy_get_params(p);
    FisherVectorProduct fvp(p, obs, 0.0f);
    ASSERT_EQ(fvp.num_params(), static_cast<size_t>(theta0.size()));
    for (int trial = 0; trial < 3; ++trial) {
      const Vector v = unit_vector(theta0.size(), rng);
      const Vector fv = fvp.apply(v);
      // relu: a smaller step, so that no pre-activation crosses its kink.
      const float h = c.act == Activation::kRelu ? 1e-3f : 1e-2f;
      const Vector hv = fd_kl_hessian_times(p, obs, fvp.old_distribution(), theta0, v, h);
      EXPECT_GT(hv.norm(), 1e-3f);
      EXPECT_LT(rel_err(fv, hv), 2e-3) << "trial " << trial;
      // Shows the comparison can fail: F v is not F v' for another v'.
      const Vector other = fvp.apply(unit_vector(theta0.size(), rng));
      EXPECT_GT(rel_err(other, hv), 0.1);
    }
  }
}

TEST(Fisher, QuadraticFormMatchesSecondDifferenceOfKlValues) {
  uint64_t seed = 300;
  for (const Case& c : all_cases()) {
    if (c.act == Activation::kRelu) continue;  // value differences cross kinks too easily
    SCOPED_TRACE(c.name());
    TestPolicy tp = make_policy(c, ++seed);
    PolicyRef p = tp.ref();
    Rng rng(seed);
    const Matrix obs = random_matrix(kObs, kBatch, rng);
    const Vector theta0 = policy_get_params(p);
    FisherVectorProduct fvp(p, obs, 0.0f);
    const Vector v = unit_vector(theta0.size(), rng);
    const double vfv = static_cast<double>(v.dot(fvp.apply(v)));
    const float h = 3e-2f;
    policy_set_params(p, theta0 + h * v);
    const double kp = policy_mean_kl(p, obs, fvp.old_distribution(), nullptr);
    policy_set_params(p, theta0 - h * v);
    const double km = policy_mean_kl(p, obs, fvp.old_distribution(), nullptr);
    policy_set_params(p, theta0);
    EXPECT_NEAR(policy_mean_kl(p, obs, fvp.old_distribution(), nullptr), 0.0, 1e-6);
    // KL(theta0 + h v) ~ h^2 / 2 v^T F v, so (k+ + k-) / h^2 ~ v^T F v.
    EXPECT_NEAR((kp + km) / (static_cast<double>(h) * h), vfv, 2e-2 * vfv);
    EXPECT_GT(vfv, 0.0);
  }
}

TEST(Fisher, JacobianVectorProductMatchesFiniteDifferencesOfTheDistribution) {
  uint64_t seed = 500;
  for (const Case& c : all_cases()) {
    SCOPED_TRACE(c.name());
    TestPolicy tp = make_policy(c, ++seed);
    PolicyRef p = tp.ref();
    Rng rng(seed);
    const Matrix obs = random_matrix(kObs, kBatch, rng);
    const Vector theta0 = policy_get_params(p);
    FisherVectorProduct fvp(p, obs, 0.0f);
    const Vector v = unit_vector(theta0.size(), rng);
    const PolicyDist t = fvp.jvp(v);
    const float h = 1e-3f;
    policy_set_params(p, theta0 + h * v);
    const PolicyDist dp = policy_distribution(p, obs);
    policy_set_params(p, theta0 - h * v);
    const PolicyDist dm = policy_distribution(p, obs);
    policy_set_params(p, theta0);
    auto check = [&](const Matrix& analytic, const Matrix& plus, const Matrix& minus) {
      const Matrix num = (plus - minus) / (2.0f * h);
      const double err = static_cast<double>((analytic - num).norm()) /
                         std::max(static_cast<double>(num.norm()), 1e-6);
      EXPECT_LT(err, 1e-2);
    };
    if (c.head == HeadKind::kCategorical) {
      check(t.logits, dp.logits, dm.logits);
    } else {
      check(t.gaussian.mean, dp.gaussian.mean, dm.gaussian.mean);
      check(t.gaussian.log_std, dp.gaussian.log_std, dm.gaussian.log_std);
    }
  }
}

TEST(Fisher, ProductIsSymmetricPositiveSemidefiniteAndDampingAddsDeltaV) {
  const Case c{HeadKind::kFreeStd, true, Activation::kTanh, Activation::kIdentity};
  TestPolicy tp = make_policy(c, 42);
  PolicyRef p = tp.ref();
  Rng rng(42);
  const Matrix obs = random_matrix(kObs, kBatch, rng);
  const float delta = 1e-2f;
  FisherVectorProduct fvp(p, obs, delta);
  EXPECT_EQ(fvp.damping(), delta);
  const Eigen::Index n = static_cast<Eigen::Index>(fvp.num_params());
  for (int trial = 0; trial < 4; ++trial) {
    const Vector u = unit_vector(n, rng), v = unit_vector(n, rng);
    const Vector fv = fvp.fisher(v);
    const Vector damped = fvp.apply(v);
    EXPECT_LT((damped - fv - delta * v).norm(), 1e-6f);
    const double ufv = static_cast<double>(u.dot(fv)),
                 vfu = static_cast<double>(v.dot(fvp.fisher(u)));
    EXPECT_NEAR(ufv, vfu, 1e-5 * (std::abs(ufv) + 1.0));
    EXPECT_GE(v.dot(fv), 0.0f);
    EXPECT_GE(v.dot(damped), delta * 0.999f);
  }
}

TEST(Fisher, FreeLogStdBlockIsTwoAndClampedEntriesAreInert) {
  const Case c{HeadKind::kFreeStd, false, Activation::kTanh, Activation::kIdentity};
  TestPolicy tp = make_policy(c, 9);
  tp.log_std(1) = -8.0f;  // below log_std_min = -5: clamped, no gradient, no curvature
  PolicyRef p = tp.ref();
  Rng rng(9);
  const Matrix obs = random_matrix(kObs, kBatch, rng);
  FisherVectorProduct fvp(p, obs, 0.0f);
  const Eigen::Index n = static_cast<Eigen::Index>(fvp.num_params());
  for (Eigen::Index d = 0; d < kAct; ++d) {
    Vector e = Vector::Zero(n);
    e(n - kAct + d) = 1.0f;
    const Vector fe = fvp.apply(e);
    // Mean and log-std do not interact in the Gaussian Fisher.
    EXPECT_LT(fe.head(n - kAct).norm(), 1e-6f);
    EXPECT_NEAR(fe(n - kAct + d), d == 1 ? 0.0f : 2.0f, 1e-6f);
    const Vector theta0 = policy_get_params(p);
    const Vector hv = fd_kl_hessian_times(p, obs, fvp.old_distribution(), theta0, e, 1e-2f);
    EXPECT_NEAR(hv(n - kAct + d), d == 1 ? 0.0f : 2.0f, 1e-3f);
  }
}

TEST(Fisher, ProductsUseThetaOldEvenAfterThePolicyChanges) {
  const Case c{HeadKind::kCategorical, true, Activation::kRelu, Activation::kIdentity};
  TestPolicy tp = make_policy(c, 77);
  PolicyRef p = tp.ref();
  Rng rng(77);
  const Matrix obs = random_matrix(kObs, kBatch, rng);
  FisherVectorProduct fvp(p, obs, 1e-2f);
  const Vector v = unit_vector(static_cast<Eigen::Index>(fvp.num_params()), rng);
  const Vector before = fvp.apply(v);
  const Vector theta0 = policy_get_params(p);
  policy_set_params(p, theta0 + unit_vector(theta0.size(), rng));
  Vector g;
  policy_mean_kl(p, obs, fvp.old_distribution(), &g);  // runs forward/backward on the live net
  EXPECT_EQ(fvp.apply(v), before);
}

TEST(Fisher, MeanKlIsZeroAtThetaOldAndItsGradientMatchesDifferences) {
  uint64_t seed = 900;
  for (const Case& c : all_cases()) {
    if (c.act == Activation::kRelu) continue;
    SCOPED_TRACE(c.name());
    TestPolicy tp = make_policy(c, ++seed);
    PolicyRef p = tp.ref();
    Rng rng(seed);
    const Matrix obs = random_matrix(kObs, kBatch, rng);
    const PolicyDist old = policy_distribution(p, obs);
    Vector g0;
    EXPECT_NEAR(policy_mean_kl(p, obs, old, &g0), 0.0, 1e-6);
    EXPECT_LT(g0.norm(), 1e-5f);
    Vector theta = policy_get_params(p) + 0.3f * unit_vector(g0.size(), rng);
    policy_set_params(p, theta);
    Vector g;
    const double kl = policy_mean_kl(p, obs, old, &g);
    EXPECT_GT(kl, 1e-4);
    EXPECT_NEAR(policy_mean_kl(p, obs, old, nullptr), kl, 1e-6 * (1.0 + kl));
    for (int trial = 0; trial < 3; ++trial) {
      const Vector d = unit_vector(g.size(), rng);
      const float h = 1e-2f;
      policy_set_params(p, theta + h * d);
      const double kp = policy_mean_kl(p, obs, old, nullptr);
      policy_set_params(p, theta - h * d);
      const double km = policy_mean_kl(p, obs, old, nullptr);
      const double num = (kp - km) / (2.0 * h), ana = static_cast<double>(g.dot(d));
      EXPECT_NEAR(ana, num, 2e-3 * std::max(1.0, std::abs(num)) + 1e-4);
    }
  }
}

TEST(Fisher, SurrogateGradientMatchesDifferences) {
  uint64_t seed = 1200;
  for (const Case& c : all_cases()) {
    if (c.act == Activation::kRelu) continue;
    SCOPED_TRACE(c.name());
    TestPolicy tp = make_policy(c, ++seed);
    PolicyRef p = tp.ref();
    Rng rng(seed);
    SurrogateBatch b;
    b.obs = random_matrix(kObs, kBatch, rng);
    if (c.head == HeadKind::kCategorical) {
      for (Eigen::Index i = 0; i < kBatch; ++i)
        b.discrete_actions.push_back(static_cast<int32_t>(rng.uniform_int(kChoices)));
    } else {
      b.actions = random_matrix(kAct, kBatch, rng);
    }
    b.old_log_prob = policy_log_prob(p, b);
    b.advantages = random_matrix(1, kBatch, rng);
    Vector g;
    // At theta_old every ratio is 1: L = mean(A).
    EXPECT_NEAR(policy_surrogate(p, b, &g), static_cast<double>(b.advantages.mean()), 1e-5);
    const Vector theta = policy_get_params(p) + 0.2f * unit_vector(g.size(), rng);
    policy_set_params(p, theta);
    const double l = policy_surrogate(p, b, &g);
    EXPECT_NEAR(policy_surrogate(p, b, nullptr), l, 1e-6 * (1.0 + std::abs(l)));
    for (int trial = 0; trial < 3; ++trial) {
      const Vector d = unit_vector(g.size(), rng);
      const float h = 1e-3f;
      policy_set_params(p, theta + h * d);
      const double lp = policy_surrogate(p, b, nullptr);
      policy_set_params(p, theta - h * d);
      const double lm = policy_surrogate(p, b, nullptr);
      const double num = (lp - lm) / (2.0 * h), ana = static_cast<double>(g.dot(d));
      EXPECT_NEAR(ana, num, 1e-2 * std::max(1.0, std::abs(num)));
    }
  }
}

TEST(Fisher, ParamsRoundTripAndViewsAreChecked) {
  TestPolicy tp =
      make_policy({HeadKind::kFreeStd, false, Activation::kTanh, Activation::kIdentity}, 1);
  PolicyRef p = tp.ref();
  const Vector theta = policy_get_params(p);
  ASSERT_EQ(static_cast<size_t>(theta.size()), tp.net.num_params() + kAct);
  EXPECT_EQ(theta.tail(kAct), tp.log_std);
  Vector changed = theta;
  changed.array() += 1.0f;
  policy_set_params(p, changed);
  EXPECT_EQ(policy_get_params(p), changed);
  EXPECT_EQ(tp.log_std, changed.tail(kAct));

  auto code_of = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.code();
    }
    return LFD_OK;
  };
  EXPECT_EQ(code_of([&] { policy_set_params(p, Vector::Zero(3)); }), LFD_E_DIMENSION);
  PolicyRef no_std = p;
  no_std.log_std = nullptr;
  EXPECT_EQ(code_of([&] { policy_get_params(no_std); }), LFD_E_DIMENSION);
  PolicyRef cat = p;
  cat.head.categorical = true;
  EXPECT_EQ(code_of([&] { check_policy(cat, "t"); }), LFD_E_INVALID_ARGUMENT);
  Rng rng(1);
  EXPECT_EQ(code_of([&] { FisherVectorProduct(p, random_matrix(kObs + 1, 2, rng), 0.0f); }),
            LFD_E_DIMENSION);
  EXPECT_EQ(code_of([&] { FisherVectorProduct(p, random_matrix(kObs, 2, rng), -1.0f); }),
            LFD_E_INVALID_ARGUMENT);
  FisherVectorProduct fvp(p, random_matrix(kObs, 2, rng), 0.0f);
  EXPECT_EQ(code_of([&] { fvp.apply(Vector::Zero(2)); }), LFD_E_DIMENSION);
}

}  // namespace
}  // namespace lfd::rl
