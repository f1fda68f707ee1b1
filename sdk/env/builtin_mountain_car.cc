#include "env/builtin_mountain_car.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "env/builtin_registry.h"

namespace lfd {

namespace {

// Sutton & Barto / Gym MountainCar-v0 and MountainCarContinuous-v0.
constexpr double kMinX = -1.2, kMaxX = 0.6;
constexpr double kMaxSpeed = 0.07;
constexpr double kGoalX = 0.5;           // both variants (Gym's continuous one uses 0.45)
constexpr double kForceDiscrete = 0.001;
constexpr double kPowerContinuous = 0.0015;
constexpr double kGravity = 0.0025;
constexpr uint32_t kStateDim = 3;        // x v t
constexpr float kExpertPush = 0.7f;

class MountainCar : public Env {
 public:
  MountainCar(EnvSpec spec, bool continuous, bool sparse)
      : Env(std::move(spec)), continuous_(continuous), sparse_(sparse) {}

 protected:
  void do_reset(uint64_t seed, float* obs) override {
    Rng rng(seed);
    x_ = rng.uniform(-0.6, -0.4);
    v_ = 0.0;
    step_ = 0;
    write_obs(obs);
  }

  StepResult do_step(const float* act, float* obs) override {
    const double a = act[0];
    const double push = continuous_ ? a * kPowerContinuous : (a - 1.0) * kForceDiscrete;
    v_ += push - kGravity * std::cos(3.0 * x_);
    v_ = std::clamp(v_, -kMaxSpeed, kMaxSpeed);
    x_ += v_;
    x_ = std::clamp(x_, kMinX, kMaxX);
    if (x_ == kMinX && v_ < 0.0) v_ = 0.0;  // inelastic left wall
    ++step_;
    write_obs(obs);

    const bool goal = x_ >= kGoalX && v_ >= 0.0;
    StepResult r;
    if (sparse_)
      r.reward = goal ? 1.0f : 0.0f;
    else if (continuous_)
      r.reward = static_cast<float>((goal ? 100.0 : 0.0) - 0.1 * a * a);
    else
      r.reward = -1.0f;
    if (goal) r.end_flags = LFD_END_TERMINATED | LFD_END_SUCCESS;
    return r;
  }

  // Energy pumping: push the way the car already moves (right when at rest).
  // The continuous push is 0.7, not 1: about as fast (~117 steps) for less
  // action cost, so noise lowers the return instead of raising it.
  void do_expert_act(const float* obs, float* act) override {
    const bool right = obs[1] >= 0.0f;
    if (continuous_)
      act[0] = right ? kExpertPush : -kExpertPush;
    else
      act[0] = right ? 2.0f : 0.0f;
  }

  void do_get_state(double* s) override {
    s[0] = x_;
    s[1] = v_;
    s[2] = static_cast<double>(step_);
  }

  void do_set_state(const double* s, float* obs) override {
    if (s[0] < kMinX || s[0] > kMaxX)
      fail(LFD_E_INVALID_ARGUMENT, "state[0] (position) is %g; env '%s' expects [%g, %g]",
           s[0], spec_.name.c_str(), kMinX, kMaxX);
    if (s[1] < -kMaxSpeed || s[1] > kMaxSpeed)
      fail(LFD_E_INVALID_ARGUMENT, "state[1] (velocity) is %g; env '%s' expects [%g, %g]",
           s[1], spec_.name.c_str(), -kMaxSpeed, kMaxSpeed);
    if (s[2] < 0.0 || s[2] > spec_.horizon || s[2] != std::floor(s[2]))
      fail(LFD_E_INVALID_ARGUMENT, "state[2] (step counter) is %g; env '%s' expects an "
           "integer in [0, %u]", s[2], spec_.name.c_str(), spec_.horizon);
    x_ = s[0];
    v_ = s[1];
    step_ = static_cast<uint32_t>(s[2]);
    restore_steps_in_episode(step_);
    write_obs(obs);
  }

 private:
  void write_obs(float* obs) const {
    obs[0] = static_cast<float>(x_);
    obs[1] = static_cast<float>(v_);
  }

  bool continuous_, sparse_;
  double x_ = 0.0, v_ = 0.0;
  uint32_t step_ = 0;
};

}  // namespace

std::unique_ptr<Env> make_mountain_car(const Config& cfg) {
  const std::string task = "mountain_car";
  ConfigReader r(cfg, builtin_config_owner(task));
  const std::string actions = r.get_choice("actions", "discrete", {"discrete", "continuous"});
  const std::string reward = r.get_choice("reward", "dense", {"dense", "sparse"});
  const bool continuous = actions == "continuous";
  const int64_t default_horizon = continuous ? 999 : 200;
  const int64_t horizon = r.get_int("horizon", default_horizon, 1, 1000000);
  r.finish();

  Config non_default;
  if (continuous) non_default["actions"] = actions;
  if (reward != "dense") non_default["reward"] = reward;
  if (horizon != default_horizon) non_default["horizon"] = std::to_string(horizon);

  EnvSpec spec;
  spec.name = builtin_spec_name(task, non_default);
  spec.obs_dim = 2;
  spec.act_space = continuous ? ActionSpace::box(1, {-1.0f}, {1.0f}) : ActionSpace::discrete(3);
  spec.horizon = static_cast<uint32_t>(horizon);
  spec.fields = {{"position", 0, 1}, {"velocity", 1, 1}};
  spec.state_dim = kStateDim;
  spec.has_expert = true;
  return std::make_unique<MountainCar>(std::move(spec), continuous, reward == "sparse");
}

}  // namespace lfd
