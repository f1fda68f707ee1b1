// A host (callback) env that copies itself through lfd_env_callbacks.clone:
// an online learner with num_envs > 1 makes its copies with it, drives each
// through the same callbacks with the copy's user pointer, and destroys them
// with the learner; without clone, num_envs > 1 is refused.
#define LFD_EXPERIMENTAL_API
#include <memory>
#include <vector>

#include "capi/capi_test_util.h"

namespace {

// A 1-D point that moves by the action toward 0; each instance counts its steps.
struct Point {
  int id = 0;
  float x = 0.0f;
  int steps = 0;
  bool destroyed = false;
};

struct World {
  std::vector<std::unique_ptr<Point>> points;  // [0] is the host's env
  int fail_clone_after = -1;                   // clone fails once this many copies exist
};
World* g_world = nullptr;

int32_t point_reset(uint64_t seed, float* obs, void* user) {
  Point* p = static_cast<Point*>(user);
  p->x = static_cast<float>(seed % 7) / 7.0f - 0.5f;
  obs[0] = p->x;
  return 0;
}

int32_t point_step(const float* act, float* obs, float* reward, uint32_t* flags, void* user) {
  Point* p = static_cast<Point*>(user);
  p->x += 0.1f * act[0];
  ++p->steps;
  obs[0] = p->x;
  *reward = -std::fabs(p->x);
  *flags = 0;
  return 0;
}

void point_destroy(void* user) { static_cast<Point*>(user)->destroyed = true; }

int32_t point_clone(void* user, void** user_out) {
  if (g_world->fail_clone_after >= 0 &&
      static_cast<int>(g_world->points.size()) > g_world->fail_clone_after)
    return 3;
  g_world->points.push_back(std::make_unique<Point>());
  g_world->points.back()->id = static_cast<int>(g_world->points.size()) - 1;
  *user_out = g_world->points.back().get();
  return 0;
}

lfd_env_callbacks point_callbacks(bool with_clone) {
  lfd_env_callbacks cb{};
  cb.struct_size = sizeof cb;
  cb.obs_dim = 1;
  cb.act_dim = 1;
  cb.action_kind = LFD_SPACE_BOX;
  cb.horizon = 20;
  cb.name = "host:point";
  cb.reset = point_reset;
  cb.step = point_step;
  cb.destroy = point_destroy;
  cb.clone = with_clone ? point_clone : nullptr;
  return cb;
}

lfd_learner* ppo_with_envs(uint32_t num_envs) {
  lfd_config* cfg = nullptr;
  EXPECT_LFD_OK(lfd_config_create(&cfg));
  EXPECT_LFD_OK(lfd_config_set(cfg, "num_envs", std::to_string(num_envs).c_str()));
  EXPECT_LFD_OK(lfd_config_set(cfg, "steps_per_rollout", "16"));
  lfd_learner* l = nullptr;
  EXPECT_LFD_OK(lfd_learner_create("ppo", cfg, &l));
  lfd_config_destroy(cfg);
  return l;
}

TEST(CloneEnv, OnlineLearnerDrivesItsCopiesAndDestroysThem) {
  World world;
  g_world = &world;
  world.points.push_back(std::make_unique<Point>());
  const lfd_env_callbacks cb = point_callbacks(true);
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create_callbacks(&cb, world.points[0].get(), &env));
  lfd_learner* l = ppo_with_envs(3);
  ASSERT_LFD_OK(lfd_learner_set_env(l, env));
  ASSERT_LFD_OK(lfd_learner_train(l, 3 * 16 * 2, nullptr, nullptr));
  ASSERT_EQ(world.points.size(), 3u);  // the host's env and two copies
  for (const auto& p : world.points) {
    EXPECT_EQ(p->steps, 32) << "instance " << p->id;
    EXPECT_FALSE(p->destroyed);
  }
  ASSERT_LFD_OK(lfd_learner_destroy(l));
  EXPECT_FALSE(world.points[0]->destroyed);  // the host's env is the host's
  EXPECT_TRUE(world.points[1]->destroyed);
  EXPECT_TRUE(world.points[2]->destroyed);
  ASSERT_LFD_OK(lfd_env_destroy(env));
  EXPECT_TRUE(world.points[0]->destroyed);
  g_world = nullptr;
}

TEST(CloneEnv, WithoutCloneOrWhenCloneFailsNumEnvsAboveOneIsRefused) {
  World world;
  g_world = &world;
  world.points.push_back(std::make_unique<Point>());
  for (bool with_clone : {false, true}) {
    world.fail_clone_after = with_clone ? 0 : -1;
    const lfd_env_callbacks cb = point_callbacks(with_clone);
    lfd_env* env = nullptr;
    ASSERT_LFD_OK(lfd_env_create_callbacks(&cb, world.points[0].get(), &env));
    lfd_learner* l = ppo_with_envs(2);
    ASSERT_LFD_OK(lfd_learner_set_env(l, env));
    if (with_clone)
      EXPECT_LFD_ERR(lfd_learner_train(l, 64, nullptr, nullptr), LFD_E_CALLBACK, "'clone'");
    else
      EXPECT_LFD_ERR(lfd_learner_train(l, 64, nullptr, nullptr), LFD_E_CONFIG, "clone callback");
    lfd_learner_destroy(l);
    lfd_env_destroy(env);
  }
  g_world = nullptr;
}

}  // namespace
