#include "goal_tasks.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "adapter_error.h"
#include "mj_env.h"
#include "mj_tasks.h"

namespace lfd_mujoco {

namespace {

using lfd_adapter::Field;
using lfd_adapter::Options;
using lfd_adapter::raise;
using lfd_adapter::Rng;

enum class GoalKind { kReach, kPush, kPickAndPlace };

// Geometry shared by the three models (keep in step with models/goal_*.xml).
constexpr double kTableTop = 0.4;
constexpr double kObjectHalf = 0.025;                     // 5 cm cube
constexpr double kObjectRestZ = kTableTop + kObjectHalf;  // Fetch's height_offset
constexpr double kStartX = 1.34;
constexpr double kStartY = 0.75;
// Fetch's action scale: one unit of action moves the gripper target 5 cm.
constexpr double kActionScale = 0.05;
// Finger opening per finger at action +1 (fully open); -1 closes.
constexpr double kFingerOpen = 0.05;
// The mocap target stays in this box (the table, 5 cm wider, from just
// above its top: the fingers never drive into it) and within kMaxLead of
// the gripper on each axis, so pushing against an obstacle cannot wind the
// weld up without bound.
constexpr double kWorkLow[3] = {1.0, 0.35, kTableTop + 0.027};
constexpr double kWorkHigh[3] = {1.6, 1.15, 0.90};
constexpr double kMaxLead = 0.06;
// Fetch's object placement: at least this far (xy) from the gripper start.
constexpr double kMinObjectDistance = 0.1;
// Fetch's in-the-air goals: with probability 0.5 up to this height above the table.
constexpr double kAirProbability = 0.5;
constexpr double kAirHeight = 0.45;
constexpr int kFrameSkip = 20;  // 20 x 0.002 s = 0.04 s per step

const char* task_name(GoalKind k) {
  switch (k) {
    case GoalKind::kReach:
      return "reach";
    case GoalKind::kPush:
      return "push";
    case GoalKind::kPickAndPlace:
      return "pick_and_place";
  }
  return "?";
}

const char* model_file(GoalKind k) {
  switch (k) {
    case GoalKind::kReach:
      return "goal_reach.xml";
    case GoalKind::kPush:
      return "goal_push.xml";
    case GoalKind::kPickAndPlace:
      return "goal_pick_and_place.xml";
  }
  return "?";
}

// Gripper start height: Fetch starts Push low (gripper_extra_height 0) and
// Reach / PickAndPlace 0.2 higher.
double start_z(GoalKind k) {
  return k == GoalKind::kPush ? kObjectRestZ + 0.1 : kObjectRestZ + 0.2;
}

struct Settings {
  bool dense = false;
  double threshold = 0.05;
  uint32_t horizon = 50;
  bool end_on_success = false;
  double target_range = 0.15;
  double obj_range = 0.15;
};

// Reads the options, always the same getters in the same order for a task.
Settings read_settings(GoalKind kind, Options& opts) {
  Settings s;
  s.dense = opts.get_choice("reward", "sparse", {"sparse", "dense"},
                            "sparse: -1 unless within distance_threshold, else 0; "
                            "dense: minus the distance to the goal") == "dense";
  s.threshold = opts.get_double("distance_threshold", 0.05, 1e-4, 1.0,
                                "success distance between achieved and desired goal (m)");
  s.horizon = static_cast<uint32_t>(
      opts.get_int("horizon", 50, 1, 100000, "steps per episode (the last is truncated)"));
  s.end_on_success =
      opts.get_bool("end_on_success", false, "end the episode (terminated + success) on success");
  s.target_range = opts.get_double("target_range", 0.15, 0.0, 0.2,
                                   "goal offset range (m, each axis) around the gripper start");
  if (kind != GoalKind::kReach) {
    s.obj_range = opts.get_double("obj_range", 0.15, 0.11, 0.2,
                                  "object offset range (m, x and y) around the gripper start");
  }
  return s;
}

double clampd(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }
float clampf(float v) { return std::min(1.0f, std::max(-1.0f, v)); }

int require_id(const mjModel* m, int type, const char* name, const char* file) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) raise(LFD_E_FORMAT, "model %s has no element named '%s'", file, name);
  return id;
}

// Observation offsets, per task (Fetch's order; reach has no object fields).
struct Layout {
  uint32_t grip_pos = 0, object_pos = 0, object_rel_pos = 0, gripper_state = 0, object_rot = 0,
           object_velp = 0, object_velr = 0, grip_velp = 0, gripper_vel = 0, desired_goal = 0,
           achieved_goal = 0, dim = 0;
};

Layout make_layout(bool has_object, std::vector<Field>* fields) {
  Layout l;
  uint32_t at = 0;
  auto add = [&](const char* name, uint32_t size) {
    fields->push_back(Field{name, at, size});
    const uint32_t off = at;
    at += size;
    return off;
  };
  l.grip_pos = add("grip_pos", 3);
  if (has_object) {
    l.object_pos = add("object_pos", 3);
    l.object_rel_pos = add("object_rel_pos", 3);
  }
  l.gripper_state = add("gripper_state", 2);
  if (has_object) {
    l.object_rot = add("object_rot", 3);
    l.object_velp = add("object_velp", 3);
    l.object_velr = add("object_velr", 3);
  }
  l.grip_velp = add("grip_velp", 3);
  l.gripper_vel = add("gripper_vel", 2);
  l.desired_goal = add("desired_goal", 3);
  l.achieved_goal = add("achieved_goal", 3);
  l.dim = at;
  return l;
}

class GoalEnv final : public MjEnv {
 public:
  GoalEnv(GoalKind kind, const Settings& s)
      : MjEnv(load_embedded_model(model_file(kind)), nullptr, true, kFrameSkip),
        kind_(kind),
        s_(s),
        has_object_(kind != GoalKind::kReach),
        block_gripper_(kind != GoalKind::kPickAndPlace) {
    const char* file = model_file(kind);
    const int mocap_body = require_id(m_, mjOBJ_BODY, "mocap", file);
    mocap_ = m_->body_mocapid[mocap_body];
    if (mocap_ < 0) raise(LFD_E_FORMAT, "model %s: body 'mocap' is not a mocap body", file);
    const char* grip_joints[3] = {"grip_x", "grip_y", "grip_z"};
    const int gripper_body = require_id(m_, mjOBJ_BODY, "gripper", file);
    for (int k = 0; k < 3; ++k) {
      const int j = require_id(m_, mjOBJ_JOINT, grip_joints[k], file);
      grip_qpos_[k] = m_->jnt_qposadr[j];
      grip_dof_[k] = m_->jnt_dofadr[j];
      grip_origin_[k] = m_->body_pos[3 * gripper_body + k];
    }
    const char* fingers[2] = {"finger_left", "finger_right"};
    for (int k = 0; k < 2; ++k) {
      const int j = require_id(m_, mjOBJ_JOINT, fingers[k], file);
      finger_qpos_[k] = m_->jnt_qposadr[j];
      finger_dof_[k] = m_->jnt_dofadr[j];
      finger_act_[k] = require_id(m_, mjOBJ_ACTUATOR, fingers[k], file);
    }
    target_site_ = require_id(m_, mjOBJ_SITE, "target", file);
    if (has_object_) {
      const int j = require_id(m_, mjOBJ_JOINT, "object", file);
      if (m_->jnt_type[j] != mjJNT_FREE)
        raise(LFD_E_FORMAT, "model %s: 'object' is not free", file);
      obj_qpos_ = m_->jnt_qposadr[j];
      obj_dof_ = m_->jnt_dofadr[j];
    }

    shape_.name = std::string("mujoco:") + task_name(kind);
    layout_ = make_layout(has_object_, &shape_.fields);
    shape_.obs_dim = layout_.dim;
    shape_.act_dim = 4;
    shape_.low.assign(4, -1.0f);
    shape_.high.assign(4, 1.0f);
    shape_.horizon = s_.horizon;
    shape_.has_expert = true;
    init_shape();
  }

  void expert_act(const float* obs, float* act) override {
    switch (kind_) {
      case GoalKind::kReach:
        expert_reach(obs, act);
        break;
      case GoalKind::kPush:
        expert_push(obs, act);
        break;
      case GoalKind::kPickAndPlace:
        expert_pick(obs, act);
        break;
    }
  }

 protected:
  void on_reset(Rng& rng) override {
    const double start[3] = {kStartX, kStartY, start_z(kind_)};
    if (has_object_) {
      // Fetch: object xy uniform around the gripper start, resampled until
      // it is at least 10 cm away from it.
      double ox = 0.0, oy = 0.0;
      do {
        ox = rng.uniform(-s_.obj_range, s_.obj_range);
        oy = rng.uniform(-s_.obj_range, s_.obj_range);
      } while (std::hypot(ox, oy) < kMinObjectDistance);
      double* q = d_->qpos + obj_qpos_;
      q[0] = start[0] + ox;
      q[1] = start[1] + oy;
      q[2] = kObjectRestZ;
      q[3] = 1.0;
      q[4] = q[5] = q[6] = 0.0;
    }
    for (int k = 0; k < 3; ++k)
      goal_[k] = start[k] + rng.uniform(-s_.target_range, s_.target_range);
    if (has_object_) {
      goal_[2] = kObjectRestZ;
      if (kind_ == GoalKind::kPickAndPlace && rng.uniform() < kAirProbability) {
        goal_[2] += rng.uniform(0.0, kAirHeight);
      }
    }
    show_goal();
  }

  void apply_action(const float* act) override {
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(act[k])) {
        raise(LFD_E_NUMERIC, "%s: action[%d] is not finite", shape_.name.c_str(), k);
      }
    }
    double grip[3];
    grip_pos(grip);
    double* mocap = d_->mocap_pos + 3 * mocap_;
    for (int k = 0; k < 3; ++k) {
      double target = mocap[k] + kActionScale * clampf(act[k]);
      target = clampd(target, grip[k] - kMaxLead, grip[k] + kMaxLead);
      mocap[k] = clampd(target, kWorkLow[k], kWorkHigh[k]);
    }
    // Push and reach keep the fingers closed (Fetch's block_gripper).
    const double finger = block_gripper_ ? 0.0 : 0.5 * kFingerOpen * (clampf(act[3]) + 1.0);
    for (int k = 0; k < 2; ++k) d_->ctrl[finger_act_[k]] = finger;
  }

  void evaluate(const float*, float* reward, uint32_t* end_flags) override {
    double achieved[3];
    achieved_goal(achieved);
    const double dist = distance(achieved, goal_);
    const bool success = dist < s_.threshold;
    *reward = s_.dense ? static_cast<float>(-dist) : (success ? 0.0f : -1.0f);
    uint32_t flags = 0;
    if (s_.end_on_success && success) {
      flags = LFD_END_TERMINATED | LFD_END_SUCCESS;
    } else if (steps_ >= shape_.horizon) {
      flags = LFD_END_TRUNCATED | (success ? LFD_END_SUCCESS : 0u);
    }
    *end_flags = flags;
  }

  // Computed from qpos / qvel directly (not from the derived xpos / cvel),
  // so the observation is exact for the state after the step and the same
  // after set_state.
  void observe(float* obs) override {
    const double dt = this->dt();
    double grip[3];
    grip_pos(grip);
    put(obs + layout_.grip_pos, grip, 3);
    double grip_vel[3];
    for (int k = 0; k < 3; ++k) grip_vel[k] = d_->qvel[grip_dof_[k]] * dt;
    for (int k = 0; k < 2; ++k) {
      obs[layout_.gripper_state + k] = static_cast<float>(d_->qpos[finger_qpos_[k]]);
      obs[layout_.gripper_vel + k] = static_cast<float>(d_->qvel[finger_dof_[k]] * dt);
    }
    put(obs + layout_.grip_velp, grip_vel, 3);
    if (has_object_) {
      const double* q = d_->qpos + obj_qpos_;
      const double* v = d_->qvel + obj_dof_;
      double rel[3], velp[3];
      for (int k = 0; k < 3; ++k) {
        rel[k] = q[k] - grip[k];
        velp[k] = v[k] * dt - grip_vel[k];  // Fetch: relative to the gripper
      }
      // A free joint's angular velocity is in the body frame; Fetch reports
      // it in the world frame.
      double mat[9], velr[3];
      mju_quat2Mat(mat, q + 3);
      mju_mulMatVec(velr, mat, v + 3, 3, 3);
      for (double& w : velr) w *= dt;
      double euler[3];
      mat_to_euler(mat, euler);
      put(obs + layout_.object_pos, q, 3);
      put(obs + layout_.object_rel_pos, rel, 3);
      put(obs + layout_.object_rot, euler, 3);
      put(obs + layout_.object_velp, velp, 3);
      put(obs + layout_.object_velr, velr, 3);
    }
    put(obs + layout_.desired_goal, goal_, 3);
    double achieved[3];
    achieved_goal(achieved);
    put(obs + layout_.achieved_goal, achieved, 3);
  }

  uint32_t extra_state_dim() const override { return 4; }
  void get_extra_state(double* out) const override {
    for (int k = 0; k < 3; ++k) out[k] = goal_[k];
    out[3] = steps_;
  }
  void set_extra_state(const double* in) override {
    for (int k = 0; k < 3; ++k) goal_[k] = in[k];
    // mj_env has checked that the values are finite; a counter outside the
    // episode only shortens it (the next step truncates).
    steps_ = static_cast<uint32_t>(clampd(std::floor(in[3]), 0.0, 4294967295.0));
    show_goal();
  }

 private:
  static double distance(const double* a, const double* b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
  }
  static void put(float* out, const double* in, int n) {
    for (int k = 0; k < n; ++k) out[k] = static_cast<float>(in[k]);
  }
  // Roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll) (row-major mat).
  static void mat_to_euler(const double* r, double* e) {
    e[0] = std::atan2(r[7], r[8]);
    e[1] = std::asin(clampd(-r[6], -1.0, 1.0));
    e[2] = std::atan2(r[3], r[0]);
  }

  void grip_pos(double* out) const {
    for (int k = 0; k < 3; ++k) out[k] = grip_origin_[k] + d_->qpos[grip_qpos_[k]];
  }
  void achieved_goal(double* out) const {
    if (has_object_) {
      for (int k = 0; k < 3; ++k) out[k] = d_->qpos[obj_qpos_ + k];
    } else {
      grip_pos(out);
    }
  }
  // The target site marks the goal (for rendering only).
  void show_goal() {
    for (int k = 0; k < 3; ++k) m_->site_pos[3 * target_site_ + k] = goal_[k];
  }

  // ---- scripted experts: functions of the observation only ----

  // Proportional move of the grip point toward `target`, in action units.
  static void move_toward(const float* grip, const double* target, double gain, float* act) {
    for (int k = 0; k < 3; ++k) {
      act[k] = clampf(static_cast<float>(gain * (target[k] - grip[k]) / kActionScale));
    }
  }

  void expert_reach(const float* obs, float* act) const {
    const float* grip = obs + layout_.grip_pos;
    double goal[3];
    for (int k = 0; k < 3; ++k) goal[k] = obs[layout_.desired_goal + k];
    move_toward(grip, goal, kReachGain, act);
    act[3] = 0.0f;
  }

  void expert_push(const float* obs, float* act) const;
  void expert_pick(const float* obs, float* act) const;

  // Expert gains (tuned with bench/mujoco_goal_experts.cc).
  static constexpr double kReachGain = 0.8;
  static constexpr double kPushAdvance = 0.02;   // m ahead of contact per step, at most
  static constexpr double kPushGain = 0.3;       // of the remaining distance
  static constexpr double kPushDone = 0.015;     // m from the goal: stop pushing
  static constexpr double kPushAcross = 0.012;   // m off the push line: go round
  static constexpr float kPushMaxAction = 0.4f;  // xy action norm while pushing
  static constexpr double kCarryGain = 0.8;
  static constexpr float kCarryMaxAction = 0.6f;  // action norm while carrying

  GoalKind kind_;
  Settings s_;
  bool has_object_;
  bool block_gripper_;
  Layout layout_;
  int mocap_ = 0;
  int grip_qpos_[3] = {0, 0, 0};
  int grip_dof_[3] = {0, 0, 0};
  double grip_origin_[3] = {0, 0, 0};
  int finger_qpos_[2] = {0, 0};
  int finger_dof_[2] = {0, 0};
  int finger_act_[2] = {0, 0};
  int target_site_ = 0;
  int obj_qpos_ = 0;
  int obj_dof_ = 0;
  double goal_[3] = {0, 0, 0};
};

// Push: stand behind the object on the side away from the goal, low, and
// push through along the object-goal line; when the gripper has drifted off
// that line (or is on the wrong side), lift, go round, and come down again.
void GoalEnv::expert_push(const float* obs, float* act) const {
  const float* grip = obs + layout_.grip_pos;
  const float* obj = obs + layout_.object_pos;
  const float* goal = obs + layout_.desired_goal;
  act[0] = act[1] = act[2] = 0.0f;
  act[3] = -1.0f;
  const double dx = goal[0] - obj[0], dy = goal[1] - obj[1];
  const double dist = std::hypot(dx, dy);
  if (dist < kPushDone) return;  // close enough: keep still, touch nothing
  const double ux = dx / dist, uy = dy / dist;
  const double gx = grip[0] - obj[0], gy = grip[1] - obj[1];
  const double along = gx * ux + gy * uy;    // < 0: behind the object
  const double across = -gx * uy + gy * ux;  // off the push line
  // Object centre to the pushing face of the closed fingers (a 3 x 2 cm
  // box seen from direction u).
  const double contact = kObjectHalf + 0.015 * std::fabs(ux) + 0.01 * std::fabs(uy);
  const double low_z = kObjectRestZ + 0.002;
  const double travel_z = kObjectRestZ + 0.08;
  const bool low = grip[2] < kObjectRestZ + 0.03;
  const bool behind = along < -contact + 0.012;
  if (low && behind && std::fabs(across) < kPushAcross) {
    // Push: the grip point aims at the spot from which the object would sit
    // on the goal, at most a few centimetres ahead of contact per step.
    const double t = -contact + std::min(kPushAdvance, kPushGain * dist);
    const double target[3] = {obj[0] + ux * t, obj[1] + uy * t, low_z};
    move_toward(grip, target, 1.0, act);
    // Slowly: a fast-pushed object slides on after contact ends.
    const float n = std::sqrt(act[0] * act[0] + act[1] * act[1]);
    if (n > kPushMaxAction) {
      act[0] *= kPushMaxAction / n;
      act[1] *= kPushMaxAction / n;
    }
    return;
  }
  const double pre_t = -contact - 0.02;
  const double pre[3] = {obj[0] + ux * pre_t, obj[1] + uy * pre_t, low_z};
  // Above the spot: down. Low behind the object but off the line: back
  // off to the spot along the floor (the way there is clear).
  if (std::hypot(pre[0] - grip[0], pre[1] - grip[1]) < 0.015 || (low && behind)) {
    move_toward(grip, pre, 1.0, act);
    return;
  }
  if (grip[2] < travel_z - 0.02) {
    // Rise before travelling; when next to the object, also step away from
    // it so the fingers do not drag it along.
    double target[3] = {grip[0], grip[1], travel_z};
    const double gd = std::hypot(gx, gy);
    if (gd < 0.07 && gd > 1e-6) {
      target[0] += 0.03 * gx / gd;
      target[1] += 0.03 * gy / gd;
    }
    move_toward(grip, target, 1.0, act);
    return;
  }
  const double above_pre[3] = {pre[0], pre[1], travel_z};
  move_toward(grip, above_pre, 1.0, act);
}

// Pick and place: above the object with the fingers open, down, close,
// then carry to the goal; the phase is read from the observation (finger
// opening and the object's position relative to the grip point).
void GoalEnv::expert_pick(const float* obs, float* act) const {
  const float* grip = obs + layout_.grip_pos;
  const float* obj = obs + layout_.object_pos;
  const float* rel = obs + layout_.object_rel_pos;
  const float* fingers = obs + layout_.gripper_state;
  const float* goal = obs + layout_.desired_goal;
  const double rel_xy = std::hypot(rel[0], rel[1]);
  const double opening = 0.5 * (fingers[0] + fingers[1]);
  const bool at_object = rel_xy < 0.012 && std::fabs(rel[2]) < 0.012;
  // Closed on the object: it sits between the fingers, which are neither
  // open nor shut.
  const bool holding =
      rel_xy < 0.02 && std::fabs(rel[2]) < 0.02 && opening > 0.01 && opening < kFingerOpen - 0.01;
  if (holding) {
    const double target[3] = {goal[0], goal[1], goal[2]};
    move_toward(grip, target, kCarryGain, act);
    const float n = std::sqrt(act[0] * act[0] + act[1] * act[1] + act[2] * act[2]);
    if (n > kCarryMaxAction) {
      for (int k = 0; k < 3; ++k) act[k] *= kCarryMaxAction / n;
    }
    act[3] = -1.0f;
    return;
  }
  if (at_object) {  // close, and stay put while the fingers close
    const double target[3] = {obj[0], obj[1], obj[2]};
    move_toward(grip, target, 1.0, act);
    act[3] = -1.0f;
    return;
  }
  act[3] = 1.0f;
  const double travel_z = obj[2] + 0.08;
  if (rel_xy < 0.012) {  // above: descend with the fingers open
    const double target[3] = {obj[0], obj[1], obj[2]};
    move_toward(grip, target, 1.0, act);
    if (opening < kFingerOpen - 0.01 && -rel[2] < 0.06) {
      act[0] = act[1] = act[2] = 0.0f;  // wait for the fingers to open
    }
    return;
  }
  if (grip[2] < obj[2] + 0.05 && rel_xy < 0.08) {  // low beside it: lift first
    const double target[3] = {grip[0], grip[1], travel_z};
    move_toward(grip, target, 1.0, act);
    return;
  }
  // Travel above the object, no lower than travel_z, no higher than needed.
  const double z = std::max<double>(travel_z, std::min<double>(grip[2], travel_z + 0.1));
  const double target[3] = {obj[0], obj[1], z};
  move_toward(grip, target, 1.0, act);
}

std::unique_ptr<lfd_adapter::AdapterEnv> make_goal_env(GoalKind kind, Options& opts) {
  const Settings s = read_settings(kind, opts);
  return std::make_unique<GoalEnv>(kind, s);
}

}  // namespace

std::vector<lfd_adapter::TaskEntry> goal_tasks() {
  std::vector<lfd_adapter::TaskEntry> tasks;
  for (GoalKind kind : {GoalKind::kReach, GoalKind::kPush, GoalKind::kPickAndPlace}) {
    tasks.push_back({task_name(kind), [kind](Options& opts) { return make_goal_env(kind, opts); }});
  }
  return tasks;
}

}  // namespace lfd_mujoco
