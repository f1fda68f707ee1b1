#include "world_bodies.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <cmath>

#include "adapter_error.h"

namespace lfd_bullet {

namespace {

constexpr uint32_t kBodyState = 18;  // pos 3, rotation matrix 9, linvel 3, angvel 3
constexpr uint32_t kBaseState = 13;  // pos 3, quat 4, linvel 3, angvel 3

bool is_dynamic(const btCollisionObject* obj) {
  return !obj->isStaticOrKinematicObject() && btRigidBody::upcast(obj) != nullptr &&
         obj->getInternalType() == btCollisionObject::CO_RIGID_BODY;
}

bool finite_within(const btVector3& v, double bound) {
  for (int i = 0; i < 3; ++i) {
    const double x = v[i];
    if (!std::isfinite(x) || std::fabs(x) > bound) return false;
  }
  return true;
}

bool finite(const btMatrix3x3& m) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(m[r][c])) return false;
  return true;
}

bool finite(const btQuaternion& q) {
  return std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()) &&
         std::isfinite(q.w());
}

void put3(const btVector3& v, double*& out) {
  *out++ = v.x();
  *out++ = v.y();
  *out++ = v.z();
}

void put4(const btQuaternion& q, double*& out) {
  *out++ = q.x();
  *out++ = q.y();
  *out++ = q.z();
  *out++ = q.w();
}

btVector3 take3(const double*& in) {
  const btVector3 v(static_cast<btScalar>(in[0]), static_cast<btScalar>(in[1]),
                    static_cast<btScalar>(in[2]));
  in += 3;
  return v;
}

void put_basis(const btMatrix3x3& m, double*& out) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) *out++ = m[r][c];
}

// A rotation matrix, row-major, kept bit for bit when it is one already
// (what get() wrote), else re-orthonormalized through its quaternion.
btMatrix3x3 take_basis(const double*& in, size_t index) {
  btMatrix3x3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[r][c] = static_cast<btScalar>(in[r * 3 + c]);
  in += 9;
  double err = 0;
  const btMatrix3x3 p = m * m.transpose();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) err = std::max(err, std::fabs(p[r][c] - (r == c ? 1.0 : 0.0)));
  if (err > 0.05 || m.determinant() < 0)
    lfd_adapter::raise(LFD_E_INVALID_ARGUMENT,
                       "state: the rotation matrix of rigid body %zu is not a rotation "
                       "(|R R^T - I| = %g)",
                       index, err);
  if (err > 1e-5) {
    btQuaternion q;
    m.getRotation(q);
    m.setRotation(q.normalized());
  }
  return m;
}

// A unit quaternion, kept as is when its length is 1 to float precision.
btQuaternion take_rotation(const double*& in, size_t index) {
  const double n = std::sqrt(in[0] * in[0] + in[1] * in[1] + in[2] * in[2] + in[3] * in[3]);
  if (!(n > 1e-9))
    lfd_adapter::raise(LFD_E_INVALID_ARGUMENT,
                       "state: the base quaternion of multibody %zu has zero length", index);
  const double s = std::fabs(n - 1.0) < 1e-6 ? 1.0 : 1.0 / n;
  const btQuaternion q(static_cast<btScalar>(in[0] * s), static_cast<btScalar>(in[1] * s),
                       static_cast<btScalar>(in[2] * s), static_cast<btScalar>(in[3] * s));
  in += 4;
  return q;
}

}  // namespace

btMultiBodyDynamicsWorld* as_multibody_world(btDiscreteDynamicsWorld* world) {
  return dynamic_cast<btMultiBodyDynamicsWorld*>(world);
}

WorldBodies::WorldBodies(btDiscreteDynamicsWorld* world) : world_(world) {
  const btCollisionObjectArray& objs = world->getCollisionObjectArray();
  for (int i = 0; i < objs.size(); ++i)
    if (is_dynamic(objs[i])) rigid_.push_back(btRigidBody::upcast(objs[i]));
  state_dim_ = kBodyState * static_cast<uint32_t>(rigid_.size());
  if (btMultiBodyDynamicsWorld* mw = as_multibody_world(world)) {
    for (int i = 0; i < mw->getNumMultibodies(); ++i) {
      btMultiBody* mb = mw->getMultiBody(i);
      multi_.push_back(mb);
      if (!mb->hasFixedBase()) state_dim_ += kBaseState;
      state_dim_ += static_cast<uint32_t>(mb->getNumPosVars() + mb->getNumDofs());
    }
  }
}

void WorldBodies::get(double* out) const {
  for (const btRigidBody* b : rigid_) {
    const btTransform& t = b->getWorldTransform();
    put3(t.getOrigin(), out);
    put_basis(t.getBasis(), out);
    put3(b->getLinearVelocity(), out);
    put3(b->getAngularVelocity(), out);
  }
  for (const btMultiBody* mb : multi_) {
    if (!mb->hasFixedBase()) {
      put3(mb->getBasePos(), out);
      put4(mb->getWorldToBaseRot().inverse(), out);
      put3(mb->getBaseVel(), out);
      put3(mb->getBaseOmega(), out);
    }
    for (int l = 0; l < mb->getNumLinks(); ++l) {
      const btScalar* q = mb->getJointPosMultiDof(l);
      for (int k = 0; k < mb->getLink(l).m_posVarCount; ++k) *out++ = q[k];
    }
    for (int l = 0; l < mb->getNumLinks(); ++l) {
      const btScalar* qd = mb->getJointVelMultiDof(l);
      for (int k = 0; k < mb->getLink(l).m_dofCount; ++k) *out++ = qd[k];
    }
  }
}

int64_t WorldBodies::rigid_offset(const btRigidBody* b) const {
  for (size_t i = 0; i < rigid_.size(); ++i)
    if (rigid_[i] == b) return static_cast<int64_t>(kBodyState * i);
  return -1;
}

int64_t WorldBodies::joint_offset(const btMultiBody* target, int link, bool velocity) const {
  int64_t off = static_cast<int64_t>(kBodyState * rigid_.size());
  for (const btMultiBody* mb : multi_) {
    if (!mb->hasFixedBase()) off += kBaseState;
    if (mb == target) {
      for (int l = 0; l < link; ++l) off += mb->getLink(l).m_posVarCount;
      if (velocity) {
        for (int l = link; l < mb->getNumLinks(); ++l) off += mb->getLink(l).m_posVarCount;
        for (int l = 0; l < link; ++l) off += mb->getLink(l).m_dofCount;
      }
      return off;
    }
    off += mb->getNumPosVars() + mb->getNumDofs();
  }
  return -1;
}

void WorldBodies::clear_contact_caches(btCollisionObject* obj) {
  if (obj == nullptr || obj->getBroadphaseHandle() == nullptr) return;
  world_->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
      obj->getBroadphaseHandle(), world_->getDispatcher());
  world_->updateSingleAabb(obj);
}

void WorldBodies::check(const double* in) const {
  for (size_t i = 0; i < rigid_.size(); ++i) {
    in += 3;
    take_basis(in, i);
    in += 6;
  }
  for (size_t i = 0; i < multi_.size(); ++i) {
    const btMultiBody* mb = multi_[i];
    if (!mb->hasFixedBase()) {
      in += 3;
      take_rotation(in, i);
      in += 6;
    }
    in += mb->getNumPosVars() + mb->getNumDofs();
  }
}

void WorldBodies::set(const double* in) {
  check(in);  // a bad rotation anywhere changes no body
  for (size_t i = 0; i < rigid_.size(); ++i) {
    btRigidBody* b = rigid_[i];
    btTransform t;
    t.setOrigin(take3(in));
    t.setBasis(take_basis(in, i));
    const btVector3 v = take3(in);
    const btVector3 w = take3(in);
    b->setWorldTransform(t);
    b->setInterpolationWorldTransform(t);
    if (b->getMotionState() != nullptr) b->getMotionState()->setWorldTransform(t);
    b->setLinearVelocity(v);
    b->setAngularVelocity(w);
    b->setInterpolationLinearVelocity(v);
    b->setInterpolationAngularVelocity(w);
    b->clearForces();
    b->activate(true);
    clear_contact_caches(b);
  }
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  for (size_t i = 0; i < multi_.size(); ++i) {
    btMultiBody* mb = multi_[i];
    if (!mb->hasFixedBase()) {
      mb->setBasePos(take3(in));
      mb->setWorldToBaseRot(take_rotation(in, i).inverse());
      mb->setBaseVel(take3(in));
      mb->setBaseOmega(take3(in));
    }
    for (int l = 0; l < mb->getNumLinks(); ++l) {
      btScalar q[7];
      const int n = mb->getLink(l).m_posVarCount;
      for (int k = 0; k < n && k < 7; ++k) q[k] = static_cast<btScalar>(*in++);
      mb->setJointPosMultiDof(l, q);
    }
    for (int l = 0; l < mb->getNumLinks(); ++l) {
      btScalar qd[6];
      const int n = mb->getLink(l).m_dofCount;
      for (int k = 0; k < n && k < 6; ++k) qd[k] = static_cast<btScalar>(*in++);
      mb->setJointVelMultiDof(l, qd);
    }
    mb->clearForcesAndTorques();
    mb->clearConstraintForces();
    mb->wakeUp();
    world_to_local.resize(mb->getNumLinks() + 1);
    local_origin.resize(mb->getNumLinks() + 1);
    mb->forwardKinematics(world_to_local, local_origin);
    mb->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
    clear_contact_caches(mb->getBaseCollider());
    for (int l = 0; l < mb->getNumLinks(); ++l) clear_contact_caches(mb->getLink(l).m_collider);
  }
  world_->getConstraintSolver()->reset();
}

bool WorldBodies::healthy(double max_position, double max_velocity) const {
  for (const btRigidBody* b : rigid_) {
    const btTransform& t = b->getWorldTransform();
    if (!finite_within(t.getOrigin(), max_position) || !finite(t.getBasis()) ||
        !finite_within(b->getLinearVelocity(), max_velocity) ||
        !finite_within(b->getAngularVelocity(), max_velocity))
      return false;
  }
  for (const btMultiBody* mb : multi_) {
    // A fixed base does not move (nothing integrates it).
    if (!mb->hasFixedBase() &&
        (!finite_within(mb->getBasePos(), max_position) || !finite(mb->getWorldToBaseRot()) ||
         !finite_within(mb->getBaseVel(), max_velocity) ||
         !finite_within(mb->getBaseOmega(), max_velocity)))
      return false;
    for (int l = 0; l < mb->getNumLinks(); ++l) {
      const btMultibodyLink& link = mb->getLink(l);
      const btScalar* q = mb->getJointPosMultiDof(l);
      const bool linear = link.m_jointType == btMultibodyLink::ePrismatic;
      for (int k = 0; k < link.m_posVarCount; ++k) {
        const double x = q[k];
        // A revolute angle may wind up; only a distance has a bound.
        if (!std::isfinite(x) || (linear && std::fabs(x) > max_position)) return false;
      }
      const btScalar* qd = mb->getJointVelMultiDof(l);
      for (int k = 0; k < link.m_dofCount; ++k) {
        const double v = qd[k];
        if (!std::isfinite(v) || std::fabs(v) > max_velocity) return false;
      }
    }
  }
  return true;
}

}  // namespace lfd_bullet
