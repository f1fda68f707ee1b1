// The base of every task of the suite: owns its Bullet world, runs the
// physics of a step (a fixed number of fixed-length stepSimulation calls)
// with the safety check after each one, and keeps the episode's step count
// as part of the state. A task fills in the hooks: initial state, how the
// action drives the bodies, the observation, reward, termination and
// success.
#ifndef LFD_ADAPTERS_BULLET_BT_TASK_H_
#define LFD_ADAPTERS_BULLET_BT_TASK_H_

#include <btBulletDynamicsCommon.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "adapter_env.h"
#include "adapter_options.h"
#include "adapter_rng.h"
#include "world_bodies.h"

class btMultiBody;
class btMultiBodyDynamicsWorld;

namespace lfd_bullet {

// A Bullet world and everything in it, owned; destroyed in reverse order.
class OwnedWorld {
 public:
  // A btMultiBodyDynamicsWorld (with the multibody solver) if multibody,
  // else a btDiscreteDynamicsWorld. Gravity along -z. The collision
  // configuration (Bullet's pool allocators, costly to set up) is shared
  // and must outlive the world.
  OwnedWorld(bool multibody, double gravity, btDefaultCollisionConfiguration* config);
  ~OwnedWorld();
  OwnedWorld(const OwnedWorld&) = delete;
  OwnedWorld& operator=(const OwnedWorld&) = delete;

  btDiscreteDynamicsWorld* world() const { return world_.get(); }
  btMultiBodyDynamicsWorld* multibody_world() const { return mb_world_; }

  // Takes ownership. The shape must outlive the bodies using it (it does:
  // bodies are removed first).
  btCollisionShape* add_shape(btCollisionShape* shape);
  // A rigid body added to the world (mass 0 = static), with friction.
  btRigidBody* add_rigid_body(btCollisionShape* shape, double mass, const btVector3& origin,
                              double friction);
  // Adds a finalized multibody (no sleeping) to the multibody world.
  btMultiBody* add_multibody(btMultiBody* mb);

 private:
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  btMultiBodyDynamicsWorld* mb_world_ = nullptr;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<std::unique_ptr<btMultiBody>> multibodies_;
};

class BtTask : public lfd_adapter::AdapterEnv {
 public:
  const lfd_adapter::EnvShape& shape() const final { return shape_; }
  void reset(uint64_t seed, float* obs) final;
  // After each of the substeps stepSimulation calls, and before the
  // physics after a set_state, every body is checked
  // (WorldBodies::healthy); a failed check
  // restores the state from before the step and ends the episode with
  // LFD_END_TRUNCATED | LFD_END_SIM_FAILURE, reward 0 and the previous
  // (finite) observation. Otherwise evaluate() and observe(). No
  // allocation.
  void step(const float* act, float* obs, float* reward, uint32_t* end_flags) final;
  // State: the bodies (WorldBodies order), the episode's step count, then
  // the task's extra state (goal, ...).
  void get_state(double* state) final;
  void set_state(const double* state, float* obs) final;

  // ---- for the benchmark's raw loop and the tests ----
  // The current world (a task that rebuilds it per episode replaces it on
  // reset and set_state).
  btDiscreteDynamicsWorld* world() const { return world_->world(); }
  double timestep() const { return timestep_; }
  int substeps() const { return substeps_; }
  // What step() does before each stepSimulation call.
  void drive(const float* act) { apply_action(act); }
  uint32_t steps_taken() const { return t_; }

 protected:
  BtTask(bool multibody, double gravity, double timestep, int substeps);

  // The task's constructor fills shape_ (name, obs_dim, act_dim, low, high,
  // horizon, fields, has_expert) and then calls init_shape(), which builds
  // the world (build()), collects the bodies and sets state_dim.
  void init_shape();

  // ---- task hooks ----
  // Adds the task's bodies to a new, empty world and keeps pointers to them.
  virtual void build(OwnedWorld& w) = 0;
  // True for tasks with contacts: the world is then rebuilt from nothing on
  // every reset and set_state, because Bullet's broadphase pair cache and
  // contact manifolds carry history that clearing alone does not remove
  // (the pair order depends on the dynamic tree's shape), and a state must
  // determine its continuation bit for bit.
  virtual bool rebuild_each_episode() const { return false; }
  // Sets the initial state (through bodies_.set or directly on the bodies,
  // then bodies_.set(current) is called for the caches) and samples goals.
  virtual void on_reset(lfd_adapter::Rng& rng) = 0;
  // Applies the action for one stepSimulation call (Bullet clears forces
  // after each call).
  virtual void apply_action(const float* act) = 0;
  // After a normal transition; t_ already counts it. end_flags and reward
  // start at 0.
  virtual void evaluate(const float* act, float* reward, uint32_t* end_flags) = 0;
  virtual void observe(float* obs) const = 0;
  virtual uint32_t extra_state_dim() const { return 0; }
  virtual void get_extra_state(double* out) const {}
  virtual void set_extra_state(const double* in) {}

  // Records an option whose value differs from its default, for the
  // canonical name ("bullet:push?reward=dense"): init_shape() appends them
  // in key order, so creating an env from its name gives the same env.
  void note_option(const std::string& key, double value, double def);
  void note_option(const std::string& key, const std::string& value, const std::string& def);
  void note_option(const std::string& key, bool value, bool def);

  // Re-applies the bodies' current state through WorldBodies::set (drops
  // contact caches; used after on_reset edits the bodies directly).
  void settle_bodies();
  bool at_horizon() const { return shape_.horizon != 0 && t_ >= shape_.horizon; }

  // Kept across rebuilds (the pools hold no physics state); declared
  // before world_, which uses it, so that it is destroyed after.
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<OwnedWorld> world_;
  WorldBodies bodies_;
  lfd_adapter::EnvShape shape_;
  uint32_t t_ = 0;
  double max_position_ = kDefaultMaxPosition;
  double max_velocity_ = kDefaultMaxVelocity;

 private:
  void rebuild();

  std::map<std::string, std::string> nondefault_;
  bool multibody_;
  double gravity_;
  double timestep_;
  int substeps_;
  bool check_state_ = true;        // set_state ran since the last step
  std::vector<double> pre_state_;  // bodies before the current step
  std::vector<float> last_obs_;    // what a failed step reports
};

// Reads the options every task has, in this order: horizon.
uint32_t read_horizon(lfd_adapter::Options& opts, uint32_t def);

}  // namespace lfd_bullet

#endif  // LFD_ADAPTERS_BULLET_BT_TASK_H_
