#include "world_bodies.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "adapter_error.h"

namespace {

struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btBoxShape box{btVector3(0.5f, 0.5f, 0.5f)};
  btStaticPlaneShape plane{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground, a, b;

  World() {
    ground = std::make_unique<btRigidBody>(0.0f, nullptr, &plane);
    btVector3 inertia;
    box.calculateLocalInertia(1.0f, inertia);
    a = std::make_unique<btRigidBody>(1.0f, nullptr, &box, inertia);
    b = std::make_unique<btRigidBody>(1.0f, nullptr, &box, inertia);
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(0, 0, 0.5f));
    a->setWorldTransform(t);
    t.setOrigin(btVector3(2, 0, 3));
    b->setWorldTransform(t);
    world.addRigidBody(ground.get());
    world.addRigidBody(a.get());
    world.addRigidBody(b.get());
  }
  ~World() {
    world.removeRigidBody(b.get());
    world.removeRigidBody(a.get());
    world.removeRigidBody(ground.get());
  }
};

TEST(WorldBodies, CollectsDynamicBodiesOnly) {
  World w;
  lfd_bullet::WorldBodies bodies(&w.world);
  EXPECT_EQ(bodies.rigid().size(), 2u);
  EXPECT_EQ(bodies.state_dim(), 36u);
  EXPECT_EQ(lfd_bullet::as_multibody_world(&w.world), nullptr);
}

TEST(WorldBodies, SetThenGetRoundTrips) {
  World w;
  lfd_bullet::WorldBodies bodies(&w.world);
  std::vector<double> s(36), back(36);
  bodies.get(s.data());
  EXPECT_DOUBLE_EQ(s[18 + 0], 2.0);  // b's position
  EXPECT_DOUBLE_EQ(s[18 + 2], 3.0);
  EXPECT_DOUBLE_EQ(s[3], 1.0);  // a's rotation matrix: identity
  EXPECT_DOUBLE_EQ(s[4], 0.0);
  s[12] = 1.5;        // a's linear velocity x
  s[18 + 17] = -2.0;  // b's angular velocity z
  // b turned 90 deg about z: rows (0 -1 0), (1 0 0), (0 0 1).
  const double rot[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) s[18 + 3 + i] = rot[i];
  bodies.set(s.data());
  bodies.get(back.data());
  EXPECT_EQ(back, s);  // exact: Bullet stores the matrix
  EXPECT_FLOAT_EQ(w.a->getLinearVelocity().x(), 1.5f);
  EXPECT_NEAR(w.b->getWorldTransform().getBasis().getColumn(0).y(), 1.0f, 1e-6);
  // A matrix that is not a rotation is refused; a slightly skewed one is
  // re-orthonormalized.
  s[18 + 3] = 2;
  s[0] = 7;  // a's x: a comes first, and must not move when b's rotation is refused
  EXPECT_THROW(bodies.set(s.data()), lfd_adapter::AdapterError);
  EXPECT_FLOAT_EQ(w.a->getWorldTransform().getOrigin().x(), 0.0f);
  s[0] = 0;
  s[18 + 3] = 0.001;
  bodies.set(s.data());
  bodies.get(back.data());
  EXPECT_NEAR(back[18 + 3], 0.0, 1e-3);
}

TEST(WorldBodies, HealthyCatchesNonFiniteAndRunaway) {
  World w;
  lfd_bullet::WorldBodies bodies(&w.world);
  EXPECT_TRUE(bodies.healthy(1e3, 1e3));
  w.a->setLinearVelocity(btVector3(0, 2e3f, 0));
  EXPECT_FALSE(bodies.healthy(1e3, 1e3));
  EXPECT_TRUE(bodies.healthy(1e3, 1e4));
  w.a->setLinearVelocity(btVector3(0, 0, 0));
  w.b->setAngularVelocity(btVector3(std::numeric_limits<float>::quiet_NaN(), 0, 0));
  EXPECT_FALSE(bodies.healthy(1e3, 1e3));
  w.b->setAngularVelocity(btVector3(0, 0, 0));
  btTransform t = w.b->getWorldTransform();
  t.setOrigin(btVector3(0, 5e3f, 0));
  w.b->setWorldTransform(t);
  EXPECT_FALSE(bodies.healthy(1e3, 1e3));
}

}  // namespace
