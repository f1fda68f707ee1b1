// Helpers shared by the Bullet adapter tests: build a task with options,
// roll out episodes with a policy.
#ifndef LFD_TESTS_BULLET_BULLET_TEST_UTIL_H_
#define LFD_TESTS_BULLET_BULLET_TEST_UTIL_H_

#include <btBulletDynamicsCommon.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "adapter_error.h"
#include "adapter_rng.h"
#include "bt_tasks.h"

namespace lfd_bullet_test {

// A host's world: a ground plane (object 0), a ball (object 1, user index
// 42) and a pendulum bob (object 2) on a hinge to the world (constraint 0).
struct HostWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btStaticPlaneShape plane{btVector3(0, 0, 1), 0};
  btSphereShape sphere{0.1f};
  std::unique_ptr<btRigidBody> ground, ball, bob;
  std::unique_ptr<btHingeConstraint> hinge;

  HostWorld() {
    world.setGravity(btVector3(0, 0, -9.81f));
    ground = std::make_unique<btRigidBody>(0.0f, nullptr, &plane);
    btVector3 inertia;
    sphere.calculateLocalInertia(1.0f, inertia);
    ball = std::make_unique<btRigidBody>(1.0f, nullptr, &sphere, inertia);
    bob = std::make_unique<btRigidBody>(1.0f, nullptr, &sphere, inertia);
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(0, 0, 0.1f));
    ball->setWorldTransform(t);
    ball->setUserIndex(42);
    t.setOrigin(btVector3(5, 0, 1.5f));
    bob->setWorldTransform(t);
    world.addRigidBody(ground.get());
    world.addRigidBody(ball.get());
    world.addRigidBody(bob.get());
    // The bob hangs 0.5 m below a pivot at (5, 0, 2), swinging about y.
    hinge = std::make_unique<btHingeConstraint>(*bob, btVector3(0, 0, 0.5f), btVector3(0, 1, 0));
    world.addConstraint(hinge.get());
  }
  ~HostWorld() {
    world.removeConstraint(hinge.get());
    world.removeRigidBody(bob.get());
    world.removeRigidBody(ball.get());
    world.removeRigidBody(ground.get());
  }
};

inline std::unique_ptr<lfd_bullet::BtTask> make(
    const std::string& name, const std::map<std::string, std::string>& options = {}) {
  lfd_adapter::Options opts;
  for (const auto& kv : options) opts.set(kv.first, kv.second);
  return lfd_bullet::make_task(name, opts);
}

struct Episode {
  std::vector<std::vector<float>> obs;  // obs[0] after reset, then one per step
  std::vector<std::vector<float>> act;
  std::vector<float> rewards;
  uint32_t end_flags = 0;
  double ret = 0;
};

using Policy = std::function<void(const float* obs, float* act)>;

inline Episode rollout(lfd_bullet::BtTask& task, uint64_t seed, const Policy& policy,
                       uint32_t max_steps = 100000) {
  const auto& s = task.shape();
  Episode e;
  std::vector<float> obs(s.obs_dim), act(s.act_dim);
  task.reset(seed, obs.data());
  e.obs.push_back(obs);
  for (uint32_t k = 0; k < max_steps; ++k) {
    policy(obs.data(), act.data());
    float r = 0;
    uint32_t flags = 0;
    task.step(act.data(), obs.data(), &r, &flags);
    e.act.push_back(act);
    e.obs.push_back(obs);
    e.rewards.push_back(r);
    e.ret += r;
    if (flags != 0) {
      e.end_flags = flags;
      break;
    }
  }
  return e;
}

inline Policy expert(lfd_bullet::BtTask& task) {
  return [&task](const float* obs, float* act) { task.expert_act(obs, act); };
}

inline Policy random_policy(uint64_t seed, uint32_t act_dim) {
  auto rng = std::make_shared<lfd_adapter::Rng>(seed);
  return [rng, act_dim](const float*, float* act) {
    for (uint32_t i = 0; i < act_dim; ++i) act[i] = static_cast<float>(rng->uniform(-1, 1));
  };
}

}  // namespace lfd_bullet_test

#endif  // LFD_TESTS_BULLET_BULLET_TEST_UTIL_H_
