#include "locomotion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "adapter_error.h"
#include "mj_env.h"
#include "mj_guard.h"

namespace lfd_mujoco {

namespace {

using lfd_adapter::Field;
using lfd_adapter::Options;
using lfd_adapter::Rng;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Options shared by the four walkers (hopper, walker2d, halfcheetah, ant).

// Per-task defaults: the Gymnasium v4 constructor defaults.
struct WalkerDefaults {
  const char* task;    // "hopper"
  bool can_terminate;  // has a healthy rule (all but halfcheetah)
  double reset_noise_scale;
  double ctrl_cost_weight;
  bool forward_weight_option;  // v4 exposes forward_reward_weight (not ant)
  bool is_ant;
};

struct WalkerConfig {
  bool sparse_progress = false;
  double unit = 1.0;
  uint32_t horizon = 1000;
  bool terminate_when_unhealthy = true;
  double reset_noise_scale = 0.0;
  double ctrl_cost_weight = 0.0;
  double forward_reward_weight = 1.0;
  double healthy_reward = 0.0;
  bool contact_forces = false;
  double contact_cost_weight = 0.0;
};

// The getters run in one fixed order whatever the values, so describe()
// lists every option of the task.
WalkerConfig read_walker_options(Options& o, const WalkerDefaults& d) {
  o.set_owner(std::string("mujoco:") + d.task);
  WalkerConfig c;
  c.sparse_progress =
      o.get_choice("reward", "dense", {"dense", "sparse_progress"},
                   "dense: the Gymnasium v4 reward; sparse_progress: 1 each time the torso "
                   "passes another `unit` metres beyond its start, else 0") == "sparse_progress";
  c.unit = o.get_double("unit", 1.0, 1e-3, 1e3, "metres per sparse_progress reward");
  c.horizon = static_cast<uint32_t>(
      o.get_int("horizon", 1000, 1, 1000000, "steps per episode before truncation"));
  if (d.can_terminate)
    c.terminate_when_unhealthy =
        o.get_bool("terminate_when_unhealthy", true, "end the episode (terminated) when unhealthy");
  else
    c.terminate_when_unhealthy = false;
  c.reset_noise_scale = o.get_double("reset_noise_scale", d.reset_noise_scale, 0.0, 1.0,
                                     "scale of the initial qpos/qvel noise");
  c.ctrl_cost_weight = o.get_double("ctrl_cost_weight", d.ctrl_cost_weight, 0.0, 100.0,
                                    "weight of sum(action^2) in the dense reward");
  if (d.forward_weight_option)
    c.forward_reward_weight = o.get_double("forward_reward_weight", 1.0, 0.0, 100.0,
                                           "weight of the forward velocity in the dense reward");
  if (d.can_terminate)
    c.healthy_reward = o.get_double("healthy_reward", 1.0, 0.0, 100.0,
                                    "reward per step for being healthy (dense)");
  if (d.is_ant) {
    c.contact_forces = o.get_bool("contact_forces", false,
                                  "append the 84 clipped cfrc_ext values to the observation "
                                  "and add the contact cost (Gymnasium use_contact_forces)");
    c.contact_cost_weight = o.get_double("contact_cost_weight", 5e-4, 0.0, 100.0,
                                         "weight of sum(clip(cfrc_ext,-1,1)^2) when "
                                         "contact_forces is on");
  }
  return c;
}

// ---------------------------------------------------------------------------
// The walkers: reward x-velocity (x from before and after the frame-skipped
// step, over dt), a healthy bonus, a control cost; observation qpos minus
// the leading position coordinates, then qvel (clipped for hopper and
// walker2d, as v4 does).

struct WalkerLayout {
  const char* model_file;
  int frame_skip;
  int qpos_skip;           // leading qpos excluded from the observation
  double qvel_clip;        // kInf: none
  bool normal_qvel_noise;  // v4: N(0, s) qvel noise (cheetah, ant), else U(-s, s)
};

class WalkerEnv : public MjEnv {
 protected:
  WalkerEnv(const WalkerDefaults& d, const WalkerLayout& l, const WalkerConfig& c,
            uint32_t extra_obs)
      : MjEnv(load_embedded_model(l.model_file), nullptr, true, l.frame_skip), layout_(l), cfg_(c) {
    const uint32_t nq_obs = static_cast<uint32_t>(m_->nq - l.qpos_skip);
    const uint32_t nv = static_cast<uint32_t>(m_->nv);
    shape_.name = std::string("mujoco:") + d.task;
    shape_.obs_dim = nq_obs + nv + extra_obs;
    shape_.act_dim = static_cast<uint32_t>(m_->nu);
    for (int i = 0; i < m_->nu; ++i) {
      shape_.low.push_back(static_cast<float>(m_->actuator_ctrlrange[2 * i]));
      shape_.high.push_back(static_cast<float>(m_->actuator_ctrlrange[2 * i + 1]));
    }
    shape_.horizon = c.horizon;
    shape_.fields = {Field{"qpos", 0, nq_obs}, Field{"qvel", nq_obs, nv}};
    if (extra_obs > 0) shape_.fields.push_back(Field{"cfrc_ext", nq_obs + nv, extra_obs});
    shape_.has_expert = false;
    init_shape();
  }

  // The x that the forward reward differentiates: the torso's root slide
  // joint for the planar walkers (v4: qpos[0]).
  virtual double torso_x() const { return d_->qpos[0]; }
  virtual bool is_healthy() const { return true; }
  // Costs beyond the control cost (ant's contact cost).
  virtual double extra_cost() { return 0.0; }
  // Observation values after qpos and qvel (ant's contact forces).
  virtual void observe_extra(float* /*out*/) {}

  void on_reset(Rng& rng) override {
    const double s = cfg_.reset_noise_scale;
    for (int i = 0; i < m_->nq; ++i) d_->qpos[i] = m_->qpos0[i] + rng.uniform(-s, s);
    for (int i = 0; i < m_->nv; ++i)
      d_->qvel[i] = layout_.normal_qvel_noise ? s * rng.normal() : rng.uniform(-s, s);
    // qpos[0] is the torso x for every walker (ant: the free joint's x is
    // the torso body's world x once mj_forward runs).
    x_start_ = d_->qpos[0];
    reached_ = 0;
  }

  void before_physics() override { x_before_ = torso_x(); }

  void evaluate(const float* act, float* reward, uint32_t* end_flags) override {
    const double x_after = torso_x();
    const bool healthy = is_healthy();
    const bool terminated = cfg_.terminate_when_unhealthy && !healthy;
    if (cfg_.sparse_progress) {
      // Count the multiples of `unit` passed beyond the furthest one
      // reached so far (0 or 1 per step unless unit is tiny).
      const double k = std::floor((x_after - x_start_) / cfg_.unit);
      double r = 0.0;
      if (k > reached_) {
        r = k - reached_;
        reached_ = k;
      }
      *reward = static_cast<float>(r);
    } else {
      const double x_velocity = (x_after - x_before_) / dt();
      double ctrl = 0.0;
      for (uint32_t i = 0; i < shape_.act_dim; ++i)
        ctrl += static_cast<double>(act[i]) * static_cast<double>(act[i]);
      // v4: the healthy bonus is paid on every step when unhealthy states
      // terminate, else only on healthy steps.
      const double healthy_bonus =
          (healthy || cfg_.terminate_when_unhealthy) ? cfg_.healthy_reward : 0.0;
      *reward = static_cast<float>(cfg_.forward_reward_weight * x_velocity + healthy_bonus -
                                   cfg_.ctrl_cost_weight * ctrl - extra_cost());
    }
    *end_flags = terminated ? LFD_END_TERMINATED : 0u;
  }

  void observe(float* obs) override {
    float* o = obs;
    for (int i = layout_.qpos_skip; i < m_->nq; ++i) *o++ = static_cast<float>(d_->qpos[i]);
    const double c = layout_.qvel_clip;
    for (int i = 0; i < m_->nv; ++i)
      *o++ = static_cast<float>(std::min(c, std::max(-c, d_->qvel[i])));
    observe_extra(o);
  }

  // Extra state: the episode's start x and the furthest multiple of `unit`
  // reached (sparse_progress), so set_state resumes the count exactly.
  uint32_t extra_state_dim() const override { return 2; }
  void get_extra_state(double* out) const override {
    out[0] = x_start_;
    out[1] = reached_;
  }
  void set_extra_state(const double* in) override {
    x_start_ = in[0];
    reached_ = in[1];
  }

  const WalkerLayout layout_;
  const WalkerConfig cfg_;
  double x_before_ = 0.0;
  double x_start_ = 0.0;
  double reached_ = 0.0;
};

// True when every value lies strictly inside (lo, hi).
bool all_inside(const double* v, int n, double lo, double hi) {
  for (int i = 0; i < n; ++i)
    if (!(v[i] > lo && v[i] < hi)) return false;
  return true;
}

// --- hopper (Hopper-v4) -----------------------------------------------------

const WalkerDefaults kHopper{"hopper", true, 5e-3, 1e-3, true, false};

class HopperEnv : public WalkerEnv {
 public:
  explicit HopperEnv(const WalkerConfig& c)
      : WalkerEnv(kHopper, {"hopper.xml", 4, 1, 10.0, false}, c, 0) {}

 protected:
  // v4: z = qpos[1] > 0.7, |pitch qpos[2]| < 0.2, and every entry of
  // state_vector()[2:] (qpos[2:], qvel) inside (-100, 100).
  bool is_healthy() const override {
    const double z = d_->qpos[1];
    const double angle = d_->qpos[2];
    return z > 0.7 && angle > -0.2 && angle < 0.2 &&
           all_inside(d_->qpos + 2, m_->nq - 2, -100.0, 100.0) &&
           all_inside(d_->qvel, m_->nv, -100.0, 100.0);
  }
};

// --- walker2d (Walker2d-v4) -------------------------------------------------

const WalkerDefaults kWalker2d{"walker2d", true, 5e-3, 1e-3, true, false};

class Walker2dEnv : public WalkerEnv {
 public:
  explicit Walker2dEnv(const WalkerConfig& c)
      : WalkerEnv(kWalker2d, {"walker2d.xml", 4, 1, 10.0, false}, c, 0) {}

 protected:
  // v4: 0.8 < z < 2.0 and -1 < pitch < 1.
  bool is_healthy() const override {
    const double z = d_->qpos[1];
    const double angle = d_->qpos[2];
    return z > 0.8 && z < 2.0 && angle > -1.0 && angle < 1.0;
  }
};

// --- halfcheetah (HalfCheetah-v4): never terminates, no healthy bonus -------

const WalkerDefaults kHalfCheetah{"halfcheetah", false, 0.1, 0.1, true, false};

class HalfCheetahEnv : public WalkerEnv {
 public:
  explicit HalfCheetahEnv(const WalkerConfig& c)
      : WalkerEnv(kHalfCheetah, {"half_cheetah.xml", 5, 1, kInf, true}, c, 0) {}
};

// --- ant (Ant-v4) -------------------------------------------------------------

const WalkerDefaults kAnt{"ant", true, 0.1, 0.5, false, true};
constexpr uint32_t kAntBodies = 14;  // world included: 84 cfrc_ext values

class AntEnv : public WalkerEnv {
 public:
  explicit AntEnv(const WalkerConfig& c)
      : WalkerEnv(kAnt, {"ant.xml", 5, 2, kInf, true}, c, c.contact_forces ? 6 * kAntBodies : 0) {
    torso_ = mj_name2id(m_, mjOBJ_BODY, "torso");
    if (torso_ < 0 || m_->nbody != static_cast<int>(kAntBodies))
      lfd_adapter::raise(LFD_E_INTERNAL, "ant.xml: expected %u bodies with a 'torso', got %d",
                         kAntBodies, m_->nbody);
  }

 protected:
  // v4 reads the torso body frame (data.body("torso").xpos), which after
  // mj_step holds the kinematics of the last substep's start; kept as is so
  // the forward reward equals v4's.
  double torso_x() const override { return d_->xpos[3 * torso_]; }

  // v4: finite state and 0.2 <= z <= 1.0 (closed interval).
  bool is_healthy() const override {
    for (int i = 0; i < m_->nq; ++i)
      if (!std::isfinite(d_->qpos[i])) return false;
    for (int i = 0; i < m_->nv; ++i)
      if (!std::isfinite(d_->qvel[i])) return false;
    const double z = d_->qpos[2];
    return z >= 0.2 && z <= 1.0;
  }

  // v4 adds the contact cost only with use_contact_forces.
  double extra_cost() override {
    if (!cfg_.contact_forces) return 0.0;
    update_contact_forces();
    double sum = 0.0;
    for (uint32_t i = 0; i < 6 * kAntBodies; ++i) {
      const double f = clip1(d_->cfrc_ext[i]);
      sum += f * f;
    }
    return cfg_.contact_cost_weight * sum;
  }

  void observe_extra(float* out) override {
    if (!cfg_.contact_forces) return;
    update_contact_forces();
    for (uint32_t i = 0; i < 6 * kAntBodies; ++i)
      out[i] = static_cast<float>(clip1(d_->cfrc_ext[i]));
  }

 private:
  static double clip1(double v) { return std::min(1.0, std::max(-1.0, v)); }

  // MuJoCo computes cfrc_ext only in mj_rnePostConstraint (v4 calls it
  // after every step). It reads the current data only, so calling it twice
  // per step gives the same values.
  void update_contact_forces() {
    const mjModel* m = m_;
    mjData* d = d_;
    guarded("mj_rnePostConstraint", [m, d] { mj_rnePostConstraint(m, d); });
  }

  int torso_ = 0;
};

// ---------------------------------------------------------------------------
// inverted_double_pendulum (InvertedDoublePendulum-v4).

struct PendulumConfig {
  bool sparse_height = false;
  double height = 1.068;
  uint32_t horizon = 1000;
  bool terminate_when_unhealthy = true;
  double reset_noise_scale = 0.1;
};

// The second pole's tip is 1.2 m above the rail when both poles stand up.
constexpr double kTipMaxHeight = 1.2;

PendulumConfig read_pendulum_options(Options& o) {
  o.set_owner("mujoco:inverted_double_pendulum");
  PendulumConfig c;
  c.sparse_height =
      o.get_choice("reward", "dense", {"dense", "sparse_height"},
                   "dense: the Gymnasium v4 reward; sparse_height: 1 while the second pole's "
                   "tip is above `height`, else 0") == "sparse_height";
  c.height = o.get_double("height", 1.068, 0.0, kTipMaxHeight,
                          "tip height (m) for the sparse_height reward (0.89 of the 1.2 maximum)");
  c.horizon = static_cast<uint32_t>(
      o.get_int("horizon", 1000, 1, 1000000, "steps per episode before truncation"));
  c.terminate_when_unhealthy = o.get_bool("terminate_when_unhealthy", true,
                                          "end the episode (terminated) when the tip is at or "
                                          "below 1 m");
  c.reset_noise_scale = o.get_double("reset_noise_scale", 0.1, 0.0, 1.0,
                                     "qpos ~ U(-s, s), qvel ~ N(0, s) initial noise");
  return c;
}

class InvertedDoublePendulumEnv : public MjEnv {
 public:
  explicit InvertedDoublePendulumEnv(const PendulumConfig& c)
      : MjEnv(load_embedded_model("inverted_double_pendulum.xml"), nullptr, true, 5), cfg_(c) {
    tip_ = mj_name2id(m_, mjOBJ_SITE, "tip");
    if (tip_ < 0 || m_->nq != 3 || m_->nv != 3 || m_->nu != 1)
      lfd_adapter::raise(LFD_E_INTERNAL,
                         "inverted_double_pendulum.xml: expected nq = nv = 3, nu = 1 and a "
                         "'tip' site");
    shape_.name = "mujoco:inverted_double_pendulum";
    shape_.obs_dim = 11;
    shape_.act_dim = 1;
    shape_.low = {static_cast<float>(m_->actuator_ctrlrange[0])};
    shape_.high = {static_cast<float>(m_->actuator_ctrlrange[1])};
    shape_.horizon = c.horizon;
    shape_.fields = {Field{"cart_x", 0, 1}, Field{"sin_angles", 1, 2}, Field{"cos_angles", 3, 2},
                     Field{"qvel", 5, 3}, Field{"qfrc_constraint", 8, 3}};
    shape_.has_expert = false;
    init_shape();
  }

 protected:
  void on_reset(Rng& rng) override {
    const double s = cfg_.reset_noise_scale;
    for (int i = 0; i < m_->nq; ++i) d_->qpos[i] = m_->qpos0[i] + rng.uniform(-s, s);
    for (int i = 0; i < m_->nv; ++i) d_->qvel[i] = s * rng.normal();
  }

  // v4 reads site_xpos after mj_step without a new mj_forward, i.e. the tip
  // at the start of the last substep; kept so rewards and termination match.
  void evaluate(const float* /*act*/, float* reward, uint32_t* end_flags) override {
    const double x = d_->site_xpos[3 * tip_];
    const double y = d_->site_xpos[3 * tip_ + 2];
    if (cfg_.sparse_height) {
      *reward = y > cfg_.height ? 1.0f : 0.0f;
    } else {
      const double dist_penalty = 0.01 * x * x + (y - 2.0) * (y - 2.0);
      const double v1 = d_->qvel[1];
      const double v2 = d_->qvel[2];
      const double vel_penalty = 1e-3 * v1 * v1 + 5e-3 * v2 * v2;
      *reward = static_cast<float>(10.0 - dist_penalty - vel_penalty);
    }
    *end_flags = (cfg_.terminate_when_unhealthy && y <= 1.0) ? LFD_END_TERMINATED : 0u;
  }

  void observe(float* obs) override {
    obs[0] = static_cast<float>(d_->qpos[0]);
    for (int i = 0; i < 2; ++i) {
      obs[1 + i] = static_cast<float>(std::sin(d_->qpos[1 + i]));
      obs[3 + i] = static_cast<float>(std::cos(d_->qpos[1 + i]));
    }
    for (int i = 0; i < 3; ++i) {
      obs[5 + i] = static_cast<float>(std::min(10.0, std::max(-10.0, d_->qvel[i])));
      obs[8 + i] = static_cast<float>(std::min(10.0, std::max(-10.0, d_->qfrc_constraint[i])));
    }
  }

 private:
  const PendulumConfig cfg_;
  int tip_ = 0;
};

template <typename Env>
lfd_adapter::TaskEntry walker_entry(const WalkerDefaults& d) {
  return {d.task, [d](Options& o) -> std::unique_ptr<lfd_adapter::AdapterEnv> {
            return std::unique_ptr<lfd_adapter::AdapterEnv>(new Env(read_walker_options(o, d)));
          }};
}

}  // namespace

std::vector<lfd_adapter::TaskEntry> locomotion_tasks() {
  std::vector<lfd_adapter::TaskEntry> tasks;
  tasks.push_back(walker_entry<HopperEnv>(kHopper));
  tasks.push_back(walker_entry<Walker2dEnv>(kWalker2d));
  tasks.push_back(walker_entry<HalfCheetahEnv>(kHalfCheetah));
  tasks.push_back(walker_entry<AntEnv>(kAnt));
  tasks.push_back(
      {"inverted_double_pendulum", [](Options& o) -> std::unique_ptr<lfd_adapter::AdapterEnv> {
         return std::unique_ptr<lfd_adapter::AdapterEnv>(
             new InvertedDoublePendulumEnv(read_pendulum_options(o)));
       }});
  return tasks;
}

}  // namespace lfd_mujoco
