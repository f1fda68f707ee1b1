// A Bullet mapping (bt_mapping.h) resolved against a host's world: the
// bodies, constraints and multibodies its lines name, found once, and the
// runtime that reads and drives them — observation, action, reward,
// termination, held success, goals, start noise. Shared by the attached env
// (which steps the world) and the recorder (which only reads it after the
// host's own steps). It never adds, removes or re-creates anything in the
// world; hinge motors it drove are put back as the host had them when it is
// destroyed.
#ifndef LFD_ADAPTERS_BULLET_BT_WORLD_MAPPING_H_
#define LFD_ADAPTERS_BULLET_BT_WORLD_MAPPING_H_

#include <btBulletDynamicsCommon.h>

#include <cstdint>
#include <string>
#include <vector>

#include "adapter_env.h"
#include "adapter_options.h"
#include "adapter_rng.h"
#include "bt_mapping.h"
#include "world_bodies.h"

class btMultiBody;
class btMultiBodyDynamicsWorld;

namespace lfd_bullet {

// The sim-failure bounds on the host's bodies: the options max_position
// (m) and max_velocity (m/s, rad/s), read the same way by every attached
// path (the env and the recorder).
struct BodyLimits {
  double max_position = kDefaultMaxPosition;
  double max_velocity = kDefaultMaxVelocity;
};
BodyLimits read_body_limits(lfd_adapter::Options& opts);

class WorldMapping {
 public:
  // Resolves every reference of m against the world: LFD_E_FORMAT naming
  // the line for an index out of range, a body of the wrong kind (an
  // action or reset_noise on a static or kinematic body), a joint term
  // outside a btMultiBodyDynamicsWorld. The world must outlive this.
  WorldMapping(btDiscreteDynamicsWorld* world, const Mapping& m);
  ~WorldMapping();  // puts the hinge motors back
  WorldMapping(const WorldMapping&) = delete;
  WorldMapping& operator=(const WorldMapping&) = delete;

  uint32_t obs_dim() const { return obs_dim_; }
  uint32_t act_dim() const { return static_cast<uint32_t>(acts_.size()); }
  const std::vector<lfd_adapter::Field>& fields() const { return fields_; }
  double timestep() const { return timestep_; }
  int substeps() const { return substeps_; }
  uint32_t horizon() const { return horizon_; }
  // The shape the mapping gives an env named `name`: its observation and
  // fields, one action per action line in [-1, 1], and `horizon`.
  lfd_adapter::EnvShape env_shape(const char* name, uint32_t horizon) const;
  // Every dynamic body of the world (state, health check).
  WorldBodies& bodies() { return bodies_; }
  const WorldBodies& bodies() const { return bodies_; }
  lfd_adapter::Goals& goals() { return goals_; }

  // ---- runtime: no allocation ----
  // Drives the mapped bodies with act (before each stepSimulation call;
  // Bullet clears forces after each), waking every body it drives.
  void apply(const float* act);
  void observe(float* obs) const;
  // The reward of the state now for action act.
  double reward(const float* act) const;
  // LFD_END_TERMINATED | LFD_END_SUCCESS (and TERMINATED) once every
  // success line has held on success_hold steps running. Counts the step.
  uint32_t end_flags();
  // A new episode: the success streak restarts.
  void begin_episode() { hold_.reset(); }

  // Adds the reset_noise lines' noise, drawn from rng in line order, to a
  // state of bodies() (in place), then draws the uniform goals.
  void randomize(double* state, lfd_adapter::Rng& rng);

  // The mapping's share of an env state: the success streak when
  // success_hold > 1, then the goals' values.
  uint32_t state_dim() const { return hold_.state_dim() + goals_.state_dim(); }
  void get_state(double* out) const;
  // Checks everything before changing anything.
  void set_state(const double* in);
  void check_state(const double* in) const;

 private:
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
  struct ResolvedTarget {
    Target target;
    btRigidBody* body = nullptr;  // kBody
  };
  struct Reward {
    RewardTerm term;
    btRigidBody* body = nullptr;
    ResolvedTarget to;
  };
  struct Terminate {
    TerminateTerm term;
    btRigidBody* body = nullptr;
  };
  struct Success {
    SuccessTerm term;
    btRigidBody* body = nullptr;
    ResolvedTarget to;
  };
  struct Noise {
    NoiseTerm term;
    int64_t offset = 0;  // into the bodies' state
  };

  btRigidBody* rigid(const BodyRef& ref, int line, bool must_be_dynamic) const;
  btHingeConstraint* hinge(int index, int line) const;
  btMultiBody* joint(int mb, int link, int line) const;
  ResolvedTarget resolve(const Target& t, int line) const;
  double distance(const btRigidBody* b, const ResolvedTarget& to,
                  const lfd_adapter::Axes& axes) const;

  btDiscreteDynamicsWorld* world_;
  btMultiBodyDynamicsWorld* mb_world_;
  double timestep_;
  int substeps_;
  uint32_t horizon_;
  std::vector<Obs> obs_;
  std::vector<Act> acts_;
  std::vector<Reward> rewards_;
  std::vector<Terminate> terms_;
  std::vector<Success> successes_;
  std::vector<Noise> noise_;
  std::vector<lfd_adapter::Field> fields_;
  uint32_t obs_dim_ = 0;
  lfd_adapter::Goals goals_;
  lfd_adapter::SuccessHold hold_;
  WorldBodies bodies_;
};

}  // namespace lfd_bullet

#endif  // LFD_ADAPTERS_BULLET_BT_WORLD_MAPPING_H_
