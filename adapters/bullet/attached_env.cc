#include "attached_env.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "adapter_error.h"
#include "adapter_rng.h"
#include "bt_mapping.h"
#include "bt_world_mapping.h"
#include "world_bodies.h"

namespace lfd_bullet {

namespace {

using lfd_adapter::raise;

class AttachedEnv : public lfd_adapter::AdapterEnv {
 public:
  AttachedEnv(btDiscreteDynamicsWorld* world, const Mapping& m, lfd_adapter::Options& opts)
      : world_(world), map_(world, m) {
    const uint32_t horizon = static_cast<uint32_t>(opts.get_int(
        "horizon", m.horizon, 0, 100000000, "steps per episode (0 = none; default: mapping)"));
    limits_ = read_body_limits(opts);
    const WorldBodies& bodies = map_.bodies();
    initial_.assign(bodies.state_dim(), 0.0);
    bodies.get(initial_.data());
    start_ = initial_;
    pre_state_ = initial_;
    shape_ = map_.env_shape("bullet:attached", horizon);
    shape_.state_dim = bodies.state_dim() + 1 + map_.state_dim();
    last_obs_.assign(shape_.obs_dim, 0.0f);
  }

  const lfd_adapter::EnvShape& shape() const override { return shape_; }

  // The state captured at attach time, plus the reset_noise lines' noise and
  // the uniform goals, both drawn from the seed.
  void reset(uint64_t seed, float* obs) override {
    std::copy(initial_.begin(), initial_.end(), start_.begin());
    lfd_adapter::Rng rng(seed);
    map_.randomize(start_.data(), rng);
    map_.bodies().set(start_.data());
    map_.begin_episode();
    t_ = 0;
    observe(obs);
  }

  void step(const float* act, float* obs, float* reward, uint32_t* end_flags) override {
    WorldBodies& bodies = map_.bodies();
    bodies.get(pre_state_.data());
    bool ok = bodies.healthy(limits_.max_position, limits_.max_velocity);
    const btScalar dt = static_cast<btScalar>(map_.timestep());
    for (int k = 0; ok && k < map_.substeps(); ++k) {
      map_.apply(act);
      world_->stepSimulation(dt, 0, dt);
      ok = bodies.healthy(limits_.max_position, limits_.max_velocity);
    }
    if (!ok) {
      bodies.set(pre_state_.data());
      std::copy(last_obs_.begin(), last_obs_.end(), obs);
      *reward = 0.0f;
      *end_flags = LFD_END_TRUNCATED | LFD_END_SIM_FAILURE;
      return;
    }
    ++t_;
    uint32_t flags = map_.end_flags();
    if (shape_.horizon != 0 && t_ >= shape_.horizon && !(flags & LFD_END_TERMINATED))
      flags |= LFD_END_TRUNCATED;
    *reward = static_cast<float>(map_.reward(act));
    *end_flags = flags;
    observe(obs);
  }

  // State: every dynamic body of the world (WorldBodies), the step count,
  // then the mapping's success streak and goals (WorldMapping::state_dim).
  void get_state(double* state) override {
    const uint32_t n = map_.bodies().state_dim();
    map_.bodies().get(state);
    state[n] = t_;
    map_.get_state(state + n + 1);
  }

  void set_state(const double* state, float* obs) override {
    const uint32_t n = map_.bodies().state_dim();
    const double t = state[n];
    if (!(t >= 0 && t <= 1e9))
      raise(LFD_E_INVALID_ARGUMENT, "state[%u] (the step count) is %g; expected 0..1e9", n, t);
    map_.check_state(state + n + 1);
    map_.bodies().set(state);  // checks the rotations before it changes anything
    map_.set_state(state + n + 1);
    t_ = static_cast<uint32_t>(t);
    observe(obs);
  }

  void set_goal(const char* name, const double* values, uint32_t n, float* obs) override {
    map_.goals().set(name, values, n);
    if (obs != nullptr) observe(obs);
  }

 private:
  void observe(float* obs) {
    map_.observe(obs);
    std::copy(obs, obs + shape_.obs_dim, last_obs_.begin());
  }

  btDiscreteDynamicsWorld* world_;
  WorldMapping map_;
  BodyLimits limits_;
  std::vector<double> initial_, start_, pre_state_;
  std::vector<float> last_obs_;
  lfd_adapter::EnvShape shape_;
  uint32_t t_ = 0;
};

}  // namespace

std::unique_ptr<lfd_adapter::AdapterEnv> make_attached_env(btDiscreteDynamicsWorld* world,
                                                           const std::string& mapping,
                                                           lfd_adapter::Options& opts) {
  const Mapping m = parse_mapping(mapping);
  return std::make_unique<AttachedEnv>(world, m, opts);
}

}  // namespace lfd_bullet
