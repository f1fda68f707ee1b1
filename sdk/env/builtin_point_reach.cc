#include "env/builtin_point_reach.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "env/builtin_registry.h"

namespace lfd {

namespace {

// Physics, per step of dt seconds (docs/envs.md):
//   v <- clip_speed((1 - kDamping) v + kAccel * a * dt),  p <- p + v dt,
// then p is clipped to the square and the velocity into a wall is zeroed.
constexpr double kDt = 0.1;
constexpr double kAccel = 2.0;      // units/s^2 per unit of action
constexpr double kDamping = 0.05;   // fraction of velocity lost per step
constexpr double kMaxSpeed = 1.0;   // units/s (Euclidean)
constexpr double kGoalBox = 0.9;    // goals in [-0.9, 0.9]^2
constexpr double kMinStartGoal = 0.3;
// Expert PD gains: a = clip(kp (goal - p) - kd v), damping ratio about 0.8
// (p'' = 2 kp e - (2 kd + 0.5) v); noise-free it needs at most 30 steps.
constexpr double kExpertKp = 2.25;
constexpr double kExpertKd = 1.4;
constexpr uint32_t kStateDim = 7;   // px py vx vy gx gy t

class PointReach : public Env {
 public:
  PointReach(EnvSpec spec, double radius, bool dense)
      : Env(std::move(spec)), radius_(radius), dense_(dense) {}

 protected:
  void do_reset(uint64_t seed, float* obs) override {
    Rng rng(seed);
    for (int i = 0; i < 2; ++i) p_[i] = rng.uniform(-1.0, 1.0);
    // Rejection keeps the draw deterministic; 0.3 is far enough that a start
    // never succeeds on its own (radius is at most 0.25).
    for (int attempt = 0; attempt < 1000; ++attempt) {
      for (int i = 0; i < 2; ++i) g_[i] = rng.uniform(-kGoalBox, kGoalBox);
      if (distance() >= kMinStartGoal) break;
    }
    v_[0] = v_[1] = 0.0;
    step_ = 0;
    write_obs(obs);
  }

  StepResult do_step(const float* act, float* obs) override {
    for (int i = 0; i < 2; ++i)
      v_[i] = (1.0 - kDamping) * v_[i] + kAccel * static_cast<double>(act[i]) * kDt;
    const double speed = std::hypot(v_[0], v_[1]);
    if (speed > kMaxSpeed)
      for (double& v : v_) v *= kMaxSpeed / speed;
    for (int i = 0; i < 2; ++i) {
      p_[i] += v_[i] * kDt;
      if (p_[i] > 1.0) {
        p_[i] = 1.0;
        v_[i] = std::min(v_[i], 0.0);
      } else if (p_[i] < -1.0) {
        p_[i] = -1.0;
        v_[i] = std::max(v_[i], 0.0);
      }
    }
    ++step_;
    write_obs(obs);
    StepResult r;
    const double d = distance();
    const bool success = d < radius_;
    r.reward = dense_ ? static_cast<float>(-d) : (success ? 0.0f : -1.0f);
    if (success) r.end_flags = LFD_END_TERMINATED | LFD_END_SUCCESS;
    return r;
  }

  void do_expert_act(const float* obs, float* act) override {
    for (int i = 0; i < 2; ++i) {
      const double e = static_cast<double>(obs[4 + i]) - obs[i];
      const double u = kExpertKp * e - kExpertKd * static_cast<double>(obs[2 + i]);
      act[i] = static_cast<float>(std::clamp(u, -1.0, 1.0));
    }
  }

  void do_get_state(double* s) override {
    s[0] = p_[0], s[1] = p_[1], s[2] = v_[0], s[3] = v_[1], s[4] = g_[0], s[5] = g_[1];
    s[6] = static_cast<double>(step_);
  }

  void do_set_state(const double* s, float* obs) override {
    const char* names[6] = {"position x", "position y", "velocity x", "velocity y", "goal x",
                            "goal y"};
    for (int i : {0, 1, 4, 5})
      if (s[i] < -1.0 || s[i] > 1.0)
        fail(LFD_E_INVALID_ARGUMENT, "state[%d] (%s) is %g; env '%s' expects [-1, 1]", i,
             names[i], s[i], spec_.name.c_str());
    if (std::hypot(s[2], s[3]) > kMaxSpeed * (1.0 + 1e-9))
      fail(LFD_E_INVALID_ARGUMENT, "state[2..3] (velocity) has speed %g; env '%s' allows at "
           "most %g", std::hypot(s[2], s[3]), spec_.name.c_str(), kMaxSpeed);
    if (s[6] < 0.0 || s[6] > spec_.horizon || s[6] != std::floor(s[6]))
      fail(LFD_E_INVALID_ARGUMENT, "state[6] (step counter) is %g; env '%s' expects an "
           "integer in [0, %u]", s[6], spec_.name.c_str(), spec_.horizon);
    p_[0] = s[0], p_[1] = s[1], v_[0] = s[2], v_[1] = s[3], g_[0] = s[4], g_[1] = s[5];
    step_ = static_cast<uint32_t>(s[6]);
    restore_steps_in_episode(step_);
    write_obs(obs);
  }

 private:
  double distance() const { return std::hypot(p_[0] - g_[0], p_[1] - g_[1]); }
  void write_obs(float* obs) const {
    for (int i = 0; i < 2; ++i) {
      obs[i] = static_cast<float>(p_[i]);
      obs[2 + i] = static_cast<float>(v_[i]);
      obs[4 + i] = static_cast<float>(g_[i]);
    }
  }

  double radius_;
  bool dense_;
  double p_[2] = {0, 0}, v_[2] = {0, 0}, g_[2] = {0, 0};
  uint32_t step_ = 0;
};

}  // namespace

std::unique_ptr<Env> make_point_reach(const Config& cfg) {
  const std::string task = "point_reach";
  ConfigReader r(cfg, builtin_config_owner(task));
  const double radius = r.get_double("radius", 0.05, 0.001, 0.25);
  const int64_t horizon = r.get_int("horizon", 50, 1, 1000000);
  const std::string reward = r.get_choice("reward", "sparse", {"sparse", "dense"});
  r.finish();

  Config non_default;
  if (radius != 0.05) non_default["radius"] = shortest_double_text(radius);
  if (horizon != 50) non_default["horizon"] = std::to_string(horizon);
  if (reward != "sparse") non_default["reward"] = reward;

  EnvSpec spec;
  spec.name = builtin_spec_name(task, non_default);
  spec.obs_dim = 6;
  spec.act_space = ActionSpace::box(2, {-1.0f, -1.0f}, {1.0f, 1.0f});
  spec.horizon = static_cast<uint32_t>(horizon);
  spec.fields = {{"position", 0, 2}, {"velocity", 2, 2}, {"goal", 4, 2}};
  spec.state_dim = kStateDim;
  spec.has_expert = true;
  return std::make_unique<PointReach>(std::move(spec), radius, reward == "dense");
}

}  // namespace lfd
