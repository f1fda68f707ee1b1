#include "cartpole.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bullet_test_util.h"

namespace {

using lfd_bullet_test::Episode;
using lfd_bullet_test::expert;
using lfd_bullet_test::make;
using lfd_bullet_test::random_policy;
using lfd_bullet_test::rollout;

constexpr double kPi = 3.14159265358979323846;

TEST(Cartpole, DimsAndFields) {
  auto t = make("cartpole");
  const auto& s = t->shape();
  EXPECT_EQ(s.name, "bullet:cartpole");
  EXPECT_EQ(s.obs_dim, 4u);
  EXPECT_EQ(s.act_dim, 1u);
  EXPECT_EQ(s.horizon, 500u);
  EXPECT_TRUE(s.has_expert);
  ASSERT_EQ(s.fields.size(), 4u);
  EXPECT_EQ(s.fields[2].name, "pole_angle");
  EXPECT_EQ(s.fields[2].offset, 2u);
  EXPECT_EQ(s.state_dim, 5u);  // x, theta, x_dot, theta_dot, step count
  auto u = make("cartpole_swingup");
  EXPECT_EQ(u->shape().obs_dim, 5u);
  EXPECT_EQ(u->shape().fields[2].name, "pole_cos_sin");
  EXPECT_EQ(u->shape().fields[2].size, 2u);
  EXPECT_EQ(u->shape().state_dim, 6u);
}

TEST(Cartpole, ResetIsDeterministicAndSeeded) {
  auto t = make("cartpole");
  const Episode a = rollout(*t, 7, random_policy(1, 1));
  rollout(*t, 8, random_policy(2, 1));
  const Episode b = rollout(*t, 7, random_policy(1, 1));
  EXPECT_EQ(a.obs, b.obs);
  const Episode c = rollout(*t, 8, random_policy(1, 1));
  EXPECT_NE(a.obs[0], c.obs[0]);
  for (float v : a.obs[0]) EXPECT_LE(std::fabs(v), 0.05f);
}

TEST(Cartpole, PoleFallsTheWayItLeansAndForcePushesTheCart) {
  auto t = make("cartpole");
  std::vector<double> s = {0, 0.1, 0, 0, 0};  // x, theta, x_dot, theta_dot, t
  std::vector<float> obs(4);
  t->set_state(s.data(), obs.data());
  float zero = 0, r;
  uint32_t f;
  t->step(&zero, obs.data(), &r, &f);
  EXPECT_GT(obs[2], 0.1f);  // gravity: leaning +x falls further +x
  EXPECT_GT(obs[3], 0.0f);
  s = {0, 0, 0, 0, 0};
  t->set_state(s.data(), obs.data());
  float push = 1;
  t->step(&push, obs.data(), &r, &f);
  // 10 N on 1.1 kg for 0.02 s: about 0.18 m/s, and the pole tips back.
  EXPECT_NEAR(obs[1], 10.0 / 1.1 * 0.02, 0.03);
  EXPECT_LT(obs[3], 0.0f);
}

// Reward 1 per step and termination at |theta| > 12 deg or |x| > 2.4,
// recomputed from the observations.
TEST(Cartpole, RewardAndTerminationRecomputed) {
  auto t = make("cartpole");
  const Episode e = rollout(*t, 3, [](const float*, float* a) { a[0] = 0.3f; });
  ASSERT_TRUE(e.end_flags & LFD_END_TERMINATED);
  for (size_t k = 0; k < e.rewards.size(); ++k) {
    EXPECT_EQ(e.rewards[k], 1.0f);
    const float* o = e.obs[k + 1].data();
    const bool out = std::fabs(o[0]) > 2.4f || std::fabs(o[2]) > 12 * kPi / 180;
    EXPECT_EQ(out, k + 1 == e.rewards.size()) << "step " << k;
  }
}

TEST(Cartpole, LqrExpertBalancesEveryEpisode) {
  auto t = make("cartpole");
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const Episode e = rollout(*t, seed, expert(*t));
    EXPECT_EQ(e.rewards.size(), 500u);
    EXPECT_EQ(e.end_flags, LFD_END_TRUNCATED | LFD_END_SUCCESS);
    EXPECT_EQ(e.ret, 500.0);
  }
}

TEST(Cartpole, LqrGainHasTheStabilizingSigns) {
  const auto k = lfd_bullet::cartpole_lqr_gain(lfd_bullet::CartpoleParams());
  // u = -K s: push towards the lean (K_theta < 0) and, as non-minimum
  // phase requires, away from the cart's offset at first (K_x < 0).
  EXPECT_LT(k[2], 0);
  EXPECT_LT(k[3], 0);
  EXPECT_LT(k[0], 0);
}

// A uniform random policy falls in tens of steps (documented: mean 27 over
// 100 episodes).
TEST(Cartpole, RandomPolicyReturnInRange) {
  auto t = make("cartpole");
  double sum = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) sum += rollout(*t, seed, random_policy(seed, 1)).ret;
  EXPECT_GT(sum / 20, 10.0);
  EXPECT_LT(sum / 20, 80.0);
}

TEST(CartpoleSwingup, StartsDownAndDenseRewardRecomputed) {
  auto t = make("cartpole_swingup");
  const Episode e = rollout(*t, 5, random_policy(5, 1), 200);
  EXPECT_LT(e.obs[0][2], -0.99f);  // cos(theta) about -1: hanging
  for (size_t k = 0; k < e.rewards.size(); ++k) {
    const float* o = e.obs[k + 1].data();
    const double a = e.act[k][0];
    const double want =
        0.5 * (1 + o[2]) * 0.5 * (1 + std::exp(-double(o[0]) * o[0])) * (4 + (1 - a * a)) / 5;
    EXPECT_NEAR(e.rewards[k], want, 1e-5) << "step " << k;
  }
}

TEST(CartpoleSwingup, SparseRewardAndExpertSwingsUp) {
  auto t = make("cartpole_swingup", {{"reward", "sparse"}});
  for (uint64_t seed = 0; seed < 4; ++seed) {
    const Episode e = rollout(*t, seed, expert(*t));
    EXPECT_EQ(e.end_flags, LFD_END_TRUNCATED | LFD_END_SUCCESS) << "seed " << seed;
    for (size_t k = 0; k < e.rewards.size(); ++k) {
      const float* o = e.obs[k + 1].data();
      const bool up = o[2] > 0.995f && std::fabs(o[0]) < 0.25f;
      EXPECT_EQ(e.rewards[k], up ? 1.0f : 0.0f) << "step " << k;
    }
    EXPECT_GT(e.ret, 200.0);
  }
}

// Documented: a uniform random policy leaves the pole hanging (mean 4.35
// dense, 0 sparse, over 100 episodes).
TEST(CartpoleSwingup, RandomPolicyReturnInRange) {
  auto t = make("cartpole_swingup");
  double sum = 0;
  for (uint64_t seed = 0; seed < 10; ++seed) sum += rollout(*t, seed, random_policy(seed, 1)).ret;
  EXPECT_GE(sum / 10, 0.0);
  EXPECT_LT(sum / 10, 20.0);
}

TEST(CartpoleSwingup, LeavingTheRailTerminates) {
  auto t = make("cartpole_swingup");
  const Episode e = rollout(*t, 1, [](const float*, float* a) { a[0] = 1; });
  EXPECT_EQ(e.end_flags, LFD_END_TERMINATED);
  EXPECT_GT(e.obs.back()[0], 2.4f);
}

TEST(Cartpole, OptionsAreValidated) {
  EXPECT_THROW(make("cartpole", {{"force", "-1"}}), lfd_adapter::AdapterError);
  EXPECT_THROW(make("cartpole", {{"reward", "sparse"}}), lfd_adapter::AdapterError);
  EXPECT_THROW(make("cartpole_swingup", {{"reward", "bogus"}}), lfd_adapter::AdapterError);
  auto t = make("cartpole", {{"horizon", "20"}});
  const Episode e = rollout(*t, 0, expert(*t));
  EXPECT_EQ(e.rewards.size(), 20u);
  EXPECT_EQ(e.end_flags, LFD_END_TRUNCATED | LFD_END_SUCCESS);
}

}  // namespace
