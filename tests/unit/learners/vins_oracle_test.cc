#include "learners/vins/vins_oracle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "env/env.h"
#include "nn/network_data.h"
#include "unit/status_of.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

// V(x) = -(|x0 - c0| + |x1 - c1|): minus the l1 distance of the position to c,
// exactly, with one hidden ReLU layer.
nn::Mlp minus_distance_to(float c0, float c1) {
  NetworkData d;
  d.name = "value";
  LayerData h;
  h.in = 2;
  h.out = 4;
  h.activation = Activation::kRelu;
  h.weight = {1, 0, -1, 0, 0, 1, 0, -1};
  h.bias = {-c0, c0, -c1, c1};
  LayerData o;
  o.in = 4;
  o.out = 1;
  o.weight = {-1, -1, -1, -1};
  o.bias = {0};
  d.layers = {h, o};
  return nn::Mlp::from_data(d);
}

// point_reach: obs px py vx vy gx gy; the model sees position and velocity,
// the value the position.
VinsShootParams params(bool zero_base) {
  VinsShootParams p;
  p.k = 16;
  p.alpha = 0.8f;
  p.zero_base = zero_base;
  p.model_idx = {0, 1, 2, 3};
  p.value_pos = {0, 1};
  return p;
}

// A few steps into an episode, so the step count matters.
std::unique_ptr<Env> started_env(std::vector<float>* obs) {
  auto env = make_env("builtin:point_reach", Config());
  obs->resize(env->spec().obs_dim);
  env->reset(3, obs->data());
  const float a[2] = {0.5f, -0.3f};
  for (int i = 0; i < 4; ++i) env->step(a, obs->data());
  return env;
}

TEST(VinsOracleTest, LeavesTheEnvAsItWas) {
  std::vector<float> obs;
  auto env = started_env(&obs);
  const uint32_t sd = env->spec().state_dim;
  std::vector<double> before(sd), after(sd);
  env->get_state(before.data());
  const uint32_t t = env->steps_in_episode();
  ASSERT_EQ(t, 4u);
  const nn::Mlp v = minus_distance_to(0.2f, 0.4f);
  const float base[2] = {0.1f, 0.1f};
  float act[2];
  Rng rng(5);
  vins_shoot_oracle(params(false), v, *env, obs.data(), base, act, rng);
  env->get_state(after.data());
  EXPECT_EQ(before, after);
  EXPECT_EQ(env->steps_in_episode(), t);
  EXPECT_TRUE(env->episode_active());
  // The caller steps on from there, and the horizon still counts from t.
  std::vector<float> o2(obs.size());
  env->step(act, o2.data());
  EXPECT_EQ(env->steps_in_episode(), t + 1);
}

TEST(VinsOracleTest, PicksTheCandidateWhoseTrueNextStateIsBest) {
  for (bool zero_base : {false, true}) {
    std::vector<float> obs;
    auto env = started_env(&obs);
    std::vector<double> s(env->spec().state_dim);
    env->get_state(s.data());
    const VinsShootParams p = params(zero_base);
    const float target[2] = {-0.7f, 0.9f};
    const nn::Mlp v = minus_distance_to(target[0], target[1]);
    const float base[2] = {-0.4f, 0.6f};
    Rng rng(11), copy = rng;
    float act[2];
    vins_shoot_oracle(p, v, *env, obs.data(), base, act, rng);

    // Independently: the same candidates, each stepped on a fresh env from s.
    auto other = make_env("builtin:point_reach", Config());
    std::vector<float> o(obs.size());
    double best = -1e9;
    float best_a[2] = {0, 0};
    double worst = 1e9;
    for (uint32_t i = 0; i < p.k; ++i) {
      float a[2];
      for (int d = 0; d < 2; ++d) {
        a[d] = (zero_base ? 0.0f : base[d]) + p.alpha * static_cast<float>(copy.uniform(-1, 1));
        a[d] = std::max(-1.0f, std::min(1.0f, a[d]));
      }
      other->reset(0, o.data());
      other->set_state(s.data(), o.data());
      other->step(a, o.data());
      const double score = -(std::fabs(o[0] - target[0]) + std::fabs(o[1] - target[1]));
      if (score > best) {
        best = score;
        best_a[0] = a[0];
        best_a[1] = a[1];
      }
      worst = std::min(worst, score);
    }
    EXPECT_EQ(act[0], best_a[0]) << "zero_base " << zero_base;
    EXPECT_EQ(act[1], best_a[1]) << "zero_base " << zero_base;
    EXPECT_GT(best, worst + 1e-3);  // the choice matters
    // A value pointing the other way picks another candidate.
    Rng rng2(11);
    float act2[2];
    vins_shoot_oracle(p, minus_distance_to(0.9f, -0.9f), *env, obs.data(), base, act2, rng2);
    EXPECT_TRUE(act2[0] != act[0] || act2[1] != act[1]);
  }
}

// An env without get_state/set_state.
class Stateless : public Env {
 public:
  Stateless() : Env([] {
    EnvSpec s;
    s.name = "test:stateless";
    s.obs_dim = 6;
    s.act_space = ActionSpace::box(2, {-1.0f, -1.0f}, {1.0f, 1.0f});
    s.horizon = 10;
    return s;
  }()) {}

 protected:
  void do_reset(uint64_t, float* obs) override {
    for (int i = 0; i < 6; ++i) obs[i] = 0;
  }
  StepResult do_step(const float*, float* obs) override {
    for (int i = 0; i < 6; ++i) obs[i] = 0;
    return StepResult();
  }
};

TEST(VinsOracleTest, NeedsStateSupportAndAnActiveEpisode) {
  Stateless env;
  float obs[6], act[2];
  const float base[2] = {0, 0};
  env.reset(0, obs);
  Rng rng(1);
  const nn::Mlp v = minus_distance_to(0, 0);
  try {
    vins_shoot_oracle(params(false), v, env, obs, base, act, rng);
    FAIL() << "expected LFD_E_UNSUPPORTED";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_UNSUPPORTED);
    EXPECT_NE(std::string(e.what()).find("set_state"), std::string::npos) << e.what();
  }
  auto pr = make_env("builtin:point_reach", Config());
  EXPECT_EQ(code_of([&] { vins_shoot_oracle(params(false), v, *pr, obs, base, act, rng); }),
            LFD_E_STATE);
  pr->reset(1, obs);
  VinsShootParams bad = params(false);
  bad.value_pos = {0, 1, 2};  // three value inputs for a two-input value
  EXPECT_EQ(code_of([&] { vins_shoot_oracle(bad, v, *pr, obs, base, act, rng); }),
            LFD_E_DIMENSION);
}

}  // namespace
}  // namespace lfd
