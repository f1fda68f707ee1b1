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

namespace lfd_bullet {

// A body: the index in the world's collision-object array, or the first
// collision object whose user index is `index`.
struct BodyRef {
  bool by_user_index = false;
  int index = -1;
  std::string text;  // as written ("obj:3", "user:7")
};

enum class Quantity { kPos, kQuat, kVel, kAngVel, kJointPos, kJointVel };

struct ObsTerm {
  BodyRef body;        // rigid-body terms
  int multibody = -1;  // joint terms: multibody index and link
  int link = -1;
  Quantity quantity = Quantity::kPos;
  int component = -1;  // 0..2 for ".x/.y/.z" (pos, vel, angvel), -1 = all
  std::string name;    // field name
  int line = 0;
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
  BodyRef body;
  double point[3] = {0, 0, 0};
  double weight = 0;  // alive: the value per step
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
  double point[3] = {0, 0, 0};
  double radius = 0;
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
};

// Values in the observation of one term.
uint32_t obs_size(const ObsTerm& t);

// Parses the mapping text. LFD_E_FORMAT naming the line and the token for
// any error; at least one obs and one action line are required.
Mapping parse_mapping(const std::string& text);

}  // namespace lfd_bullet

#endif  // LFD_ADAPTERS_BULLET_BT_MAPPING_H_
