// reacher: a two-link planar arm (one btMultiBody, two revolute joints
// about z, fixed base; no collisions, as in Gymnasium's Reacher, whose
// layout it follows: links 0.1 m and 0.11 m, goal sampled inside a 0.2 m
// disc, 0.02 s per step, 50 steps, reward -distance - |a|^2).
#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <algorithm>
#include <cmath>

#include "adapter_error.h"
#include "bt_tasks.h"

namespace lfd_bullet {

namespace {

constexpr double kL1 = 0.1, kL2 = 0.11;  // joint to joint, joint to fingertip
constexpr double kMass = 0.1;            // per link (kg), a uniform rod
constexpr double kDamping = 0.005;       // N m s / rad, per joint
constexpr double kTimestep = 0.005;
constexpr int kSubsteps = 4;

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

class Reacher : public BtTask {
 public:
  explicit Reacher(lfd_adapter::Options& opts)
      : BtTask(/*multibody=*/true, /*gravity=*/0.0, kTimestep, kSubsteps) {
    const uint32_t horizon = read_horizon(opts, 50);
    sparse_ = opts.get_choice("reward", "dense", {"dense", "sparse"}, "reward variant") == "sparse";
    torque_ = opts.get_double("torque", 0.1, 1e-4, 10.0, "joint torque (N m) at action 1");
    threshold_ = opts.get_double("distance_threshold", 0.02, 1e-4, 0.2,
                                 "fingertip-goal distance (m) counted as success");
    end_on_success_ =
        opts.get_bool("end_on_success", false, "end the episode as soon as it succeeds");
    note_option("horizon", double(horizon), 50.0);
    note_option("reward", std::string(sparse_ ? "sparse" : "dense"), "dense");
    note_option("torque", torque_, 0.1);
    note_option("distance_threshold", threshold_, 0.02);
    note_option("end_on_success", end_on_success_, false);

    shape_.name = "bullet:reacher";
    shape_.horizon = horizon;
    shape_.obs_dim = 10;
    shape_.act_dim = 2;
    shape_.has_expert = true;
    shape_.fields = {{"joint_cos", 0, 2},
                     {"joint_sin", 2, 2},
                     {"goal", 4, 2},
                     {"joint_vel", 6, 2},
                     {"fingertip_minus_goal", 8, 2}};
    init_shape();
  }

  // Analytic inverse kinematics for the goal (the elbow solution nearer
  // the current angles), then a joint-space PD controller whose actions are
  // capped at 0.4 (a cheaper control cost than saturating).
  void expert_act(const float* obs, float* act) override {
    const double q1 = std::atan2(obs[2], obs[0]), q2 = std::atan2(obs[3], obs[1]);
    const double gx = obs[4], gy = obs[5];
    const double r2 = gx * gx + gy * gy;
    const double c2 = std::max(-1.0, std::min(1.0, (r2 - kL1 * kL1 - kL2 * kL2) / (2 * kL1 * kL2)));
    double best1 = q1, best2 = q2, best_cost = 1e300;
    for (double sign : {1.0, -1.0}) {
      const double t2 = sign * std::acos(c2);
      const double t1 =
          std::atan2(gy, gx) - std::atan2(kL2 * std::sin(t2), kL1 + kL2 * std::cos(t2));
      const double cost = std::fabs(wrap(t1 - q1)) + std::fabs(wrap(t2 - q2));
      if (cost < best_cost) {
        best_cost = cost;
        best1 = t1;
        best2 = t2;
      }
    }
    const double tau1 = 0.15 * wrap(best1 - q1) - 0.03 * obs[6];
    const double tau2 = 0.04 * wrap(best2 - q2) - 0.008 * obs[7];
    act[0] = static_cast<float>(std::max(-0.4, std::min(0.4, tau1 / torque_)));
    act[1] = static_cast<float>(std::max(-0.4, std::min(0.4, tau2 / torque_)));
  }

 protected:
  void build(OwnedWorld& w) override {
    auto* mb = new btMultiBody(2, 1.0f, btVector3(1, 1, 1), /*fixedBase=*/true, false);
    const btScalar i1 = static_cast<btScalar>(kMass * kL1 * kL1 / 12);
    const btScalar i2 = static_cast<btScalar>(kMass * kL2 * kL2 / 12);
    mb->setupRevolute(0, static_cast<btScalar>(kMass), btVector3(1e-6f, i1, i1), -1,
                      btQuaternion::getIdentity(), btVector3(0, 0, 1), btVector3(0, 0, 0),
                      btVector3(static_cast<btScalar>(kL1 / 2), 0, 0), true);
    mb->setupRevolute(1, static_cast<btScalar>(kMass), btVector3(1e-6f, i2, i2), 0,
                      btQuaternion::getIdentity(), btVector3(0, 0, 1),
                      btVector3(static_cast<btScalar>(kL1 / 2), 0, 0),
                      btVector3(static_cast<btScalar>(kL2 / 2), 0, 0), true);
    mb->finalizeMultiDof();
    mb->setLinearDamping(0);
    mb->setAngularDamping(0);
    mb->setMaxCoordinateVelocity(static_cast<btScalar>(2 * kDefaultMaxVelocity));
    mb_ = w.add_multibody(mb);
  }

  void on_reset(lfd_adapter::Rng& rng) override {
    for (int j = 0; j < 2; ++j) {
      mb_->setJointPos(j, static_cast<btScalar>(rng.uniform(-0.1, 0.1)));
      mb_->setJointVel(j, static_cast<btScalar>(rng.uniform(-0.005, 0.005)));
    }
    // Gymnasium: uniform in the square until inside the 0.2 m disc (bounded
    // here; the 64th try is kept).
    for (int k = 0; k < 64; ++k) {
      goal_[0] = rng.uniform(-0.2, 0.2);
      goal_[1] = rng.uniform(-0.2, 0.2);
      if (goal_[0] * goal_[0] + goal_[1] * goal_[1] < 0.04) break;
    }
    settle_bodies();
  }

  void apply_action(const float* act) override {
    for (int j = 0; j < 2; ++j)
      mb_->addJointTorque(j,
                          static_cast<btScalar>(torque_ * act[j] - kDamping * mb_->getJointVel(j)));
  }

  void evaluate(const float* act, float* reward, uint32_t* end_flags) override {
    double tip[2];
    fingertip(tip);
    const double dist = std::hypot(tip[0] - goal_[0], tip[1] - goal_[1]);
    const bool success = dist < threshold_;
    if (sparse_)
      *reward = success ? 0.0f : -1.0f;
    else
      *reward = static_cast<float>(-dist - (double(act[0]) * act[0] + double(act[1]) * act[1]));
    if (success && (end_on_success_ || at_horizon()))
      *end_flags = LFD_END_SUCCESS | (at_horizon() ? LFD_END_TRUNCATED : LFD_END_TERMINATED);
  }

  void observe(float* obs) const override {
    const double q1 = mb_->getJointPos(0), q2 = mb_->getJointPos(1);
    obs[0] = static_cast<float>(std::cos(q1));
    obs[1] = static_cast<float>(std::cos(q2));
    obs[2] = static_cast<float>(std::sin(q1));
    obs[3] = static_cast<float>(std::sin(q2));
    obs[4] = static_cast<float>(goal_[0]);
    obs[5] = static_cast<float>(goal_[1]);
    obs[6] = static_cast<float>(mb_->getJointVel(0));
    obs[7] = static_cast<float>(mb_->getJointVel(1));
    double tip[2];
    fingertip(tip);
    obs[8] = static_cast<float>(tip[0] - goal_[0]);
    obs[9] = static_cast<float>(tip[1] - goal_[1]);
  }

  uint32_t extra_state_dim() const override { return 2; }
  void get_extra_state(double* out) const override {
    out[0] = goal_[0];
    out[1] = goal_[1];
  }
  void set_extra_state(const double* in) override {
    goal_[0] = in[0];
    goal_[1] = in[1];
  }

 private:
  void fingertip(double* tip) const {
    const double q1 = mb_->getJointPos(0), q12 = q1 + mb_->getJointPos(1);
    tip[0] = kL1 * std::cos(q1) + kL2 * std::cos(q12);
    tip[1] = kL1 * std::sin(q1) + kL2 * std::sin(q12);
  }

  bool sparse_ = false;
  bool end_on_success_ = false;
  double torque_ = 0.1;
  double threshold_ = 0.02;
  double goal_[2] = {0, 0};
  btMultiBody* mb_ = nullptr;
};

}  // namespace

std::unique_ptr<BtTask> make_reacher(lfd_adapter::Options& opts) {
  return std::make_unique<Reacher>(opts);
}

}  // namespace lfd_bullet
