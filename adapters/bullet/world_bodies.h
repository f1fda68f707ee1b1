// The movable bodies of a Bullet world and their state: every dynamic
// btRigidBody (static and kinematic ones belong to the host or the scene)
// and, in a btMultiBodyDynamicsWorld, every btMultiBody. Used by the tasks
// and by the attached env for get_state/set_state, resets, and the safety
// check that runs after every physics step (Bullet itself reports nothing
// when a body turns NaN or flies off).
#ifndef LFD_ADAPTERS_BULLET_WORLD_BODIES_H_
#define LFD_ADAPTERS_BULLET_WORLD_BODIES_H_

#include <btBulletDynamicsCommon.h>

#include <cstdint>
#include <vector>

class btMultiBody;
class btMultiBodyDynamicsWorld;

namespace lfd_bullet {

// Beyond these a body is a runaway (metres, metres or radians per second).
// Far below the 1e6 m extent at which Bullet's broadphase gives up on an
// object and prints, so the check always fires first.
constexpr double kDefaultMaxPosition = 1e3;
constexpr double kDefaultMaxVelocity = 1e3;

// The world as a multibody world, or NULL (RTTI: a host passes either kind
// through one void*).
btMultiBodyDynamicsWorld* as_multibody_world(btDiscreteDynamicsWorld* world);

class WorldBodies {
 public:
  WorldBodies() = default;
  // Collects the bodies present now, in the world's own order (collision
  // object array, then multibody index). The world must outlive this.
  explicit WorldBodies(btDiscreteDynamicsWorld* world);

  // Per rigid body (18): position (3), rotation matrix row-major (9: what
  // Bullet stores, so set(get()) is exact), linear velocity (3), angular
  // velocity (3). Per multibody: unless its base is fixed, the base's
  // position (3), rotation quaternion x y z w (4: what btMultiBody
  // stores), linear and angular velocity (3 + 3); then joint positions
  // (getNumPosVars) and joint velocities (getNumDofs).
  uint32_t state_dim() const { return state_dim_; }
  void get(double* out) const;
  // Restores a state from get(): poses, velocities, cleared forces, awake,
  // AABBs updated, and the contact caches (persistent manifolds) of these
  // bodies' pairs dropped, so that the same state always gives the same
  // continuation. Throws AdapterError(LFD_E_INVALID_ARGUMENT) for a matrix
  // that is not a rotation or a zero quaternion, before changing any body.
  void set(const double* in);
  // Throws what set() would throw for `in`, changing nothing.
  void check(const double* in) const;

  // False if any body's position, rotation or velocity is non-finite, or a
  // position or velocity is beyond the bounds. Allocation-free.
  bool healthy(double max_position, double max_velocity) const;

  // Where a body's values start in get()'s state: the rigid body b's
  // position (then rotation, velocity, angular velocity at +3, +12, +15),
  // or -1 when b is not a dynamic body of the world.
  int64_t rigid_offset(const btRigidBody* b) const;
  // The first position (velocity = false) or velocity value of a multibody
  // link's joint, or -1 when mb is not one of the world's multibodies.
  int64_t joint_offset(const btMultiBody* mb, int link, bool velocity) const;

  const std::vector<btRigidBody*>& rigid() const { return rigid_; }
  const std::vector<btMultiBody*>& multi() const { return multi_; }

 private:
  void clear_contact_caches(btCollisionObject* obj);

  btDiscreteDynamicsWorld* world_ = nullptr;
  std::vector<btRigidBody*> rigid_;
  std::vector<btMultiBody*> multi_;
  uint32_t state_dim_ = 0;
};

}  // namespace lfd_bullet

#endif  // LFD_ADAPTERS_BULLET_WORLD_BODIES_H_
