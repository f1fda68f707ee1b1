#include "bt_task.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>

#include "adapter_error.h"

namespace lfd_bullet {

OwnedWorld::OwnedWorld(bool multibody, double gravity, btDefaultCollisionConfiguration* config) {
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config);
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  if (multibody) {
    auto solver = std::make_unique<btMultiBodyConstraintSolver>();
    auto w = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                        solver.get(), config);
    mb_world_ = w.get();
    solver_ = std::move(solver);
    world_ = std::move(w);
  } else {
    solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
    world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                       solver_.get(), config);
  }
  world_->setGravity(btVector3(0, 0, static_cast<btScalar>(-gravity)));
}

OwnedWorld::~OwnedWorld() {
  for (auto& mb : multibodies_) mb_world_->removeMultiBody(mb.get());
  for (auto& b : bodies_) world_->removeRigidBody(b.get());
  world_.reset();
  multibodies_.clear();
  bodies_.clear();
  shapes_.clear();
}

btCollisionShape* OwnedWorld::add_shape(btCollisionShape* shape) {
  shapes_.emplace_back(shape);
  return shape;
}

btRigidBody* OwnedWorld::add_rigid_body(btCollisionShape* shape, double mass,
                                        const btVector3& origin, double friction) {
  btVector3 inertia(0, 0, 0);
  if (mass > 0) shape->calculateLocalInertia(static_cast<btScalar>(mass), inertia);
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass), nullptr, shape,
                                                inertia);
  info.m_startWorldTransform.setIdentity();
  info.m_startWorldTransform.setOrigin(origin);
  info.m_friction = static_cast<btScalar>(friction);
  bodies_.push_back(std::make_unique<btRigidBody>(info));
  btRigidBody* body = bodies_.back().get();
  // Learning episodes must not freeze because a body rested for 2 s.
  body->setActivationState(DISABLE_DEACTIVATION);
  world_->addRigidBody(body);
  return body;
}

btMultiBody* OwnedWorld::add_multibody(btMultiBody* mb) {
  multibodies_.emplace_back(mb);
  mb->setCanSleep(false);
  mb_world_->addMultiBody(mb);
  return mb;
}

BtTask::BtTask(bool multibody, double gravity, double timestep, int substeps)
    : multibody_(multibody), gravity_(gravity), timestep_(timestep), substeps_(substeps) {}

void BtTask::rebuild() {
  world_.reset();
  if (!config_) config_ = std::make_unique<btDefaultCollisionConfiguration>();
  world_ = std::make_unique<OwnedWorld>(multibody_, gravity_, config_.get());
  build(*world_);
  bodies_ = WorldBodies(world_->world());
}

void BtTask::note_option(const std::string& key, double value, double def) {
  if (value != def) nondefault_[key] = lfd_adapter::format("%.15g", value);
}

void BtTask::note_option(const std::string& key, const std::string& value, const std::string& def) {
  if (value != def) nondefault_[key] = value;
}

void BtTask::note_option(const std::string& key, bool value, bool def) {
  if (value != def) nondefault_[key] = value ? "true" : "false";
}

void BtTask::init_shape() {
  std::string query;
  for (const auto& kv : nondefault_)
    query += (query.empty() ? "?" : "&") + kv.first + "=" + kv.second;
  shape_.name += query;
  rebuild();
  shape_.state_dim = bodies_.state_dim() + 1 + extra_state_dim();
  pre_state_.assign(bodies_.state_dim(), 0.0);
  last_obs_.assign(shape_.obs_dim, 0.0f);
  if (shape_.low.empty()) {
    shape_.low.assign(shape_.act_dim, -1.0f);
    shape_.high.assign(shape_.act_dim, 1.0f);
  }
}

void BtTask::settle_bodies() {
  bodies_.get(pre_state_.data());
  bodies_.set(pre_state_.data());
}

void BtTask::reset(uint64_t seed, float* obs) {
  lfd_adapter::Rng rng(seed);
  if (rebuild_each_episode()) rebuild();
  t_ = 0;
  on_reset(rng);
  observe(obs);
  std::copy(obs, obs + shape_.obs_dim, last_obs_.begin());
}

void BtTask::step(const float* act, float* obs, float* reward, uint32_t* end_flags) {
  bodies_.get(pre_state_.data());
  // States from reset are healthy by construction; one from set_state is
  // checked before the physics sees it.
  bool ok = !check_state_ || bodies_.healthy(max_position_, max_velocity_);
  check_state_ = false;
  const btScalar dt = static_cast<btScalar>(timestep_);
  for (int k = 0; ok && k < substeps_; ++k) {
    apply_action(act);
    // maxSubSteps = 0: exactly one internal step of dt per call, with no
    // accumulator that could round to an extra or a missing step.
    world_->world()->stepSimulation(dt, 0, dt);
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
  *reward = 0.0f;
  *end_flags = 0;
  evaluate(act, reward, end_flags);
  if (at_horizon() && !(*end_flags & LFD_END_TERMINATED)) *end_flags |= LFD_END_TRUNCATED;
  observe(obs);
  std::copy(obs, obs + shape_.obs_dim, last_obs_.begin());
}

void BtTask::get_state(double* state) {
  bodies_.get(state);
  state += bodies_.state_dim();
  *state++ = t_;
  get_extra_state(state);
}

void BtTask::set_state(const double* state, float* obs) {
  const double t = state[bodies_.state_dim()];
  if (t < 0 || t > 1e9)
    lfd_adapter::raise(LFD_E_INVALID_ARGUMENT,
                       "%s: state[%u] (the step count) is %g; expected 0..1e9", shape_.name.c_str(),
                       bodies_.state_dim(), t);
  if (rebuild_each_episode()) rebuild();
  bodies_.set(state);
  check_state_ = true;
  t_ = static_cast<uint32_t>(t);
  set_extra_state(state + bodies_.state_dim() + 1);
  observe(obs);
  std::copy(obs, obs + shape_.obs_dim, last_obs_.begin());
}

uint32_t read_horizon(lfd_adapter::Options& opts, uint32_t def) {
  return static_cast<uint32_t>(opts.get_int("horizon", def, 1, 100000, "steps per episode"));
}

}  // namespace lfd_bullet
