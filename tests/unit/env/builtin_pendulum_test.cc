#include "env/builtin_pendulum.h"

#include <gtest/gtest.h>

#include <cmath>

#include "unit/env/env_test_util.h"

namespace lfd {
namespace {

using envtest::evaluate_expert;

const double kPi = 3.14159265358979323846;

StepResult step_from(Env& env, const double state[4], float u, double out[4], float obs[3]) {
  env.set_state(state, obs);
  const float act[1] = {u};
  const StepResult r = env.step(act, obs);
  env.get_state(out);
  return r;
}

TEST(PendulumTest, DimsAndFields) {
  auto env = make_pendulum({});
  const EnvSpec& s = env->spec();
  EXPECT_EQ(s.name, "builtin:pendulum");
  EXPECT_EQ(s.obs_dim, 3u);
  EXPECT_FALSE(s.act_space.is_discrete());
  EXPECT_EQ(s.act_space.dim, 1u);
  EXPECT_EQ(s.act_space.low, std::vector<float>{-2.0f});
  EXPECT_EQ(s.act_space.high, std::vector<float>{2.0f});
  EXPECT_EQ(s.horizon, 200u);
  EXPECT_EQ(s.state_dim, 4u);
  EXPECT_TRUE(s.has_expert);
  EXPECT_EQ(s.fields, (std::vector<ObsField>{{"cos_theta", 0, 1}, {"sin_theta", 1, 1},
                                             {"angular_velocity", 2, 1}}));
  EXPECT_EQ(make_pendulum({{"horizon", "300"}})->spec().name, "builtin:pendulum?horizon=300");
}

TEST(PendulumTest, ResetIsDeterministicAndInRange) {
  auto env = make_pendulum({});
  envtest::expect_deterministic_reset(*env, 10, 11);
  float obs[3];
  double s[4];
  for (uint64_t seed = 0; seed < 300; ++seed) {
    env->reset(seed, obs);
    env->get_state(s);
    ASSERT_GE(s[0], -kPi);
    ASSERT_LE(s[0], kPi);
    ASSERT_GE(s[1], -1.0);
    ASSERT_LE(s[1], 1.0);
    ASSERT_EQ(obs[0], static_cast<float>(std::cos(s[0])));
    ASSERT_EQ(obs[1], static_cast<float>(std::sin(s[0])));
    ASSERT_EQ(obs[2], static_cast<float>(s[1]));
  }
}

TEST(PendulumTest, OneStepByHand) {
  auto env = make_pendulum({});
  double out[4];
  float obs[3];
  // theta'' = 3 g / (2 l) sin(theta) + 3 / (m l^2) u = 15 sin(0.5) + 3.
  const double s0[4] = {0.5, 0.1, 0, 0};
  StepResult r = step_from(*env, s0, 1.0f, out, obs);
  EXPECT_NEAR(out[1], 0.6095691539531523, 1e-14);
  EXPECT_NEAR(out[0], 0.5304784576976576, 1e-14);
  EXPECT_FLOAT_EQ(r.reward, -0.252f);  // -(0.5^2 + 0.1 * 0.1^2 + 0.001 * 1^2)
  EXPECT_EQ(obs[0], static_cast<float>(std::cos(out[0])));
  EXPECT_EQ(obs[2], static_cast<float>(out[1]));
  EXPECT_EQ(r.end_flags, 0u);
  // The torque is clipped to 2 for the dynamics and the cost.
  const double s1[4] = {0.0, 0.0, 0, 0};
  r = step_from(*env, s1, 5.0f, out, obs);
  EXPECT_NEAR(out[1], 0.3, 1e-15);
  EXPECT_FLOAT_EQ(r.reward, -0.004f);
  // The cost uses theta wrapped into [-pi, pi].
  const double s2[4] = {2 * kPi + 0.1, 0.0, 0, 0};
  r = step_from(*env, s2, 0.0f, out, obs);
  EXPECT_NEAR(r.reward, -0.01, 1e-6);
  // The angular velocity is limited to 8.
  const double s3[4] = {1.0, 7.9, 0, 0};
  step_from(*env, s3, 2.0f, out, obs);
  EXPECT_EQ(out[1], 8.0);
  EXPECT_NEAR(out[0], 1.4, 1e-15);
}

TEST(PendulumTest, SuccessNeedsTheLastTwentyStepsUpright) {
  auto env = make_pendulum({});
  double out[4];
  float obs[3];
  // 19 upright steps so far; the final step (t = 200) makes 20.
  const double held[4] = {0.0, 0.0, 199, 19};
  StepResult r = step_from(*env, held, 0.0f, out, obs);
  EXPECT_EQ(r.end_flags, LFD_END_TRUNCATED | LFD_END_SUCCESS);
  const double short_run[4] = {0.0, 0.0, 199, 18};
  r = step_from(*env, short_run, 0.0f, out, obs);
  EXPECT_EQ(r.end_flags, LFD_END_TRUNCATED);
  // Leaving the 0.2 rad band resets the run.
  const double leaving[4] = {0.19, 3.0, 150, 100};
  step_from(*env, leaving, 0.0f, out, obs);
  EXPECT_EQ(out[3], 0.0);
  const double entering[4] = {-0.25, 2.0, 10, 0};
  step_from(*env, entering, 0.0f, out, obs);
  EXPECT_EQ(out[3], 1.0);
}

TEST(PendulumTest, NoTerminationBeforeTheHorizon) {
  auto env = make_pendulum({{"horizon", "50"}});
  float obs[3];
  const float zero[1] = {0.0f};
  env->reset(2, obs);
  for (int t = 1; t < 50; ++t) ASSERT_EQ(env->step(zero, obs).end_flags, 0u) << t;
  EXPECT_NE(env->step(zero, obs).end_flags & LFD_END_TRUNCATED, 0u);
  EXPECT_FALSE(env->episode_active());
}

TEST(PendulumTest, ScriptedTrajectoryMatchesTheRecurrence) {
  auto env = make_pendulum({});
  float obs[3];
  env->reset(77, obs);
  double s[4];
  env->get_state(s);
  double th = s[0], thdot = s[1], ret = 0.0, expected_ret = 0.0;
  for (int t = 0; t < 200; ++t) {
    const double u = std::sin(0.1 * t) * 2.5;  // exceeds the limit sometimes
    const double uc = std::fmax(-2.0, std::fmin(2.0, static_cast<double>(static_cast<float>(u))));
    const double thn = std::remainder(th, 2 * kPi);
    expected_ret -= thn * thn + 0.1 * thdot * thdot + 0.001 * uc * uc;
    thdot = std::fmax(-8.0, std::fmin(8.0, thdot + (15.0 * std::sin(th) + 3.0 * uc) * 0.05));
    th += thdot * 0.05;
    const float act[1] = {static_cast<float>(u)};
    const StepResult r = env->step(act, obs);
    ret += r.reward;
    ASSERT_NEAR(obs[0], std::cos(th), 1e-6) << t;
    ASSERT_NEAR(obs[1], std::sin(th), 1e-6) << t;
    ASSERT_NEAR(obs[2], thdot, 1e-5) << t;
  }
  EXPECT_NEAR(ret, expected_ret, 1e-3);
}

TEST(PendulumTest, ExpertSwingsUpAndNoiseHurts) {
  auto env = make_pendulum({});
  const envtest::Summary clean = evaluate_expert(*env, 100, 0.0);
  EXPECT_GE(clean.success_rate, 0.9);
  EXPECT_GT(clean.mean_return, -200.0);
  const envtest::Summary mild = evaluate_expert(*env, 100, 0.3);
  EXPECT_GE(mild.success_rate, 0.9);
  const envtest::Summary noisy = evaluate_expert(*env, 100, 1.0);
  EXPECT_LT(noisy.success_rate, 0.7);
  EXPECT_LT(noisy.mean_return, clean.mean_return - 100.0);
}

TEST(PendulumTest, StateRoundTrip) {
  auto env = make_pendulum({});
  envtest::expect_state_round_trip(*env, 8, 40, 150, 0.3);
}

TEST(PendulumTest, SetStateRejectsOutOfRangeValues) {
  auto env = make_pendulum({});
  float obs[3];
  const double fast[4] = {0, 9, 0, 0};
  EXPECT_LFD_ERROR(env->set_state(fast, obs), LFD_E_INVALID_ARGUMENT,
                   "state[1] (angular velocity)");
  const double bad_t[4] = {0, 0, -1, 0};
  EXPECT_LFD_ERROR(env->set_state(bad_t, obs), LFD_E_INVALID_ARGUMENT, "state[2] (step counter)");
  const double bad_run[4] = {0, 0, 0, 0.5};
  EXPECT_LFD_ERROR(env->set_state(bad_run, obs), LFD_E_INVALID_ARGUMENT,
                   "state[3] (upright steps)");
}

}  // namespace
}  // namespace lfd
