#include "attached_env.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "adapter_error.h"
#include "bt_mapping.h"
#include "world_bodies.h"

namespace lfd_bullet {

namespace {

using lfd_adapter::raise;

// A mapping term resolved against the world.
struct Obs {
  ObsTerm term;
  btRigidBody* body = nullptr;
  btMultiBody* mb = nullptr;
};
struct Act {
  ActionTerm term;
  btRigidBody* body = nullptr;
  btHingeConstraint* hinge = nullptr;
  btMultiBody* mb = nullptr;
  // The hinge motor as the host had it.
  bool motor_was_enabled = false;
  btScalar old_target = 0, old_impulse = 0;
};
struct Reward {
  RewardTerm term;
  btRigidBody* body = nullptr;
};
struct Terminate {
  TerminateTerm term;
  btRigidBody* body = nullptr;
};
struct Success {
  SuccessTerm term;
  btRigidBody* body = nullptr;
};

btVector3 quantity(const btRigidBody* b, Quantity q) {
  switch (q) {
    case Quantity::kVel:
      return b->getLinearVelocity();
    case Quantity::kAngVel:
      return b->getAngularVelocity();
    default:
      return b->getWorldTransform().getOrigin();
  }
}

class AttachedEnv : public lfd_adapter::AdapterEnv {
 public:
  AttachedEnv(btDiscreteDynamicsWorld* world, const Mapping& m, lfd_adapter::Options& opts)
      : world_(world),
        mb_world_(as_multibody_world(world)),
        timestep_(m.timestep),
        substeps_(m.substeps) {
    const uint32_t horizon = static_cast<uint32_t>(opts.get_int(
        "horizon", m.horizon, 0, 100000000, "steps per episode (0 = none; default: mapping)"));
    max_position_ = opts.get_double("max_position", kDefaultMaxPosition, 1e-3, 1e5,
                                    "a body farther from the origin (m) is a sim failure");
    max_velocity_ = opts.get_double("max_velocity", kDefaultMaxVelocity, 1e-3, 1e5,
                                    "a faster body (m/s, rad/s) is a sim failure");
    uint32_t offset = 0;
    for (const ObsTerm& t : m.obs) {
      Obs o;
      o.term = t;
      if (t.quantity == Quantity::kJointPos || t.quantity == Quantity::kJointVel)
        o.mb = joint(t.multibody, t.link, t.line);
      else
        o.body = rigid(t.body, t.line, false);
      const uint32_t n = obs_size(t);
      shape_.fields.push_back({t.name, offset, n});
      offset += n;
      obs_.push_back(o);
    }
    for (const ActionTerm& t : m.actions) {
      Act a;
      a.term = t;
      if (t.kind == ActionKind::kHingeMotor) {
        a.hinge = hinge(t.constraint, t.line);
        a.motor_was_enabled = a.hinge->getEnableAngularMotor();
        a.old_target = a.hinge->getMotorTargetVelocity();
        a.old_impulse = a.hinge->getMaxMotorImpulse();
      } else if (t.kind == ActionKind::kJointTorque) {
        a.mb = joint(t.multibody, t.link, t.line);
      } else {
        a.body = rigid(t.body, t.line, true);
      }
      acts_.push_back(a);
    }
    for (const RewardTerm& t : m.rewards) {
      Reward r;
      r.term = t;
      if (t.kind == RewardKind::kDistance) r.body = rigid(t.body, t.line, false);
      rewards_.push_back(r);
    }
    for (const TerminateTerm& t : m.terminations)
      terms_.push_back({t, rigid(t.body, t.line, false)});
    for (const SuccessTerm& t : m.successes)
      successes_.push_back({t, rigid(t.body, t.line, false)});

    bodies_ = WorldBodies(world_);
    initial_.assign(bodies_.state_dim(), 0.0);
    bodies_.get(initial_.data());
    pre_state_ = initial_;
    shape_.name = "bullet:attached";
    shape_.obs_dim = offset;
    shape_.act_dim = static_cast<uint32_t>(acts_.size());
    shape_.low.assign(shape_.act_dim, -1.0f);
    shape_.high.assign(shape_.act_dim, 1.0f);
    shape_.horizon = horizon;
    shape_.state_dim = bodies_.state_dim() + 1;
    last_obs_.assign(shape_.obs_dim, 0.0f);
  }

  ~AttachedEnv() override {
    for (Act& a : acts_)
      if (a.hinge != nullptr)
        a.hinge->enableAngularMotor(a.motor_was_enabled, a.old_target, a.old_impulse);
  }

  const lfd_adapter::EnvShape& shape() const override { return shape_; }

  // The seed is not used: every episode starts from the state the world
  // had at attach time.
  void reset(uint64_t, float* obs) override {
    bodies_.set(initial_.data());
    t_ = 0;
    observe(obs);
  }

  void step(const float* act, float* obs, float* reward, uint32_t* end_flags) override {
    bodies_.get(pre_state_.data());
    bool ok = bodies_.healthy(max_position_, max_velocity_);
    const btScalar dt = static_cast<btScalar>(timestep_);
    for (int k = 0; ok && k < substeps_; ++k) {
      apply(act);
      world_->stepSimulation(dt, 0, dt);
      ok = bodies_.healthy(max_position_, max_velocity_);
    }
    if (!ok) {
      bodies_.set(pre_state_.data());
      std::copy(last_obs_.begin(), last_obs_.end(), obs);
      *reward = 0.0f;
      *end_flags = LFD_END_TRUNCATED | LFD_END_SIM_FAILURE;
      return;
    }
    ++t_;
    double r = 0;
    for (const Reward& rt : rewards_) {
      switch (rt.term.kind) {
        case RewardKind::kAlive:
          r += rt.term.weight;
          break;
        case RewardKind::kCtrl: {
          double s = 0;
          for (uint32_t i = 0; i < shape_.act_dim; ++i) s += double(act[i]) * act[i];
          r -= rt.term.weight * s;
          break;
        }
        case RewardKind::kDistance:
          r -= rt.term.weight * distance(rt.body, rt.term.point);
          break;
      }
    }
    uint32_t flags = 0;
    for (const Terminate& t : terms_) {
      const double v = quantity(t.body, t.term.quantity)[t.term.component];
      if (t.term.below ? v < t.term.value : v > t.term.value) flags |= LFD_END_TERMINATED;
    }
    if (!successes_.empty()) {
      bool all = true;
      for (const Success& s : successes_)
        all = all && distance(s.body, s.term.point) < s.term.radius;
      if (all) flags |= LFD_END_SUCCESS | LFD_END_TERMINATED;
    }
    if (shape_.horizon != 0 && t_ >= shape_.horizon && !(flags & LFD_END_TERMINATED))
      flags |= LFD_END_TRUNCATED;
    *reward = static_cast<float>(r);
    *end_flags = flags;
    observe(obs);
  }

  // State: every dynamic body of the world (WorldBodies), then the step
  // count.
  void get_state(double* state) override {
    bodies_.get(state);
    state[bodies_.state_dim()] = t_;
  }

  void set_state(const double* state, float* obs) override {
    const double t = state[bodies_.state_dim()];
    if (t < 0 || t > 1e9)
      raise(LFD_E_INVALID_ARGUMENT, "state[%u] (the step count) is %g; expected 0..1e9",
            bodies_.state_dim(), t);
    bodies_.set(state);
    t_ = static_cast<uint32_t>(t);
    observe(obs);
  }

 private:
  btRigidBody* rigid(const BodyRef& ref, int line, bool must_be_dynamic) {
    const btCollisionObjectArray& objs = world_->getCollisionObjectArray();
    btCollisionObject* obj = nullptr;
    if (ref.by_user_index) {
      for (int i = 0; i < objs.size() && obj == nullptr; ++i)
        if (objs[i]->getUserIndex() == ref.index) obj = objs[i];
      if (obj == nullptr)
        raise(LFD_E_FORMAT, "mapping line %d: no collision object has user index %d", line,
              ref.index);
    } else {
      if (ref.index >= objs.size())
        raise(LFD_E_FORMAT,
              "mapping line %d: %s is out of range; the world has %d collision "
              "objects",
              line, ref.text.c_str(), objs.size());
      obj = objs[ref.index];
    }
    btRigidBody* b = btRigidBody::upcast(obj);
    if (b == nullptr)
      raise(LFD_E_FORMAT, "mapping line %d: %s is not a btRigidBody", line, ref.text.c_str());
    if (must_be_dynamic && b->isStaticOrKinematicObject())
      raise(LFD_E_FORMAT,
            "mapping line %d: %s is static or kinematic; an action needs a "
            "dynamic body",
            line, ref.text.c_str());
    return b;
  }

  btHingeConstraint* hinge(int index, int line) {
    if (index >= world_->getNumConstraints())
      raise(LFD_E_FORMAT, "mapping line %d: constraint %d is out of range; the world has %d", line,
            index, world_->getNumConstraints());
    btTypedConstraint* c = world_->getConstraint(index);
    if (c->getConstraintType() != HINGE_CONSTRAINT_TYPE)
      raise(LFD_E_FORMAT, "mapping line %d: constraint %d is not a btHingeConstraint", line, index);
    return static_cast<btHingeConstraint*>(c);
  }

  btMultiBody* joint(int mb, int link, int line) {
    if (mb_world_ == nullptr)
      raise(LFD_E_FORMAT, "mapping line %d: joint terms need a btMultiBodyDynamicsWorld", line);
    if (mb >= mb_world_->getNumMultibodies())
      raise(LFD_E_FORMAT, "mapping line %d: multibody %d is out of range; the world has %d", line,
            mb, mb_world_->getNumMultibodies());
    btMultiBody* b = mb_world_->getMultiBody(mb);
    if (link >= b->getNumLinks())
      raise(LFD_E_FORMAT, "mapping line %d: link %d is out of range; multibody %d has %d", line,
            link, mb, b->getNumLinks());
    const btMultibodyLink& l = b->getLink(link);
    if (l.m_jointType != btMultibodyLink::eRevolute && l.m_jointType != btMultibodyLink::ePrismatic)
      raise(LFD_E_FORMAT,
            "mapping line %d: link %d of multibody %d is not a revolute or "
            "prismatic joint",
            line, link, mb);
    return b;
  }

  static double distance(const btRigidBody* b, const double* p) {
    const btVector3& o = b->getWorldTransform().getOrigin();
    const double dx = o.x() - p[0], dy = o.y() - p[1], dz = o.z() - p[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  }

  void apply(const float* act) {
    for (size_t i = 0; i < acts_.size(); ++i) {
      const Act& a = acts_[i];
      const btScalar v = static_cast<btScalar>(a.term.scale * act[i]);
      btVector3 axis(0, 0, 0);
      axis[a.term.axis] = 1;
      switch (a.term.kind) {
        case ActionKind::kForce:
          a.body->applyCentralForce(axis * v);
          a.body->activate();
          break;
        case ActionKind::kTorque:
          a.body->applyTorque(axis * v);
          a.body->activate();
          break;
        case ActionKind::kVelocity: {
          btVector3 vel = a.body->getLinearVelocity();
          vel[a.term.axis] = v;
          a.body->setLinearVelocity(vel);
          a.body->activate();
          break;
        }
        case ActionKind::kHingeMotor:
          a.hinge->enableAngularMotor(true, v, static_cast<btScalar>(a.term.max_impulse));
          a.hinge->getRigidBodyA().activate();
          a.hinge->getRigidBodyB().activate();
          break;
        case ActionKind::kJointTorque:
          a.mb->addJointTorque(a.term.link, v);
          a.mb->wakeUp();
          break;
      }
    }
  }

  void observe(float* obs) {
    float* out = obs;
    for (const Obs& o : obs_) {
      const ObsTerm& t = o.term;
      if (t.quantity == Quantity::kJointPos) {
        *out++ = static_cast<float>(o.mb->getJointPos(t.link));
      } else if (t.quantity == Quantity::kJointVel) {
        *out++ = static_cast<float>(o.mb->getJointVel(t.link));
      } else if (t.quantity == Quantity::kQuat) {
        const btQuaternion q = o.body->getWorldTransform().getRotation();
        *out++ = static_cast<float>(q.x());
        *out++ = static_cast<float>(q.y());
        *out++ = static_cast<float>(q.z());
        *out++ = static_cast<float>(q.w());
      } else {
        const btVector3 v = quantity(o.body, t.quantity);
        if (t.component >= 0) {
          *out++ = static_cast<float>(v[t.component]);
        } else {
          for (int k = 0; k < 3; ++k) *out++ = static_cast<float>(v[k]);
        }
      }
    }
    std::copy(obs, obs + shape_.obs_dim, last_obs_.begin());
  }

  btDiscreteDynamicsWorld* world_;
  btMultiBodyDynamicsWorld* mb_world_;
  double timestep_;
  int substeps_;
  double max_position_ = kDefaultMaxPosition;
  double max_velocity_ = kDefaultMaxVelocity;
  std::vector<Obs> obs_;
  std::vector<Act> acts_;
  std::vector<Reward> rewards_;
  std::vector<Terminate> terms_;
  std::vector<Success> successes_;
  WorldBodies bodies_;
  std::vector<double> initial_, pre_state_;
  std::vector<float> last_obs_;
  lfd_adapter::EnvShape shape_;
  uint32_t t_ = 0;
};

}  // namespace

std::unique_ptr<lfd_adapter::AdapterEnv> make_attached_env(btDiscreteDynamicsWorld* world,
                                                           const std::string& mapping,
                                                           lfd_adapter::Options& opts) {
  const Mapping m = parse_mapping(mapping);
  return std::make_unique<AttachedEnv>(world, m, opts);
}

}  // namespace lfd_bullet
