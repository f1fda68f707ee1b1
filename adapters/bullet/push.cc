// push: a 10 cm box on a plane is pushed to a goal by a spherical pusher
// moved by velocity commands, in the style of the Fetch push task (sparse
// -1/0 reward within 5 cm). Rigid bodies in a btDiscreteDynamicsWorld:
// the task is about contact and friction, which Bullet's rigid-body
// pipeline handles directly; the pusher is a dynamic body whose velocity
// is set before every stepSimulation call (so its contact with the box is
// solved, not teleported), kept in the plane by its linear factor.
#include <algorithm>
#include <cmath>

#include "adapter_error.h"
#include "bt_tasks.h"

namespace lfd_bullet {

namespace {

constexpr double kBoxHalf = 0.05;       // m, a cube
constexpr double kBoxMass = 0.5;        // kg
constexpr double kPusherRadius = 0.03;  // m
constexpr double kPusherMass = 1.0;     // kg
constexpr double kFriction = 0.5;       // box-ground (ground 1.0 x box 0.5)
constexpr double kTimestep = 0.005;
constexpr int kSubsteps = 8;  // 0.04 s per env step

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

class Push : public BtTask {
 public:
  explicit Push(lfd_adapter::Options& opts)
      : BtTask(/*multibody=*/false, /*gravity=*/9.81, kTimestep, kSubsteps) {
    const uint32_t horizon = read_horizon(opts, 100);
    sparse_ =
        opts.get_choice("reward", "sparse", {"sparse", "dense"}, "reward variant") == "sparse";
    speed_ = opts.get_double("max_speed", 0.5, 0.01, 5.0, "pusher speed (m/s) at action 1");
    threshold_ = opts.get_double("distance_threshold", 0.05, 1e-3, 0.5,
                                 "object-goal distance (m) counted as success");
    end_on_success_ =
        opts.get_bool("end_on_success", false, "end the episode as soon as it succeeds");
    note_option("horizon", double(horizon), 100.0);
    note_option("reward", std::string(sparse_ ? "sparse" : "dense"), "sparse");
    note_option("max_speed", speed_, 0.5);
    note_option("distance_threshold", threshold_, 0.05);
    note_option("end_on_success", end_on_success_, false);

    shape_.name = "bullet:push";
    shape_.horizon = horizon;
    shape_.obs_dim = 17;
    shape_.act_dim = 2;
    shape_.has_expert = true;
    shape_.fields = {{"pusher_pos", 0, 2},     {"pusher_vel", 2, 2},     {"object_pos", 4, 2},
                     {"object_rel_pos", 6, 2}, {"object_rot", 8, 2},     {"object_velp", 10, 2},
                     {"object_velr", 12, 1},   {"achieved_goal", 13, 2}, {"desired_goal", 15, 2}};
    init_shape();
  }

  // Circle round the box (at a safe radius) to its far side from the
  // goal, close in behind it, then push through its centre towards the
  // goal, steering the lateral offset back to zero as the box turns.
  void expert_act(const float* obs, float* act) override {
    const double px = obs[0], py = obs[1], ox = obs[4], oy = obs[5];
    const double gx = obs[15], gy = obs[16];
    double dx = gx - ox, dy = gy - oy;
    const double dist = std::hypot(dx, dy);
    act[0] = act[1] = 0.0f;
    if (dist < 0.4 * threshold_) return;
    dx /= dist;
    dy /= dist;
    const double rx = px - ox, ry = py - oy;   // pusher relative to the box
    const double across = -rx * dy + ry * dx;  // offset from the push line
    const double contact = kBoxHalf + kPusherRadius;
    const double dphi = wrap(std::atan2(ry, rx) - std::atan2(-dy, -dx));
    const double rdist = std::hypot(rx, ry);
    double vx, vy;
    if (std::fabs(dphi) > 0.35) {
      // Around the box, a bounded angle per step towards the far side.
      const double radius = contact + 0.05;
      if (rdist < radius - 0.015) {
        // Too close to circle without dragging the box along: back off
        // radially first.
        act[0] = static_cast<float>(rx / rdist);
        act[1] = static_cast<float>(ry / rdist);
        return;
      }
      const double ta = std::atan2(ry, rx) - (dphi > 0 ? 1 : -1) * std::min(std::fabs(dphi), 0.6);
      vx = 10.0 * (ox + radius * std::cos(ta) - px);
      vy = 10.0 * (oy + radius * std::sin(ta) - py);
    } else if (rdist > contact + 0.025 || std::fabs(across) > 0.015) {
      // Close in, aimed at the centre.
      vx = 8.0 * (ox - dx * (contact + 0.005) - px);
      vy = 8.0 * (oy - dy * (contact + 0.005) - py);
      const double n = std::hypot(vx, vy);
      if (n > 0.6) {
        vx *= 0.6 / n;
        vy *= 0.6 / n;
      }
    } else {
      const double fwd = std::min(0.6, 0.15 + 3.0 * dist);
      vx = fwd * dx + 5.0 * across * dy;
      vy = fwd * dy - 5.0 * across * dx;
    }
    const double n = std::hypot(vx, vy);
    if (n > 1.0) {
      vx /= n;
      vy /= n;
    }
    act[0] = static_cast<float>(vx);
    act[1] = static_cast<float>(vy);
  }

 protected:
  void build(OwnedWorld& w) override {
    btCollisionShape* plane = w.add_shape(new btStaticPlaneShape(btVector3(0, 0, 1), 0));
    w.add_rigid_body(plane, 0.0, btVector3(0, 0, 0), 1.0);
    btCollisionShape* box = w.add_shape(new btBoxShape(btVector3(kBoxHalf, kBoxHalf, kBoxHalf)));
    box_ = w.add_rigid_body(box, kBoxMass, btVector3(0, 0, kBoxHalf), kFriction);
    // No angular factor on the box: restricting its rotation to yaw breaks
    // Bullet's friction (the box then slides and spins freely). Pushed at
    // mid-height, it does not tip.
    btCollisionShape* sphere = w.add_shape(new btSphereShape(kPusherRadius));
    pusher_ = w.add_rigid_body(sphere, kPusherMass, btVector3(0.2f, 0, kBoxHalf), 0.2);
    pusher_->setLinearFactor(btVector3(1, 1, 0));  // at the box's mid-height
    pusher_->setAngularFactor(btVector3(0, 0, 0));
    pusher_->setFlags(pusher_->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    pusher_->setGravity(btVector3(0, 0, 0));
    // Continuous collision for the small fast pusher: a sweep once it
    // moves more than half its radius in one call.
    pusher_->setCcdMotionThreshold(static_cast<btScalar>(kPusherRadius * 0.5));
    pusher_->setCcdSweptSphereRadius(static_cast<btScalar>(kPusherRadius * 0.8));
    box_->setCcdMotionThreshold(static_cast<btScalar>(kBoxHalf * 0.5));
    box_->setCcdSweptSphereRadius(static_cast<btScalar>(kBoxHalf * 0.8));
  }
  bool rebuild_each_episode() const override { return true; }

  void on_reset(lfd_adapter::Rng& rng) override {
    const double ox = rng.uniform(-0.1, 0.1), oy = rng.uniform(-0.1, 0.1);
    const double yaw = rng.uniform(-3.14159265358979, 3.14159265358979);
    // Goal 0.1-0.25 m from the object, pusher 0.15-0.3 m from it.
    const double ga = rng.uniform(-3.14159265358979, 3.14159265358979);
    const double gr = rng.uniform(0.1, 0.25);
    goal_[0] = ox + gr * std::cos(ga);
    goal_[1] = oy + gr * std::sin(ga);
    const double pa = rng.uniform(-3.14159265358979, 3.14159265358979);
    const double pr = rng.uniform(0.15, 0.3);
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(static_cast<btScalar>(ox), static_cast<btScalar>(oy),
                          static_cast<btScalar>(kBoxHalf)));
    t.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(yaw)));
    box_->setWorldTransform(t);
    box_->setLinearVelocity(btVector3(0, 0, 0));
    box_->setAngularVelocity(btVector3(0, 0, 0));
    t.setIdentity();
    t.setOrigin(btVector3(static_cast<btScalar>(ox + pr * std::cos(pa)),
                          static_cast<btScalar>(oy + pr * std::sin(pa)),
                          static_cast<btScalar>(kBoxHalf)));
    pusher_->setWorldTransform(t);
    pusher_->setLinearVelocity(btVector3(0, 0, 0));
    pusher_->setAngularVelocity(btVector3(0, 0, 0));
    settle_bodies();
  }

  void apply_action(const float* act) override {
    pusher_->setLinearVelocity(btVector3(static_cast<btScalar>(speed_ * act[0]),
                                         static_cast<btScalar>(speed_ * act[1]), 0));
  }

  void evaluate(const float* act, float* reward, uint32_t* end_flags) override {
    const btVector3& o = box_->getWorldTransform().getOrigin();
    const double dist = std::hypot(o.x() - goal_[0], o.y() - goal_[1]);
    const bool success = dist < threshold_;
    if (sparse_)
      *reward = success ? 0.0f : -1.0f;
    else
      *reward = static_cast<float>(-dist);
    if (success && (end_on_success_ || at_horizon()))
      *end_flags = LFD_END_SUCCESS | (at_horizon() ? LFD_END_TRUNCATED : LFD_END_TERMINATED);
  }

  void observe(float* obs) const override {
    const btVector3& p = pusher_->getWorldTransform().getOrigin();
    const btVector3& pv = pusher_->getLinearVelocity();
    const btTransform& bt = box_->getWorldTransform();
    const btVector3& o = bt.getOrigin();
    // Yaw of the box (it cannot tip): the angle of its x axis in the plane.
    const btVector3 xaxis = bt.getBasis().getColumn(0);
    const double yaw = std::atan2(xaxis.y(), xaxis.x());
    const btVector3& ov = box_->getLinearVelocity();
    obs[0] = static_cast<float>(p.x());
    obs[1] = static_cast<float>(p.y());
    obs[2] = static_cast<float>(pv.x());
    obs[3] = static_cast<float>(pv.y());
    obs[4] = static_cast<float>(o.x());
    obs[5] = static_cast<float>(o.y());
    obs[6] = static_cast<float>(o.x() - p.x());
    obs[7] = static_cast<float>(o.y() - p.y());
    obs[8] = static_cast<float>(std::cos(yaw));
    obs[9] = static_cast<float>(std::sin(yaw));
    obs[10] = static_cast<float>(ov.x());
    obs[11] = static_cast<float>(ov.y());
    obs[12] = static_cast<float>(box_->getAngularVelocity().z());
    obs[13] = static_cast<float>(o.x());
    obs[14] = static_cast<float>(o.y());
    obs[15] = static_cast<float>(goal_[0]);
    obs[16] = static_cast<float>(goal_[1]);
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
  bool sparse_ = true;
  bool end_on_success_ = false;
  double speed_ = 0.5;
  double threshold_ = 0.05;
  double goal_[2] = {0, 0};
  btRigidBody* box_ = nullptr;
  btRigidBody* pusher_ = nullptr;
};

}  // namespace

std::unique_ptr<BtTask> make_push(lfd_adapter::Options& opts) {
  return std::make_unique<Push>(opts);
}

}  // namespace lfd_bullet
