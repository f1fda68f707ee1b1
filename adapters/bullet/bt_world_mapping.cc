#include "bt_world_mapping.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <cmath>

#include "adapter_error.h"

namespace lfd_bullet {

namespace {

using lfd_adapter::raise;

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

}  // namespace

BodyLimits read_body_limits(lfd_adapter::Options& opts) {
  BodyLimits l;
  l.max_position = opts.get_double("max_position", kDefaultMaxPosition, 1e-3, 1e5,
                                   "a body farther from the origin (m) is a sim failure");
  l.max_velocity = opts.get_double("max_velocity", kDefaultMaxVelocity, 1e-3, 1e5,
                                   "a faster body (m/s, rad/s) is a sim failure");
  return l;
}

lfd_adapter::EnvShape WorldMapping::env_shape(const char* name, uint32_t horizon) const {
  lfd_adapter::EnvShape s;
  s.name = name;
  s.obs_dim = obs_dim();
  s.act_dim = act_dim();
  s.fields = fields();
  s.low.assign(s.act_dim, -1.0f);
  s.high.assign(s.act_dim, 1.0f);
  s.horizon = horizon;
  return s;
}

WorldMapping::WorldMapping(btDiscreteDynamicsWorld* world, const Mapping& m)
    : world_(world),
      mb_world_(as_multibody_world(world)),
      timestep_(m.timestep),
      substeps_(m.substeps),
      horizon_(m.horizon),
      goals_(m.goals),
      hold_(m.hold) {
  bodies_ = WorldBodies(world_);
  for (const ObsTerm& t : m.obs) {
    Obs o;
    o.term = t;
    if (t.quantity == Quantity::kJointPos || t.quantity == Quantity::kJointVel)
      o.mb = joint(t.multibody, t.link, t.line);
    else if (t.quantity != Quantity::kGoal)
      o.body = rigid(t.body, t.line, false);
    const uint32_t n = obs_size(t);
    fields_.push_back({t.name, obs_dim_, n});
    obs_dim_ += n;
    obs_.push_back(o);
  }
  for (const ActionTerm& t : m.actions) {
    Act a;
    a.term = t;
    if (t.kind == ActionKind::kHingeMotor) {
      a.hinge = hinge(t.constraint, t.line);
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
    if (t.kind == RewardKind::kDistance) {
      r.body = rigid(t.body, t.line, false);
      r.to = resolve(t.target, t.line);
    }
    rewards_.push_back(r);
  }
  for (const TerminateTerm& t : m.terminations) terms_.push_back({t, rigid(t.body, t.line, false)});
  for (const SuccessTerm& t : m.successes)
    successes_.push_back({t, rigid(t.body, t.line, false), resolve(t.target, t.line)});
  for (const NoiseTerm& t : m.noise) {
    Noise n;
    n.term = t;
    if (t.kind == NoiseTerm::kJointPos || t.kind == NoiseTerm::kJointVel) {
      n.offset = bodies_.joint_offset(joint(t.multibody, t.link, t.line), t.link,
                                      t.kind == NoiseTerm::kJointVel);
    } else {
      n.offset = bodies_.rigid_offset(rigid(t.body, t.line, true));
      if (t.kind == NoiseTerm::kVel) n.offset += 12;
      if (t.kind == NoiseTerm::kAngVel) n.offset += 15;
    }
    noise_.push_back(n);
  }
  // Everything resolved: only now take over the hinge motors.
  for (Act& a : acts_)
    if (a.hinge != nullptr) {
      a.motor_was_enabled = a.hinge->getEnableAngularMotor();
      a.old_target = a.hinge->getMotorTargetVelocity();
      a.old_impulse = a.hinge->getMaxMotorImpulse();
    }
}

WorldMapping::~WorldMapping() {
  for (Act& a : acts_)
    if (a.hinge != nullptr)
      a.hinge->enableAngularMotor(a.motor_was_enabled, a.old_target, a.old_impulse);
}

btRigidBody* WorldMapping::rigid(const BodyRef& ref, int line, bool must_be_dynamic) const {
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
      raise(LFD_E_FORMAT, "mapping line %d: %s is out of range; the world has %d collision objects",
            line, ref.text.c_str(), objs.size());
    obj = objs[ref.index];
  }
  btRigidBody* b = btRigidBody::upcast(obj);
  if (b == nullptr)
    raise(LFD_E_FORMAT, "mapping line %d: %s is not a btRigidBody", line, ref.text.c_str());
  if (must_be_dynamic && (b->isStaticOrKinematicObject() || bodies_.rigid_offset(b) < 0))
    raise(LFD_E_FORMAT,
          "mapping line %d: %s is static or kinematic; an action or reset_noise needs a dynamic "
          "body",
          line, ref.text.c_str());
  return b;
}

btHingeConstraint* WorldMapping::hinge(int index, int line) const {
  if (index >= world_->getNumConstraints())
    raise(LFD_E_FORMAT, "mapping line %d: constraint %d is out of range; the world has %d", line,
          index, world_->getNumConstraints());
  btTypedConstraint* c = world_->getConstraint(index);
  if (c->getConstraintType() != HINGE_CONSTRAINT_TYPE)
    raise(LFD_E_FORMAT, "mapping line %d: constraint %d is not a btHingeConstraint", line, index);
  return static_cast<btHingeConstraint*>(c);
}

btMultiBody* WorldMapping::joint(int mb, int link, int line) const {
  if (mb_world_ == nullptr)
    raise(LFD_E_FORMAT, "mapping line %d: joint terms need a btMultiBodyDynamicsWorld", line);
  if (mb >= mb_world_->getNumMultibodies())
    raise(LFD_E_FORMAT, "mapping line %d: multibody %d is out of range; the world has %d", line, mb,
          mb_world_->getNumMultibodies());
  btMultiBody* b = mb_world_->getMultiBody(mb);
  if (link >= b->getNumLinks())
    raise(LFD_E_FORMAT, "mapping line %d: link %d is out of range; multibody %d has %d", line, link,
          mb, b->getNumLinks());
  const btMultibodyLink& l = b->getLink(link);
  if (l.m_jointType != btMultibodyLink::eRevolute && l.m_jointType != btMultibodyLink::ePrismatic)
    raise(LFD_E_FORMAT,
          "mapping line %d: link %d of multibody %d is not a revolute or prismatic joint", line,
          link, mb);
  return b;
}

WorldMapping::ResolvedTarget WorldMapping::resolve(const Target& t, int line) const {
  ResolvedTarget r;
  r.target = t;
  if (t.kind == Target::kBody) r.body = rigid(t.body, line, false);
  return r;
}

double WorldMapping::distance(const btRigidBody* b, const ResolvedTarget& to,
                              const lfd_adapter::Axes& axes) const {
  const btVector3& o = b->getWorldTransform().getOrigin();
  double p[3];
  switch (to.target.kind) {
    case Target::kPoint:
      for (int k = 0; k < axes.n; ++k) p[k] = to.target.point[axes.axis[k]];
      break;
    case Target::kGoal:
      goals_.point(static_cast<size_t>(to.target.goal), axes, p);
      break;
    case Target::kBody: {
      const btVector3& q = to.body->getWorldTransform().getOrigin();
      for (int k = 0; k < axes.n; ++k) p[k] = q[axes.axis[k]];
      break;
    }
  }
  double s = 0;
  for (int k = 0; k < axes.n; ++k) {
    const double d = o[axes.axis[k]] - p[k];
    s += d * d;
  }
  return std::sqrt(s);
}

void WorldMapping::apply(const float* act) {
  for (size_t i = 0; i < acts_.size(); ++i) {
    const Act& a = acts_[i];
    const btScalar v = static_cast<btScalar>(a.term.scale * act[i]);
    btVector3 axis(0, 0, 0);
    axis[a.term.axis] = 1;
    // Bullet integrates no sleeping body: every body an action drives is
    // woken before each call, so a driven body never sleeps in an episode.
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

void WorldMapping::observe(float* obs) const {
  float* out = obs;
  for (const Obs& o : obs_) {
    const ObsTerm& t = o.term;
    if (t.quantity == Quantity::kGoal) {
      const double* v = goals_.value(static_cast<size_t>(t.goal));
      for (uint32_t k = 0; k < t.goal_size; ++k) *out++ = static_cast<float>(v[k]);
    } else if (t.quantity == Quantity::kJointPos) {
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
}

double WorldMapping::reward(const float* act) const {
  double r = 0;
  for (const Reward& rt : rewards_) {
    switch (rt.term.kind) {
      case RewardKind::kAlive:
        r += rt.term.weight;
        break;
      case RewardKind::kCtrl: {
        double s = 0;
        for (size_t i = 0; i < acts_.size(); ++i) s += double(act[i]) * act[i];
        r -= rt.term.weight * s;
        break;
      }
      case RewardKind::kDistance:
        r -= rt.term.weight * distance(rt.body, rt.to, rt.term.axes);
        break;
    }
  }
  return r;
}

uint32_t WorldMapping::end_flags() {
  uint32_t flags = 0;
  for (const Terminate& t : terms_) {
    const double v = quantity(t.body, t.term.quantity)[t.term.component];
    if (t.term.below ? v < t.term.value : v > t.term.value) flags |= LFD_END_TERMINATED;
  }
  if (!successes_.empty()) {
    bool all = true;
    for (const Success& s : successes_)
      all = all && distance(s.body, s.to, s.term.axes) < s.term.radius;
    if (hold_.update(all)) flags |= LFD_END_SUCCESS | LFD_END_TERMINATED;
  }
  return flags;
}

void WorldMapping::randomize(double* state, lfd_adapter::Rng& rng) {
  for (const Noise& n : noise_) {
    const double s = n.term.scale;
    if (n.term.kind == NoiseTerm::kJointPos || n.term.kind == NoiseTerm::kJointVel) {
      state[n.offset] += rng.uniform(-s, s);
    } else {
      for (int k = 0; k < n.term.axes.n; ++k)
        state[n.offset + n.term.axes.axis[k]] += rng.uniform(-s, s);
    }
  }
  goals_.sample(rng);
}

void WorldMapping::get_state(double* out) const {
  if (hold_.state_dim() > 0) hold_.get_state(out);
  goals_.get_state(out + hold_.state_dim());
}

void WorldMapping::check_state(const double* in) const {
  lfd_adapter::SuccessHold hold = hold_;
  if (hold.state_dim() > 0) hold.set_state(in);
  lfd_adapter::Goals goals = goals_;
  goals.set_state(in + hold_.state_dim());
}

void WorldMapping::set_state(const double* in) {
  check_state(in);
  if (hold_.state_dim() > 0) hold_.set_state(in);
  goals_.set_state(in + hold_.state_dim());
}

}  // namespace lfd_bullet
