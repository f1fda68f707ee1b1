#include "env/builtin_point_reach.h"

#include <gtest/gtest.h>

#include <cmath>

#include "unit/env/env_test_util.h"

namespace lfd {
namespace {

using envtest::evaluate_expert;

// The documented physics, written out again: dt 0.1, accel 2, damping 0.05,
// speed limit 1, walls at +-1 that stop the motion into them.
struct Point {
  double p[2], v[2], g[2];
  void step(const double a[2]) {
    for (int i = 0; i < 2; ++i) v[i] = 0.95 * v[i] + 2.0 * a[i] * 0.1;
    const double s = std::hypot(v[0], v[1]);
    if (s > 1.0)
      for (double& x : v) x /= s;
    for (int i = 0; i < 2; ++i) {
      p[i] += 0.1 * v[i];
      if (p[i] > 1.0) p[i] = 1.0, v[i] = std::fmin(v[i], 0.0);
      if (p[i] < -1.0) p[i] = -1.0, v[i] = std::fmax(v[i], 0.0);
    }
  }
  double dist() const { return std::hypot(p[0] - g[0], p[1] - g[1]); }
};

TEST(PointReachTest, DimsAndFields) {
  auto env = make_point_reach({});
  const EnvSpec& s = env->spec();
  EXPECT_EQ(s.name, "builtin:point_reach");
  EXPECT_EQ(s.obs_dim, 6u);
  EXPECT_EQ(s.act_space.kind, static_cast<uint32_t>(LFD_SPACE_BOX));
  EXPECT_EQ(s.act_space.dim, 2u);
  EXPECT_EQ(s.act_space.low, (std::vector<float>{-1, -1}));
  EXPECT_EQ(s.act_space.high, (std::vector<float>{1, 1}));
  EXPECT_EQ(s.horizon, 50u);
  EXPECT_EQ(s.state_dim, 7u);
  EXPECT_TRUE(s.has_expert);
  EXPECT_EQ(s.fields, (std::vector<ObsField>{{"position", 0, 2}, {"velocity", 2, 2},
                                             {"goal", 4, 2}}));
  EXPECT_NO_THROW(validate_fields(s.fields, s.obs_dim));
}

TEST(PointReachTest, ResetIsDeterministicAndWithinBounds) {
  auto env = make_point_reach({});
  envtest::expect_deterministic_reset(*env, 5, 6);
  float obs[6];
  for (uint64_t seed = 0; seed < 500; ++seed) {
    env->reset(seed, obs);
    for (int i = 0; i < 2; ++i) {
      ASSERT_GE(obs[i], -1.0f);
      ASSERT_LE(obs[i], 1.0f);
      ASSERT_EQ(obs[2 + i], 0.0f);
      ASSERT_GE(obs[4 + i], -0.9f);
      ASSERT_LE(obs[4 + i], 0.9f);
    }
    ASSERT_GE(std::hypot(obs[0] - obs[4], obs[1] - obs[5]), 0.3 - 1e-6) << "seed " << seed;
  }
}

TEST(PointReachTest, PhysicsAndSparseRewardMatchAHandComputation) {
  auto env = make_point_reach({});
  float obs[6];
  env->reset(11, obs);
  double state[7];
  env->get_state(state);
  Point ref{{state[0], state[1]}, {0, 0}, {state[4], state[5]}};
  EXPECT_EQ(state[6], 0.0);
  // A fixed action script, some of it out of bounds (clipped to [-1, 1]).
  for (int t = 0; t < 50 && env->episode_active(); ++t) {
    const float act[2] = {t < 10 ? 3.0f : -0.5f, 0.3f * static_cast<float>(t % 3) - 0.4f};
    const double a[2] = {std::fmin(1.0, act[0]), act[1]};
    ref.step(a);
    const StepResult r = env->step(act, obs);
    for (int i = 0; i < 2; ++i) {
      ASSERT_NEAR(obs[i], ref.p[i], 1e-6) << "t " << t;
      ASSERT_NEAR(obs[2 + i], ref.v[i], 1e-6) << "t " << t;
      ASSERT_EQ(obs[4 + i], static_cast<float>(ref.g[i]));
    }
    const bool success = ref.dist() < 0.05;
    ASSERT_EQ(r.reward, success ? 0.0f : -1.0f);
    if (success) {
      ASSERT_EQ(r.end_flags, LFD_END_TERMINATED | LFD_END_SUCCESS);
    } else {
      ASSERT_EQ(r.end_flags, t == 49 ? LFD_END_TRUNCATED : 0u) << "t " << t;
    }
  }
}

TEST(PointReachTest, WallStopsMotionIntoIt) {
  auto env = make_point_reach({});
  float obs[6];
  const double state[7] = {0.99, 0.0, 1.0, 0.0, -0.5, -0.5, 0};
  env->set_state(state, obs);
  const float act[2] = {1.0f, 0.0f};
  env->step(act, obs);
  // v = 0.95 + 0.2 = 1.15 -> speed limit 1.0 -> x = 1.09 -> wall at 1, vx = 0.
  EXPECT_EQ(obs[0], 1.0f);
  EXPECT_EQ(obs[2], 0.0f);
  const float back[2] = {-1.0f, 0.0f};
  env->step(back, obs);
  EXPECT_FLOAT_EQ(obs[2], -0.2f);
  EXPECT_FLOAT_EQ(obs[0], 0.98f);
}

TEST(PointReachTest, SuccessInsideRadiusAndDenseReward) {
  const float zero[2] = {0, 0};
  float obs[6];
  {
    auto env = make_point_reach({});
    const double state[7] = {0.0, 0.0, 0.0, 0.0, 0.03, 0.0, 7};
    env->set_state(state, obs);
    EXPECT_EQ(env->steps_in_episode(), 7u);
    const StepResult r = env->step(zero, obs);
    EXPECT_EQ(r.reward, 0.0f);
    EXPECT_EQ(r.end_flags, LFD_END_TERMINATED | LFD_END_SUCCESS);
  }
  {
    auto env = make_point_reach({{"radius", "0.01"}, {"reward", "dense"}});
    EXPECT_EQ(env->spec().name, "builtin:point_reach?radius=0.01&reward=dense");
    const double state[7] = {0.0, 0.0, 0.0, 0.0, 0.03, 0.04, 0};
    env->set_state(state, obs);
    const StepResult r = env->step(zero, obs);
    EXPECT_FLOAT_EQ(r.reward, -0.05f);
    EXPECT_EQ(r.end_flags, 0u);  // 0.05 is outside radius 0.01
  }
}

TEST(PointReachTest, HorizonTruncation) {
  auto env = make_point_reach({{"horizon", "7"}});
  float obs[6];
  const float zero[2] = {0, 0};
  env->reset(3, obs);  // at rest, far from the goal: never succeeds
  for (int t = 1; t < 7; ++t) ASSERT_EQ(env->step(zero, obs).end_flags, 0u);
  EXPECT_EQ(env->step(zero, obs).end_flags, LFD_END_TRUNCATED);
  EXPECT_LFD_ERROR(env->step(zero, obs), LFD_E_STATE, "episode has ended");
}

TEST(PointReachTest, ExpertSolvesEverySeedAndNoiseHurts) {
  auto env = make_point_reach({});
  const envtest::Summary clean = evaluate_expert(*env, 100, 0.0);
  EXPECT_EQ(clean.success_rate, 1.0);
  EXPECT_LE(clean.mean_length, 25.0);
  const envtest::Summary mild = evaluate_expert(*env, 100, 0.3);
  EXPECT_GE(mild.success_rate, 0.95);
  const envtest::Summary noisy = evaluate_expert(*env, 100, 1.0);
  EXPECT_LT(noisy.success_rate, 0.9);
  EXPECT_LT(noisy.mean_return, clean.mean_return);
}

TEST(PointReachTest, StateRoundTrip) {
  auto env = make_point_reach({});
  envtest::expect_state_round_trip(*env, 21, 5, 60, 0.5);
}

TEST(PointReachTest, SetStateRejectsOutOfRangeValues) {
  auto env = make_point_reach({});
  float obs[6];
  const double outside[7] = {1.5, 0, 0, 0, 0, 0, 0};
  EXPECT_LFD_ERROR(env->set_state(outside, obs), LFD_E_INVALID_ARGUMENT, "state[0] (position x)");
  const double fast[7] = {0, 0, 2, 0, 0, 0, 0};
  EXPECT_LFD_ERROR(env->set_state(fast, obs), LFD_E_INVALID_ARGUMENT, "speed 2");
  const double bad_t[7] = {0, 0, 0, 0, 0, 0, 2.5};
  EXPECT_LFD_ERROR(env->set_state(bad_t, obs), LFD_E_INVALID_ARGUMENT, "state[6] (step counter)");
  EXPECT_FALSE(env->episode_active());
}

}  // namespace
}  // namespace lfd
