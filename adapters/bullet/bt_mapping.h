// The "Bullet mapping": a small line-based text that says which bodies of a
// host's world form the observation, how the action drives them, and the
// reward, termination and success terms (grammar in docs/envs/bullet.md).
// Parsing is separate from the world: references are checked against the
// world by the attached env.
#ifndef LFD_ADAPTERS_BULLET_BT_MAPPING_H_
#define LFD_ADAPTERS_BULLET_BT_MAPPING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "adapter_goals.h"

namespace lfd_bullet {

// A body: the index in the world's collision-object array, or the first
// collision object whose user index is `index`.
struct BodyRef {
  bool by_user_index = false;
  int index = -1;
  std::string text;  // as written ("obj:3", "user:7")
};

enum class Quantity { kPos, kQuat, kVel, kAngVel, kJointPos, kJointVel, kGoal };

struct ObsTerm {
  BodyRef body;        // rigid-body terms
  int multibody = -1;  // joint terms: multibody index and link
  int link = -1;
  Quantity quantity = Quantity::kPos;
  int component = -1;  // 0..2 for ".x/.y/.z" (pos, vel, angvel), -1 = all
  int goal = -1;       // kGoal: index in Mapping::goals
  uint32_t goal_size = 0;
  std::string name;    // field name
  int line = 0;
};

// What a distance is measured to: a fixed point, a goal or constant, or
// another body's position.
struct Target {
  enum Kind { kPoint, kGoal, kBody };
  Kind kind = kPoint;
  double point[3] = {0, 0, 0};
  int goal = -1;
  BodyRef body;
};

enum class ActionKind { kForce, kTorque, kVelocity, kHingeMotor, kJointTorque };

struct ActionTerm {
  ActionKind kind = ActionKind::kForce;
  BodyRef body;
  int axis = 0;         // force/torque/velocity: world axis 0..2
  int constraint = -1;  // hinge: index in the world's constraint list
  int multibody = -1;   // joint: multibody index and link
  int link = -1;
  double scale = 1.0;
  double max_impulse = 0;  // hinge motor
  int line = 0;
};

enum class RewardKind { kAlive, kDistance, kCtrl };

struct RewardTerm {
  RewardKind kind = RewardKind::kAlive;
  BodyRef body;            // distance: from this body's position
  Target target;           // to this
  lfd_adapter::Axes axes;  // over these axes
  double weight = 0;       // alive: the value per step
  int line = 0;
};

struct TerminateTerm {
  BodyRef body;
  Quantity quantity = Quantity::kPos;
  int component = 0;
  bool below = true;  // '<' (true) or '>'
  double value = 0;
  int line = 0;
};

struct SuccessTerm {
  BodyRef body;
  Target target;
  lfd_adapter::Axes axes;
  double radius = 0;
  int line = 0;
};

// `reset_noise`: uniform noise U(-scale, scale) added at reset to the start
// state's position, velocity or angular velocity of a body (the axes
// chosen), or to a multibody joint's position or velocity.
struct NoiseTerm {
  enum Kind { kPos, kVel, kAngVel, kJointPos, kJointVel };
  Kind kind = kPos;
  BodyRef body;
  int multibody = -1;
  int link = -1;
  lfd_adapter::Axes axes;
  double scale = 0;
  int line = 0;
};

struct Mapping {
  double timestep = 1.0 / 240.0;
  int substeps = 1;
  uint32_t horizon = 0;
  std::vector<ObsTerm> obs;
  std::vector<ActionTerm> actions;
  std::vector<RewardTerm> rewards;
  std::vector<TerminateTerm> terminations;
  std::vector<SuccessTerm> successes;
  std::vector<NoiseTerm> noise;
  lfd_adapter::Goals goals;        // `const` and `goal` lines
  lfd_adapter::SuccessHold hold;   // `success_hold`
};

// Values in the observation of one term.
uint32_t obs_size(const ObsTerm& t);

// Parses the mapping text. LFD_E_FORMAT naming the line and the token for
// any error; at least one obs and one action line are required.
Mapping parse_mapping(const std::string& text);

}  // namespace lfd_bullet

#endif  // LFD_ADAPTERS_BULLET_BT_MAPPING_H_
