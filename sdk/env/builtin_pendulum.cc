#include "env/builtin_pendulum.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "env/builtin_registry.h"

namespace lfd {

namespace {

// Gym Pendulum-v1: theta = 0 is upright.
constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 10.0, kM = 1.0, kL = 1.0, kDt = 0.05;
constexpr double kMaxSpeed = 8.0, kMaxTorque = 2.0;
// Success: the last kUprightSteps states of the episode within kUprightAngle.
constexpr double kUprightAngle = 0.2;
constexpr uint32_t kUprightSteps = 20;
constexpr uint32_t kStateDim = 4;  // theta, theta_dot, t, upright steps in a row

// Expert. With these constants theta'' = 15 sin(theta) + 3 u, which conserves
// E = theta_dot^2 / 2 + 15 cos(theta) at u = 0 (E = 15 at rest upright) and
// gives dE/dt = 3 u theta_dot: pumping u ~ (15 - E) theta_dot swings up, and a
// PD law (needs kp > 5) balances once within kBalanceAngle of upright.
constexpr double kExpertKe = 0.5;
constexpr double kExpertKp = 10.0, kExpertKd = 2.0;
constexpr double kBalanceAngle = 0.6;

class Pendulum : public Env {
 public:
  explicit Pendulum(EnvSpec spec) : Env(std::move(spec)) {}

 protected:
  void do_reset(uint64_t seed, float* obs) override {
    Rng rng(seed);
    th_ = rng.uniform(-kPi, kPi);
    thdot_ = rng.uniform(-1.0, 1.0);
    step_ = 0;
    upright_ = 0;
    write_obs(obs);
  }

  StepResult do_step(const float* act, float* obs) override {
    const double u = std::clamp(static_cast<double>(act[0]), -kMaxTorque, kMaxTorque);
    const double th_n = wrap_angle(th_);
    const double cost = th_n * th_n + 0.1 * thdot_ * thdot_ + 0.001 * u * u;
    thdot_ += (3.0 * kG / (2.0 * kL) * std::sin(th_) + 3.0 / (kM * kL * kL) * u) * kDt;
    thdot_ = std::clamp(thdot_, -kMaxSpeed, kMaxSpeed);
    th_ += thdot_ * kDt;
    ++step_;
    upright_ = std::fabs(wrap_angle(th_)) < kUprightAngle ? upright_ + 1 : 0;
    write_obs(obs);
    StepResult r;
    r.reward = static_cast<float>(-cost);
    // The base class adds the same truncation; success is judged here, where
    // the run of upright steps is known.
    if (step_ >= spec_.horizon) {
      r.end_flags = LFD_END_TRUNCATED;
      if (upright_ >= kUprightSteps) r.end_flags |= LFD_END_SUCCESS;
    }
    return r;
  }

  void do_expert_act(const float* obs, float* act) override {
    const double c = obs[0], s = obs[1], thdot = obs[2];
    const double th = std::atan2(s, c);
    double u;
    if (std::fabs(th) < kBalanceAngle) {
      u = -(kExpertKp * th + kExpertKd * thdot);
    } else {
      const double energy = 0.5 * thdot * thdot + 15.0 * c;
      u = thdot == 0.0 ? kMaxTorque : kExpertKe * (15.0 - energy) * thdot;
    }
    act[0] = static_cast<float>(std::clamp(u, -kMaxTorque, kMaxTorque));
  }

  void do_get_state(double* s) override {
    s[0] = th_;
    s[1] = thdot_;
    s[2] = static_cast<double>(step_);
    s[3] = static_cast<double>(upright_);
  }

  void do_set_state(const double* s, float* obs) override {
    if (s[1] < -kMaxSpeed || s[1] > kMaxSpeed)
      fail(LFD_E_INVALID_ARGUMENT, "state[1] (angular velocity) is %g; env '%s' expects "
           "[-8, 8]", s[1], spec_.name.c_str());
    for (int i : {2, 3})
      if (s[i] < 0.0 || s[i] > spec_.horizon || s[i] != std::floor(s[i]))
        fail(LFD_E_INVALID_ARGUMENT, "state[%d] (%s) is %g; env '%s' expects an integer in "
             "[0, %u]", i, i == 2 ? "step counter" : "upright steps", s[i],
             spec_.name.c_str(), spec_.horizon);
    th_ = s[0];
    thdot_ = s[1];
    step_ = static_cast<uint32_t>(s[2]);
    upright_ = static_cast<uint32_t>(s[3]);
    restore_steps_in_episode(step_);
    write_obs(obs);
  }

 private:
  void write_obs(float* obs) const {
    obs[0] = static_cast<float>(std::cos(th_));
    obs[1] = static_cast<float>(std::sin(th_));
    obs[2] = static_cast<float>(thdot_);
  }

  double th_ = 0.0, thdot_ = 0.0;
  uint32_t step_ = 0, upright_ = 0;
};

}  // namespace

std::unique_ptr<Env> make_pendulum(const Config& cfg) {
  const std::string task = "pendulum";
  ConfigReader r(cfg, builtin_config_owner(task));
  const int64_t horizon = r.get_int("horizon", 200, kUprightSteps, 1000000);
  r.finish();

  Config non_default;
  if (horizon != 200) non_default["horizon"] = std::to_string(horizon);

  EnvSpec spec;
  spec.name = builtin_spec_name(task, non_default);
  spec.obs_dim = 3;
  spec.act_space = ActionSpace::box(1, {-2.0f}, {2.0f});
  spec.horizon = static_cast<uint32_t>(horizon);
  spec.fields = {{"cos_theta", 0, 1}, {"sin_theta", 1, 1}, {"angular_velocity", 2, 1}};
  spec.state_dim = kStateDim;
  spec.has_expert = true;
  return std::make_unique<Pendulum>(std::move(spec));
}

}  // namespace lfd
