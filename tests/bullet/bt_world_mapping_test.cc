// The mapping's goal terms, held success, start noise and sleeping bodies on
// hand-built worlds, through the attached env (lfd_bullet_env_attach) and
// lfd_bullet_env_set_goal.
#include "bt_world_mapping.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bullet/bullet_test_util.h"
#include "lfd/lfd.h"
#include "lfd/lfd_bullet.h"

namespace {

using lfd_bullet_test::HostWorld;

lfd_env* attach(HostWorld& h, const std::string& mapping) {
  lfd_env* env = nullptr;
  EXPECT_EQ(lfd_bullet_env_attach(&h.world, mapping.c_str(), nullptr, &env), LFD_OK)
      << lfd_last_error();
  return env;
}

std::string error() { return lfd_last_error(); }

// The ball rests at (0, 0, 0.1). A constant and a goal are observed; the
// distance term and the success radius look at x and y only.
TEST(WorldMapping, ConstantsGoalsAndDistancesOverChosenAxes) {
  HostWorld h;
  lfd_env* env = attach(h,
                        "const offset 1 2 3\n"
                        "goal target 0.3 0.4\n"
                        "obs obj:1 pos\n"
                        "obs const:offset\n"
                        "obs goal:target aim\n"
                        "action obj:1 force x 1\n"
                        "reward distance obj:1 goal:target 1 xy\n"
                        "reward distance obj:1 0 0 5 10 z\n"
                        "reward distance obj:1 obj:2 0.5\n");
  ASSERT_NE(env, nullptr);
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  EXPECT_EQ(info.obs_dim, 3u + 3u + 2u);
  EXPECT_EQ(info.state_dim, 18u * 2 + 1 + 2);  // bodies, step count, the goal's 2 values
  char name[LFD_NAME_MAX];
  ASSERT_EQ(lfd_env_field(env, 2, name, nullptr, nullptr), LFD_OK);
  EXPECT_STREQ(name, "aim");
  ASSERT_EQ(lfd_env_field(env, 1, name, nullptr, nullptr), LFD_OK);
  EXPECT_STREQ(name, "const:offset");
  float obs[8], r;
  uint32_t flags;
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  EXPECT_EQ(obs[3], 1.0f);
  EXPECT_EQ(obs[5], 3.0f);
  EXPECT_EQ(obs[6], 0.3f);
  EXPECT_EQ(obs[7], 0.4f);
  const float a = 0;
  ASSERT_EQ(lfd_env_step(env, &a, obs, &r, &flags), LFD_OK);
  const double bx = obs[0], by = obs[1], bz = obs[2];
  const btVector3 bob = h.bob->getWorldTransform().getOrigin();
  const double to_bob =
      std::sqrt((bx - bob.x()) * (bx - bob.x()) + (by - bob.y()) * (by - bob.y()) +
                (bz - bob.z()) * (bz - bob.z()));
  const double expect = -std::hypot(bx - 0.3, by - 0.4)  // xy only: z (0.1) ignored
                        - 10 * std::fabs(bz - 5)         // z only
                        - 0.5 * to_bob;                  // body to body, xyz
  EXPECT_NEAR(r, expect, 1e-4);
  // The host sets the goal: the observation it gets back and the next reward use it.
  const double g[2] = {-1, 0};
  float now[8];
  ASSERT_EQ(lfd_bullet_env_set_goal(env, "target", g, 2, now), LFD_OK) << error();
  EXPECT_EQ(now[6], -1.0f);
  EXPECT_EQ(now[0], obs[0]);
  ASSERT_EQ(lfd_env_step(env, &a, obs, &r, &flags), LFD_OK);
  EXPECT_EQ(obs[6], -1.0f);
  EXPECT_NEAR(r, -std::hypot(obs[0] + 1.0, obs[1]) - 10 * std::fabs(obs[2] - 5) - 0.5 * to_bob,
              1e-3);
  // A set goal is part of the state; a plain (not uniform) goal keeps it over a reset.
  std::vector<double> state(info.state_dim);
  ASSERT_EQ(lfd_env_get_state(env, state.data()), LFD_OK);
  EXPECT_EQ(state[37], -1.0);
  EXPECT_EQ(state[38], 0.0);
  ASSERT_EQ(lfd_env_reset(env, 5, obs), LFD_OK);
  EXPECT_EQ(obs[6], -1.0f);
  state[37] = 0.25;
  ASSERT_EQ(lfd_env_set_state(env, state.data(), obs), LFD_OK);
  EXPECT_EQ(obs[6], 0.25f);
  state[38] = NAN;
  EXPECT_EQ(lfd_env_set_state(env, state.data(), obs), LFD_E_NUMERIC);
  EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
}

// success_hold N: SUCCESS on the N-th step running inside the radius, not
// before; leaving the radius starts the count again.
TEST(WorldMapping, SuccessHeldForNSteps) {
  HostWorld h;
  lfd_env* env = attach(h,
                        "goal g 0 0 0.1\n"
                        "obs obj:1 pos\n"
                        "action obj:1 force x 1\n"
                        "success obj:1 goal:g 0.05\n"
                        "success_hold 5\n"
                        "horizon 100\n");
  ASSERT_NE(env, nullptr);
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  EXPECT_EQ(info.state_dim, 18u * 2 + 1 + 1 + 3);  // bodies, count, streak, goal
  float obs[3], r;
  uint32_t flags = 0;
  const float a = 0;
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(lfd_env_step(env, &a, obs, &r, &flags), LFD_OK);
    EXPECT_EQ(flags, 0u) << "step " << k;
  }
  // Away for one step: the streak of 3 is lost.
  const double away[3] = {1, 0, 0.1}, back[3] = {0, 0, 0.1};
  ASSERT_EQ(lfd_bullet_env_set_goal(env, "g", away, 3, nullptr), LFD_OK);
  ASSERT_EQ(lfd_env_step(env, &a, obs, &r, &flags), LFD_OK);
  EXPECT_EQ(flags, 0u);
  ASSERT_EQ(lfd_bullet_env_set_goal(env, "g", back, 3, nullptr), LFD_OK);
  int steps = 0;
  while (flags == 0) {
    ASSERT_EQ(lfd_env_step(env, &a, obs, &r, &flags), LFD_OK);
    ++steps;
  }
  EXPECT_EQ(steps, 5);
  EXPECT_EQ(flags, LFD_END_SUCCESS | LFD_END_TERMINATED);
  // The streak is state: set back to 4 of 5, one more step succeeds.
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  std::vector<double> state(info.state_dim);
  ASSERT_EQ(lfd_env_get_state(env, state.data()), LFD_OK);
  EXPECT_EQ(state[37], 0.0);
  state[37] = 4;
  ASSERT_EQ(lfd_env_set_state(env, state.data(), obs), LFD_OK);
  ASSERT_EQ(lfd_env_step(env, &a, obs, &r, &flags), LFD_OK);
  EXPECT_EQ(flags, LFD_END_SUCCESS | LFD_END_TERMINATED);
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  state[37] = 7;  // more than success_hold: refused, nothing changes
  const btVector3 before = h.ball->getWorldTransform().getOrigin();
  state[0] = 3;  // the ball's x, which must not move either
  EXPECT_EQ(lfd_env_set_state(env, state.data(), obs), LFD_E_CALLBACK);
  EXPECT_NE(error().find("success streak is 7"), std::string::npos) << error();
  EXPECT_EQ(h.ball->getWorldTransform().getOrigin().x(), before.x());
  EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
}

// reset_noise and uniform goals: the same seed gives the same start and
// goal, other seeds others, within the stated ranges; lfd_evaluate's
// episodes differ.
TEST(WorldMapping, SeededStartsAndGoals) {
  HostWorld h;
  lfd_env* env = attach(h,
                        "goal target uniform 0.5 1.0 -0.2 0.2\n"
                        "obs obj:1 pos\n"
                        "obs obj:1 vel\n"
                        "obs goal:target\n"
                        "action obj:1 force x 1\n"
                        "reset_noise obj:1 pos 0.1 xy\n"
                        "reset_noise obj:1 vel 0.3\n"
                        "horizon 5\n");
  ASSERT_NE(env, nullptr);
  float a[8], b[8], c[8];
  ASSERT_EQ(lfd_env_reset(env, 11, a), LFD_OK);
  ASSERT_EQ(lfd_env_reset(env, 12, b), LFD_OK);
  ASSERT_EQ(lfd_env_reset(env, 11, c), LFD_OK);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(a[i], c[i]) << i;
  for (int i : {0, 1, 3, 4, 5, 6, 7}) EXPECT_NE(a[i], b[i]) << i;
  EXPECT_EQ(a[2], 0.1f);  // z has no noise (axes xy)
  for (const float* o : {a, b}) {
    EXPECT_LE(std::fabs(o[0]), 0.1f);
    EXPECT_LE(std::fabs(o[3]), 0.3f);
    EXPECT_GE(o[6], 0.5f);
    EXPECT_LE(o[6], 1.0f);
    EXPECT_LE(std::fabs(o[7]), 0.2f);
  }
  // The start is the world's too: the host sees the noisy ball.
  EXPECT_EQ(h.ball->getWorldTransform().getOrigin().x(), c[0]);
  // The bob has no noise line: untouched.
  EXPECT_EQ(h.bob->getWorldTransform().getOrigin().x(), 5.0f);
  EXPECT_EQ(lfd_env_destroy(env), LFD_OK);

  // Without noise every seed starts alike (the documented old behaviour).
  env = attach(h, "obs obj:1 pos\naction obj:1 force x 1\n");
  ASSERT_NE(env, nullptr);
  float x[3], y[3];
  ASSERT_EQ(lfd_env_reset(env, 1, x), LFD_OK);
  ASSERT_EQ(lfd_env_reset(env, 2, y), LFD_OK);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(x[i], y[i]);
  EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
}

TEST(WorldMapping, NoiseOnAMultibodyJoint) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, 0));
  btMultiBody mb(2, 1.0f, btVector3(1, 1, 1), true, false);
  for (int l = 0; l < 2; ++l)
    mb.setupRevolute(l, 1.0f, btVector3(0.1f, 0.1f, 0.1f), l - 1, btQuaternion::getIdentity(),
                     btVector3(0, 0, 1), btVector3(0.5f, 0, 0), btVector3(0.5f, 0, 0), true);
  mb.finalizeMultiDof();
  world.addMultiBody(&mb);
  {
    lfd_env* env = nullptr;
    ASSERT_EQ(lfd_bullet_env_attach(&world,
                                    "obs joint 0 0 pos\nobs joint 0 1 pos\nobs joint 0 1 vel\n"
                                    "action joint 0 0 1\nreset_noise joint 0 1 pos 0.5\n"
                                    "reset_noise joint 0 1 vel 2\n",
                                    nullptr, &env),
              LFD_OK)
        << error();
    float o1[3], o2[3];
    ASSERT_EQ(lfd_env_reset(env, 1, o1), LFD_OK);
    ASSERT_EQ(lfd_env_reset(env, 2, o2), LFD_OK);
    EXPECT_EQ(o1[0], 0.0f);  // link 0 has no noise
    EXPECT_NE(o1[1], o2[1]);
    EXPECT_LE(std::fabs(o1[1]), 0.5f);
    EXPECT_NE(o1[2], 0.0f);
    EXPECT_LE(std::fabs(o1[2]), 2.0f);
    EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
  }
  world.removeMultiBody(&mb);
}

// A body Bullet has put to sleep still moves when an action drives it: lfd
// wakes every driven body before each physics call. Deactivation settings
// stay the host's.
TEST(WorldMapping, ASleepingDrivenBodyIsWokenAndMoves) {
  HostWorld h;
  lfd_env* env = attach(h, "obs obj:1 pos\naction obj:1 force x 10\n");
  ASSERT_NE(env, nullptr);
  float obs[3], r;
  uint32_t flags;
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  // The host's own loop lets the ball rest until Bullet deactivates it.
  for (int k = 0; k < 2000 && h.ball->isActive(); ++k) h.world.stepSimulation(1.0f / 60, 0);
  ASSERT_FALSE(h.ball->isActive()) << "the ball never fell asleep";
  const float x0 = h.ball->getWorldTransform().getOrigin().x();
  const float push = 1.0f;
  for (int k = 0; k < 5; ++k) ASSERT_EQ(lfd_env_step(env, &push, obs, &r, &flags), LFD_OK);
  EXPECT_GT(obs[0], x0 + 1e-4f);
  EXPECT_TRUE(h.ball->isActive());
  EXPECT_NE(h.ball->getActivationState(), DISABLE_DEACTIVATION);  // not changed by lfd
  EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
}

// The rotation in the state is row-major: state[3 + 3 r + c] = R[r][c],
// R mapping body to world coordinates (its columns are the body's axes).
TEST(WorldMapping, TheStateRotationIsRowMajor) {
  HostWorld h;
  btTransform t = h.ball->getWorldTransform();
  t.setRotation(
      btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(M_PI / 2)));  // 90 deg about z
  h.ball->setWorldTransform(t);
  lfd_env* env = attach(h, "obs obj:1 pos\naction obj:1 force x 1\n");
  ASSERT_NE(env, nullptr);
  float obs[3];
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  std::vector<double> s(18 * 2 + 1);
  ASSERT_EQ(lfd_env_get_state(env, s.data()), LFD_OK);
  // The ball is the first dynamic body: R = [[0,-1,0],[1,0,0],[0,0,1]].
  EXPECT_NEAR(s[3 + 1], -1.0, 1e-6);  // R[0][1]
  EXPECT_NEAR(s[3 + 3], 1.0, 1e-6);   // R[1][0]
  EXPECT_NEAR(s[3 + 8], 1.0, 1e-6);   // R[2][2]
  // The body's x axis (R's first column) points along world y.
  const btVector3 body_x = t.getBasis() * btVector3(1, 0, 0);
  EXPECT_NEAR(body_x.y(), s[3 + 3], 1e-6);
  EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
}

TEST(WorldMapping, SetGoalMisuseIsRefused) {
  HostWorld h;
  lfd_env* env = attach(h, "const c 1\ngoal g 0 0 0\nobs goal:g\naction obj:1 force x 1\n");
  ASSERT_NE(env, nullptr);
  const double g3[3] = {1, 2, 3}, g2[2] = {1, 2}, bad[3] = {0, INFINITY, 0};
  float obs[3] = {7, 7, 7};
  EXPECT_EQ(lfd_bullet_env_set_goal(nullptr, "g", g3, 3, obs), LFD_E_INVALID_HANDLE);
  EXPECT_NE(error().find("'env' is NULL"), std::string::npos) << error();
  EXPECT_EQ(lfd_bullet_env_set_goal(env, "h", g3, 3, obs), LFD_E_NOT_FOUND);
  EXPECT_NE(error().find("its goals: g"), std::string::npos) << error();
  EXPECT_EQ(lfd_bullet_env_set_goal(env, "g", g2, 2, obs), LFD_E_DIMENSION);
  EXPECT_EQ(lfd_bullet_env_set_goal(env, "g", bad, 3, obs), LFD_E_NUMERIC);
  EXPECT_EQ(lfd_bullet_env_set_goal(env, "c", g3, 1, obs), LFD_E_UNSUPPORTED);
  EXPECT_EQ(lfd_bullet_env_set_goal(env, nullptr, g3, 3, obs), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(lfd_bullet_env_set_goal(env, "g", nullptr, 3, obs), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(obs[0], 7.0f);  // no output on error
  // Another kind of env, and a destroyed one.
  lfd_env* task = nullptr;
  ASSERT_EQ(lfd_env_create("builtin:point_reach", nullptr, &task), LFD_OK);
  EXPECT_EQ(lfd_bullet_env_set_goal(task, "g", g3, 3, nullptr), LFD_E_UNSUPPORTED);
  EXPECT_NE(error().find("not made by lfd_bullet_env_attach"), std::string::npos) << error();
  lfd_env_destroy(task);
  lfd_env* cart = nullptr;
  ASSERT_EQ(lfd_bullet_env_create("cartpole", nullptr, &cart), LFD_OK);
  EXPECT_EQ(lfd_bullet_env_set_goal(cart, "g", g3, 3, nullptr), LFD_E_UNSUPPORTED);
  EXPECT_NE(error().find("no mapping goals"), std::string::npos) << error();
  lfd_env_destroy(cart);
  ASSERT_EQ(lfd_bullet_env_set_goal(env, "g", g3, 3, obs), LFD_OK);
  EXPECT_EQ(obs[2], 3.0f);
  ASSERT_EQ(lfd_env_destroy(env), LFD_OK);
  EXPECT_EQ(lfd_bullet_env_set_goal(env, "g", g3, 3, nullptr), LFD_E_INVALID_HANDLE);
  EXPECT_NE(error().find("destroyed"), std::string::npos) << error();
}

}  // namespace
