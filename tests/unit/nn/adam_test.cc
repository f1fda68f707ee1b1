#include "nn/adam.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/error.h"

namespace lfd::nn {
namespace {

// Two steps from p = (1, -2) with gradients (0.5, -1) then (0.1, 0.2), lr 0.1,
// betas (0.9, 0.999), eps 1e-8. Expected values worked out by hand from the
// update rule in adam.h (in double).
struct Case {
  Adam::Options opt;
  float p1[2], p2[2];
};

std::vector<Case> cases() {
  Adam::Options base;
  base.lr = 0.1f;
  std::vector<Case> c;
  c.push_back({base, {0.9f, -1.9f}, {0.8196959064f, -1.8488973940f}});
  Adam::Options l2 = base;
  l2.weight_decay = 0.1f;
  c.push_back({l2, {0.9000000017f, -1.9000000008f}, {0.8136483454f, -1.8336169077f}});
  Adam::Options adamw = l2;
  adamw.decoupled = true;
  c.push_back({adamw, {0.890000002f, -1.880000001f}, {0.8007959064f, -1.8100973940f}});
  Adam::Options clip = base;
  clip.max_grad_norm = 0.5f;
  c.push_back({clip, {0.9000000045f, -1.9000000022f}, {0.8084455033f, -1.8692293911f}});
  return c;
}

TEST(Adam, MatchesHandComputedTwoSteps) {
  for (const Case& c : cases()) {
    Adam adam(2, c.opt);
    Eigen::VectorXf p(2), g(2);
    p << 1.0f, -2.0f;
    g << 0.5f, -1.0f;
    adam.step(p, g);
    EXPECT_NEAR(p(0), c.p1[0], 2e-6) << "wd " << c.opt.weight_decay << " clip "
                                     << c.opt.max_grad_norm;
    EXPECT_NEAR(p(1), c.p1[1], 2e-6);
    g << 0.1f, 0.2f;
    adam.step(p, g);
    EXPECT_NEAR(p(0), c.p2[0], 2e-6) << "wd " << c.opt.weight_decay << " decoupled "
                                     << c.opt.decoupled << " clip " << c.opt.max_grad_norm;
    EXPECT_NEAR(p(1), c.p2[1], 2e-6);
    EXPECT_EQ(adam.t(), 2u);
  }
}

TEST(Adam, ClipsInPlaceAndReportsTheNormBeforeClipping) {
  Adam::Options o;
  o.max_grad_norm = 1.0f;
  Adam adam(2, o);
  Eigen::VectorXf p = Eigen::VectorXf::Zero(2), g(2);
  g << 3.0f, 4.0f;
  adam.step(p, g);
  EXPECT_FLOAT_EQ(adam.last_grad_norm(), 5.0f);
  EXPECT_NEAR(g.norm(), 1.0f, 1e-5);
  // Below the threshold nothing changes.
  g << 0.3f, 0.4f;
  adam.step(p, g);
  EXPECT_FLOAT_EQ(g(0), 0.3f);
  EXPECT_FLOAT_EQ(adam.last_grad_norm(), 0.5f);
}

TEST(Adam, RestoreContinuesBitIdentically) {
  Adam::Options o;
  o.lr = 0.01f;
  Adam a(3, o);
  Eigen::VectorXf p(3), g(3);
  p << 1, 2, 3;
  g << 0.1f, -0.2f, 0.3f;
  a.step(p, g);
  Adam b(3, o);
  b.restore(a.m(), a.v(), a.t());
  Eigen::VectorXf pa = p, pb = p, ga = g, gb = g;
  a.step(pa, ga);
  b.step(pb, gb);
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(a.m(), b.m());
  EXPECT_EQ(a.v(), b.v());
}

TEST(Adam, SetLrChangesTheStep) {
  Adam::Options o;
  o.lr = 0.1f;
  Adam a(1, o);
  a.set_lr(0.5f);
  EXPECT_FLOAT_EQ(a.options().lr, 0.5f);
  Eigen::VectorXf p = Eigen::VectorXf::Zero(1), g = Eigen::VectorXf::Ones(1);
  a.step(p, g);
  EXPECT_NEAR(p(0), -0.5f, 1e-6);
}

TEST(Adam, RejectsBadInput) {
  Adam::Options bad;
  bad.beta1 = 1.0f;
  try {
    Adam a(2, bad);
    FAIL() << "beta1 = 1 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_INVALID_ARGUMENT);
  }
  Adam a(2, Adam::Options{});
  Eigen::VectorXf p = Eigen::VectorXf::Zero(3), g = Eigen::VectorXf::Zero(3);
  try {
    a.step(p, g);
    FAIL() << "size mismatch accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_DIMENSION);
  }
  Eigen::VectorXf p2 = Eigen::VectorXf::Ones(2), g2(2);
  g2 << 1.0f, std::numeric_limits<float>::quiet_NaN();
  try {
    a.step(p2, g2);
    FAIL() << "NaN gradient accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_NUMERIC);
  }
  EXPECT_EQ(p2, Eigen::VectorXf::Ones(2));
  EXPECT_EQ(a.t(), 0u);
  try {
    a.restore(Eigen::VectorXf::Zero(2), -Eigen::VectorXf::Ones(2), 1);
    FAIL() << "negative v accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_NUMERIC);
  }
}

}  // namespace
}  // namespace lfd::nn
