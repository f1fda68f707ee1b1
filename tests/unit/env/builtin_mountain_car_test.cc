#include "env/builtin_mountain_car.h"

#include <gtest/gtest.h>

#include <cmath>

#include "unit/env/env_test_util.h"

namespace lfd {
namespace {

using envtest::evaluate_expert;

std::unique_ptr<Env> car(const Config& cfg = {}) { return make_mountain_car(cfg); }

// Sets (x, v) and takes one step; returns the new (x, v) from get_state.
StepResult step_from(Env& env, double x, double v, float a, double* x_out, double* v_out) {
  float obs[2];
  const double state[3] = {x, v, 0};
  env.set_state(state, obs);
  const float act[1] = {a};
  const StepResult r = env.step(act, obs);
  double s[3];
  env.get_state(s);
  *x_out = s[0];
  *v_out = s[1];
  EXPECT_EQ(obs[0], static_cast<float>(s[0]));
  EXPECT_EQ(obs[1], static_cast<float>(s[1]));
  return r;
}

TEST(MountainCarTest, DimsAndFields) {
  auto env = car();
  const EnvSpec& s = env->spec();
  EXPECT_EQ(s.name, "builtin:mountain_car");
  EXPECT_EQ(s.obs_dim, 2u);
  EXPECT_TRUE(s.act_space.is_discrete());
  EXPECT_EQ(s.act_space.n, 3u);
  EXPECT_EQ(s.horizon, 200u);
  EXPECT_EQ(s.state_dim, 3u);
  EXPECT_TRUE(s.has_expert);
  EXPECT_EQ(s.fields, (std::vector<ObsField>{{"position", 0, 1}, {"velocity", 1, 1}}));

  auto cont = car({{"actions", "continuous"}});
  EXPECT_EQ(cont->spec().name, "builtin:mountain_car?actions=continuous");
  EXPECT_FALSE(cont->spec().act_space.is_discrete());
  EXPECT_EQ(cont->spec().act_space.dim, 1u);
  EXPECT_EQ(cont->spec().act_space.low, std::vector<float>{-1.0f});
  EXPECT_EQ(cont->spec().act_space.high, std::vector<float>{1.0f});
  EXPECT_EQ(cont->spec().horizon, 999u);
  EXPECT_EQ(car({{"horizon", "300"}})->spec().name, "builtin:mountain_car?horizon=300");
}

TEST(MountainCarTest, ResetIsDeterministicAndInTheValley) {
  auto env = car();
  envtest::expect_deterministic_reset(*env, 1, 2);
  float obs[2];
  for (uint64_t seed = 0; seed < 300; ++seed) {
    env->reset(seed, obs);
    ASSERT_GE(obs[0], -0.6f);
    ASSERT_LE(obs[0], -0.4f);
    ASSERT_EQ(obs[1], 0.0f);
  }
}

TEST(MountainCarTest, OneDiscreteStepByHand) {
  auto env = car();
  double x, v;
  // Push right from the rest at x = -0.5:
  // v = 0.001 - 0.0025 cos(-1.5) = 0.001 - 0.0025 * 0.0707372016677029
  const StepResult r = step_from(*env, -0.5, 0.0, 2.0f, &x, &v);
  EXPECT_NEAR(v, 0.000823156995830743, 1e-15);
  EXPECT_NEAR(x, -0.499176843004169257, 1e-15);
  EXPECT_EQ(r.reward, -1.0f);
  EXPECT_EQ(r.end_flags, 0u);
  // No push (action 1) and left push (action 0) at the same place.
  step_from(*env, -0.5, 0.0, 1.0f, &x, &v);
  EXPECT_NEAR(v, -0.000176843004169257, 1e-15);
  step_from(*env, -0.5, 0.0, 0.0f, &x, &v);
  EXPECT_NEAR(v, -0.001176843004169257, 1e-15);
}

TEST(MountainCarTest, OneContinuousStepByHand) {
  auto env = car({{"actions", "continuous"}});
  double x, v;
  // v = 0.5 * 0.0015 - 0.0025 cos(-1.5); reward = -0.1 * 0.5^2.
  StepResult r = step_from(*env, -0.5, 0.0, 0.5f, &x, &v);
  EXPECT_NEAR(v, 0.000573156995830743, 1e-15);
  EXPECT_NEAR(x, -0.499426843004169257, 1e-15);
  EXPECT_FLOAT_EQ(r.reward, -0.025f);
  // Out-of-range actions are clipped to [-1, 1] before the force and the cost.
  r = step_from(*env, -0.5, 0.0, -3.0f, &x, &v);
  EXPECT_NEAR(v, -0.0015 - 0.000176843004169257, 1e-15);
  EXPECT_FLOAT_EQ(r.reward, -0.1f);
}

TEST(MountainCarTest, SpeedLimitAndLeftWall) {
  auto env = car();
  double x, v;
  // At the valley bottom gravity is ~0: 0.069 + 0.001 -> 0.070 (the limit).
  step_from(*env, -0.52359877559829887, 0.0695, 2.0f, &x, &v);
  EXPECT_EQ(v, 0.07);
  // Hitting the left wall stops the car.
  step_from(*env, -1.19, -0.05, 0.0f, &x, &v);
  EXPECT_EQ(x, -1.2);
  EXPECT_EQ(v, 0.0);
}

TEST(MountainCarTest, GoalNeedsPositionAndNonNegativeVelocity) {
  for (const char* variant : {"discrete", "continuous"}) {
    for (const char* reward : {"dense", "sparse"}) {
      SCOPED_TRACE(std::string(variant) + "/" + reward);
      auto env = car({{"actions", variant}, {"reward", reward}});
      const bool cont = std::string(variant) == "continuous";
      const bool sparse = std::string(reward) == "sparse";
      const float none = cont ? 0.0f : 1.0f;
      double x, v;
      // v = 0.02 - 0.0025 cos(1.47) = 0.01975 > 0, x = 0.50975 >= 0.5.
      StepResult r = step_from(*env, 0.49, 0.02, none, &x, &v);
      EXPECT_GE(x, 0.5);
      EXPECT_EQ(r.end_flags, LFD_END_TERMINATED | LFD_END_SUCCESS);
      EXPECT_EQ(r.reward, sparse ? 1.0f : cont ? 100.0f : -1.0f);
      // Past 0.5 but moving left: not the goal (Gym's goal_velocity = 0).
      r = step_from(*env, 0.55, -0.01, none, &x, &v);
      EXPECT_GT(x, 0.5);
      EXPECT_LT(v, 0.0);
      EXPECT_EQ(r.end_flags, 0u);
      EXPECT_EQ(r.reward, sparse ? 0.0f : cont ? 0.0f : -1.0f);
      // Just short of 0.5 (x = 0.4796): the episode goes on.
      r = step_from(*env, 0.47, 0.01, none, &x, &v);
      EXPECT_LT(x, 0.48);
      EXPECT_EQ(r.end_flags, 0u);
    }
  }
}

TEST(MountainCarTest, ScriptedTrajectoryMatchesTheRecurrence) {
  auto env = car();
  float obs[2];
  env->reset(9, obs);
  double s[3];
  env->get_state(s);
  double x = s[0], v = s[1];
  double ret = 0.0;
  for (int t = 0; t < 200 && env->episode_active(); ++t) {
    const int a = v >= 0 ? 2 : 0;  // the expert's rule, written out again
    v += (a - 1) * 0.001 - 0.0025 * std::cos(3 * x);
    v = std::fmax(-0.07, std::fmin(0.07, v));
    x += v;
    x = std::fmax(-1.2, std::fmin(0.6, x));
    if (x == -1.2 && v < 0) v = 0;
    const float act[1] = {static_cast<float>(a)};
    const StepResult r = env->step(act, obs);
    ASSERT_NEAR(obs[0], x, 1e-6) << "t " << t;
    ASSERT_NEAR(obs[1], v, 1e-7) << "t " << t;
    ret += r.reward;
    const bool goal = x >= 0.5 && v >= 0;
    ASSERT_EQ(r.end_flags, goal ? LFD_END_TERMINATED | LFD_END_SUCCESS
                                : (t == 199 ? LFD_END_TRUNCATED : 0u));
  }
  EXPECT_EQ(ret, -static_cast<double>(env->steps_in_episode()));
  EXPECT_LT(env->steps_in_episode(), 200u);  // the rule reached the goal
}

TEST(MountainCarTest, DiscreteExpertSolvesAndNoiseHurts) {
  auto env = car();
  const envtest::Summary clean = evaluate_expert(*env, 100, 0.0);
  EXPECT_EQ(clean.success_rate, 1.0);
  EXPECT_GT(clean.mean_length, 90.0);
  EXPECT_LT(clean.mean_length, 130.0);
  const envtest::Summary mild = evaluate_expert(*env, 100, 0.1);
  EXPECT_GE(mild.success_rate, 0.9);
  const envtest::Summary noisy = evaluate_expert(*env, 100, 0.5);
  EXPECT_LT(noisy.success_rate, 0.7);
  EXPECT_LT(noisy.mean_return, clean.mean_return - 30.0);
}

TEST(MountainCarTest, ContinuousExpertSolvesAndNoiseHurts) {
  auto env = car({{"actions", "continuous"}});
  const envtest::Summary clean = evaluate_expert(*env, 50, 0.0);
  EXPECT_EQ(clean.success_rate, 1.0);
  EXPECT_LT(clean.mean_length, 130.0);
  EXPECT_GT(clean.mean_return, 90.0);
  const envtest::Summary noisy = evaluate_expert(*env, 50, 1.0);
  EXPECT_GT(noisy.mean_length, clean.mean_length + 20.0);
  EXPECT_LT(noisy.mean_return, clean.mean_return);
}

TEST(MountainCarTest, SparseExpertReturnIsOne) {
  auto env = car({{"reward", "sparse"}});
  const envtest::Summary clean = evaluate_expert(*env, 20, 0.0);
  EXPECT_EQ(clean.mean_return, 1.0);
}

TEST(MountainCarTest, StateRoundTrip) {
  auto env = car();
  envtest::expect_state_round_trip(*env, 4, 30, 100, 0.3);
  auto cont = car({{"actions", "continuous"}});
  envtest::expect_state_round_trip(*cont, 4, 30, 100, 0.3);
}

TEST(MountainCarTest, SetStateRejectsOutOfRangeValues) {
  auto env = car();
  float obs[2];
  const double x_bad[3] = {0.7, 0, 0};
  EXPECT_LFD_ERROR(env->set_state(x_bad, obs), LFD_E_INVALID_ARGUMENT, "state[0] (position)");
  const double v_bad[3] = {0, 0.08, 0};
  EXPECT_LFD_ERROR(env->set_state(v_bad, obs), LFD_E_INVALID_ARGUMENT, "state[1] (velocity)");
  const double t_bad[3] = {0, 0, 201};
  EXPECT_LFD_ERROR(env->set_state(t_bad, obs), LFD_E_INVALID_ARGUMENT, "[0, 200]");
}

TEST(MountainCarTest, DiscreteActionsAreChecked) {
  auto env = car();
  float obs[2];
  env->reset(0, obs);
  const float bad[1] = {3.0f};
  EXPECT_LFD_ERROR(env->step(bad, obs), LFD_E_INVALID_ARGUMENT, "0..2");
}

}  // namespace
}  // namespace lfd
