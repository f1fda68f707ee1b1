// lfd_bullet_env_attach on worlds built here, through liblfd's public API.
#include "attached_env.h"

#include <BulletDynamics/Dynamics/btSimpleDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bullet/bullet_test_util.h"
#include "lfd/lfd_bullet.h"

namespace {

using lfd_bullet_test::HostWorld;

const char* kMapping =
    "timestep 0.005\n"
    "substeps 4\n"
    "horizon 300\n"
    "obs obj:1 pos ball_pos\n"
    "obs user:42 vel ball_vel\n"
    "action obj:1 force x 10\n"
    "action user:42 force y 10\n"
    "reward distance obj:1 1 0 0.1 1\n"
    "reward ctrl 0.1\n"
    "reward alive 0.5\n"
    "terminate obj:1 pos.z < -1\n"
    "success obj:1 1 0 0.1 0.1\n";

lfd_env* attach(void* world, const char* mapping, const lfd_config* cfg = nullptr) {
  lfd_env* env = nullptr;
  const lfd_status rc = lfd_bullet_env_attach(world, mapping, cfg, &env);
  EXPECT_EQ(rc, LFD_OK) << lfd_last_error();
  return env;
}

TEST(AttachedEnv, InfoAndFields) {
  HostWorld h;
  lfd_env* env = attach(&h.world, kMapping);
  ASSERT_NE(env, nullptr);
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  EXPECT_EQ(info.obs_dim, 6u);
  EXPECT_EQ(info.act_dim, 2u);
  EXPECT_EQ(info.horizon, 300u);
  EXPECT_EQ(info.state_dim, 18u * 2 + 1);  // ball, bob, step count
  EXPECT_STREQ(info.name, "bullet:attached");
  ASSERT_EQ(info.num_fields, 2u);
  char name[LFD_NAME_MAX];
  uint32_t off, size;
  ASSERT_EQ(lfd_env_field(env, 1, name, &off, &size), LFD_OK);
  EXPECT_STREQ(name, "ball_vel");
  EXPECT_EQ(off, 3u);
  EXPECT_EQ(size, 3u);
  EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
}

// Pushing the ball towards (1, 0): reward recomputed from the observation,
// success when within 0.1 m, and the same episode after a reset.
TEST(AttachedEnv, StepsRewardsSucceedsAndResets) {
  HostWorld h;
  lfd_env* env = attach(&h.world, kMapping);
  ASSERT_NE(env, nullptr);
  float obs[6], first[6];
  ASSERT_EQ(lfd_env_reset(env, 0, first), LFD_OK);
  EXPECT_NEAR(first[2], 0.1f, 1e-4);
  std::vector<std::vector<float>> run1;
  for (int pass = 0; pass < 2; ++pass) {
    ASSERT_EQ(lfd_env_reset(env, 123, obs), LFD_OK);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(obs[i], first[i]);
    uint32_t flags = 0;
    int steps = 0;
    std::vector<std::vector<float>> run;
    while (flags == 0 && steps < 300) {
      // Accelerate, then brake: a P-D controller on x.
      const float a[2] = {std::max(-1.0f, std::min(1.0f, 2.0f * (1.0f - obs[0]) - 1.5f * obs[3])),
                          0.0f};
      float r;
      ASSERT_EQ(lfd_env_step(env, a, obs, &r, &flags), LFD_OK) << lfd_last_error();
      const double d = std::sqrt((obs[0] - 1.0) * (obs[0] - 1.0) + obs[1] * obs[1] +
                                 (obs[2] - 0.1) * (obs[2] - 0.1));
      EXPECT_NEAR(r, 0.5 - d - 0.1 * a[0] * a[0], 1e-4);
      run.push_back(std::vector<float>(obs, obs + 6));
      ++steps;
    }
    EXPECT_EQ(flags, LFD_END_SUCCESS | LFD_END_TERMINATED);
    EXPECT_LT(steps, 300);
    if (pass == 0)
      run1 = run;
    else
      EXPECT_EQ(run, run1);
  }
  EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
}

// lfd never removes anything: after the env is gone the host's world still
// has its bodies and constraint and keeps simulating; the hinge motor lfd
// drove is back to how the host had it.
TEST(AttachedEnv, HostWorldSurvivesTheEnv) {
  HostWorld h;
  lfd_env* env = attach(&h.world, "obs obj:2 pos\naction hinge 0 3 5\n");
  ASSERT_NE(env, nullptr);
  float obs[3], r;
  uint32_t flags;
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  const float a = 1.0f;
  for (int k = 0; k < 50; ++k) ASSERT_EQ(lfd_env_step(env, &a, obs, &r, &flags), LFD_OK);
  EXPECT_TRUE(h.hinge->getEnableAngularMotor());
  EXPECT_NE(obs[0], 5.0f);  // the motor swung the bob
  EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
  EXPECT_FALSE(h.hinge->getEnableAngularMotor());
  EXPECT_EQ(h.world.getNumCollisionObjects(), 3);
  EXPECT_EQ(h.world.getNumConstraints(), 1);
  // The ball, lifted and dropped, falls onto the plane and rests there.
  btTransform t = h.ball->getWorldTransform();
  t.setOrigin(btVector3(0, 0, 1));
  h.ball->setWorldTransform(t);
  h.ball->activate();
  for (int k = 0; k < 240; ++k) h.world.stepSimulation(1.0f / 240, 0);
  EXPECT_NEAR(h.ball->getWorldTransform().getOrigin().z(), 0.1f, 0.01f);
}

TEST(AttachedEnv, RunawayHostBodyIsASimFailure) {
  HostWorld h;
  lfd_env* env = attach(&h.world, kMapping);
  ASSERT_NE(env, nullptr);
  float obs[6], prev[6], r;
  uint32_t flags;
  const float a[2] = {0, 0};
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  ASSERT_EQ(lfd_env_step(env, a, prev, &r, &flags), LFD_OK);
  h.ball->setLinearVelocity(btVector3(std::nanf(""), 0, 0));  // the host breaks it
  ASSERT_EQ(lfd_env_step(env, a, obs, &r, &flags), LFD_OK);
  EXPECT_EQ(flags, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(obs[i], prev[i]);
  EXPECT_EQ(lfd_env_step(env, a, obs, &r, &flags), LFD_E_STATE);
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  EXPECT_TRUE(std::isfinite(h.ball->getLinearVelocity().x()));
  EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
}

TEST(AttachedEnv, MappingErrorsNameTheLine) {
  HostWorld h;
  lfd_env* env = nullptr;
  EXPECT_EQ(
      lfd_bullet_env_attach(&h.world, "obs obj:9 pos\naction obj:1 force x 1\n", nullptr, &env),
      LFD_E_FORMAT);
  EXPECT_NE(std::string(lfd_last_error()).find("line 1"), std::string::npos);
  EXPECT_NE(std::string(lfd_last_error()).find("3 collision objects"), std::string::npos);
  EXPECT_EQ(
      lfd_bullet_env_attach(&h.world, "obs obj:1 pos\naction obj:0 force x 1\n", nullptr, &env),
      LFD_E_FORMAT);
  EXPECT_NE(std::string(lfd_last_error()).find("static"), std::string::npos);
  EXPECT_EQ(lfd_bullet_env_attach(&h.world, "obs obj:1 pos\naction joint 0 0 1\n", nullptr, &env),
            LFD_E_FORMAT);
  EXPECT_NE(std::string(lfd_last_error()).find("btMultiBodyDynamicsWorld"), std::string::npos);
  EXPECT_EQ(
      lfd_bullet_env_attach(&h.world, "obs user:5 pos\naction obj:1 force x 1\n", nullptr, &env),
      LFD_E_FORMAT);
  EXPECT_EQ(lfd_bullet_env_attach(nullptr, kMapping, nullptr, &env), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(lfd_bullet_env_attach(&h.world, nullptr, nullptr, &env), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(env, nullptr);
  lfd_config* cfg = nullptr;
  ASSERT_EQ(lfd_config_create(&cfg), LFD_OK);
  ASSERT_EQ(lfd_config_set(cfg, "speed", "1"), LFD_OK);
  EXPECT_EQ(lfd_bullet_env_attach(&h.world, kMapping, cfg, &env), LFD_E_CONFIG);
  EXPECT_NE(std::string(lfd_last_error()).find("max_velocity"), std::string::npos);
  ASSERT_EQ(lfd_config_destroy(cfg), LFD_OK);
}

TEST(AttachedEnv, OtherWorldKindsAreRefused) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btSimpleDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  lfd_env* env = nullptr;
  EXPECT_EQ(lfd_bullet_env_attach(&world, kMapping, nullptr, &env), LFD_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(lfd_last_error()).find("btDiscreteDynamicsWorld"), std::string::npos);
}

TEST(AttachedEnv, ConfigOverridesHorizon) {
  HostWorld h;
  lfd_config* cfg = nullptr;
  ASSERT_EQ(lfd_config_create(&cfg), LFD_OK);
  ASSERT_EQ(lfd_config_set(cfg, "horizon", "7"), LFD_OK);
  lfd_env* env = attach(&h.world, kMapping, cfg);
  ASSERT_NE(env, nullptr);
  float obs[6], r;
  uint32_t flags = 0;
  const float a[2] = {0, 0};
  ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
  int steps = 0;
  while (flags == 0) {
    ASSERT_EQ(lfd_env_step(env, a, obs, &r, &flags), LFD_OK);
    ++steps;
  }
  EXPECT_EQ(steps, 7);
  EXPECT_EQ(flags, LFD_END_TRUNCATED);
  lfd_env_destroy(env);
  lfd_config_destroy(cfg);
}

// A multibody world: a one-link pendulum driven by joint torque.
TEST(AttachedEnv, MultibodyJointTorque) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, 0));
  btMultiBody mb(1, 1.0f, btVector3(1, 1, 1), true, false);
  mb.setupRevolute(0, 1.0f, btVector3(0.1f, 0.1f, 0.1f), -1, btQuaternion::getIdentity(),
                   btVector3(0, 0, 1), btVector3(0, 0, 0), btVector3(0.5f, 0, 0), true);
  mb.finalizeMultiDof();
  world.addMultiBody(&mb);
  {
    lfd_env* env = attach(&world,
                          "obs joint 0 0 pos angle\nobs joint 0 0 vel\n"
                          "action joint 0 0 1.0\nsubsteps 2\n");
    ASSERT_NE(env, nullptr);
    struct lfd_env_info info = LFD_ENV_INFO_INIT;
    ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
    EXPECT_EQ(info.state_dim, 1u + 1u + 1u);  // q, q_dot, step count
    float obs[2], r;
    uint32_t flags;
    ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
    const float a = 1.0f;
    for (int k = 0; k < 10; ++k) ASSERT_EQ(lfd_env_step(env, &a, obs, &r, &flags), LFD_OK);
    EXPECT_GT(obs[0], 0.0f);
    EXPECT_GT(obs[1], 0.0f);
    double state[3];
    ASSERT_EQ(lfd_env_get_state(env, state), LFD_OK);
    EXPECT_FLOAT_EQ(static_cast<float>(state[0]), obs[0]);
    EXPECT_EQ(state[2], 10.0);
    ASSERT_EQ(lfd_env_reset(env, 0, obs), LFD_OK);
    EXPECT_EQ(obs[0], 0.0f);
    EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
  }
  world.removeMultiBody(&mb);
}

// Every "Example" mapping of docs/envs/bullet.md attaches to the world it
// describes (the ball is collision object 1, user index 42) and runs.
TEST(AttachedEnvDoc, TheExamplesOfTheDocsWork) {
  std::ifstream doc(std::string(LFD_TEST_DATA_DIR) + "/../../docs/envs/bullet.md");
  ASSERT_TRUE(doc.good());
  std::stringstream all;
  all << doc.rdbuf();
  const std::string text = all.str();
  int examples = 0;
  for (size_t at = text.find("Example —"); at != std::string::npos;
       at = text.find("Example —", at + 1)) {
    const size_t open = text.find("```\n", at);
    const size_t close = text.find("```", open + 4);
    ASSERT_NE(close, std::string::npos);
    const std::string mapping = text.substr(open + 4, close - open - 4);
    HostWorld h;
    lfd_env* env = attach(&h.world, mapping.c_str());
    ASSERT_NE(env, nullptr) << mapping;
    struct lfd_env_info info = LFD_ENV_INFO_INIT;
    ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
    std::vector<float> obs(info.obs_dim), act(info.act_dim, 0.5f);
    float r = 0;
    uint32_t flags = 0;
    ASSERT_EQ(lfd_env_reset(env, 1, obs.data()), LFD_OK);
    for (int k = 0; k < 20 && flags == 0; ++k)
      ASSERT_EQ(lfd_env_step(env, act.data(), obs.data(), &r, &flags), LFD_OK) << lfd_last_error();
    EXPECT_EQ(flags & LFD_END_SIM_FAILURE, 0u);
    EXPECT_EQ(lfd_env_destroy(env), LFD_OK);
    ++examples;
  }
  EXPECT_EQ(examples, 2);
}

}  // namespace
