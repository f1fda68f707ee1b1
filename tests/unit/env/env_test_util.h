// Helpers shared by the env unit tests: error matching, the recorder's noise
// model, and expert roll-outs.
#ifndef LFD_TESTS_UNIT_ENV_ENV_TEST_UTIL_H_
#define LFD_TESTS_UNIT_ENV_ENV_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "env/env.h"

// Runs `stmt`, expects an lfd::Error with `status` whose message contains `text`.
#define EXPECT_LFD_ERROR(stmt, status, text)                                        \
  do {                                                                            \
    try {                                                                         \
      stmt;                                                                       \
      ADD_FAILURE() << "expected lfd::Error " << #status << " from " #stmt;      \
    } catch (const lfd::Error& e_) {                                              \
      EXPECT_EQ(e_.code(), status) << e_.what();                                  \
      EXPECT_NE(std::string(e_.what()).find(text), std::string::npos)             \
          << "message: " << e_.what() << "\nexpected to contain: " << (text);     \
    }                                                                             \
  } while (0)

namespace lfd {
namespace envtest {

// The recorder's noise: Gaussian with std noise * (high - low) / 2 on box
// actions (then clipped by the env), a uniform random choice with
// probability `noise` for discrete ones.
inline void add_noise(const EnvSpec& spec, double noise, Rng& rng, float* act) {
  const ActionSpace& s = spec.act_space;
  if (noise <= 0.0) return;
  if (s.is_discrete()) {
    if (rng.uniform() < noise) act[0] = static_cast<float>(rng.uniform_int(s.n));
    return;
  }
  for (uint32_t i = 0; i < s.dim; ++i) {
    const double half = 0.5 * (static_cast<double>(s.high[i]) - s.low[i]);
    act[i] = static_cast<float>(act[i] + noise * half * rng.normal());
  }
}

struct Episode {
  double ret = 0.0;
  uint32_t length = 0;
  uint32_t end_flags = 0;
  bool success() const { return (end_flags & LFD_END_SUCCESS) != 0; }
};

inline Episode run_expert(Env& env, uint64_t seed, double noise, uint64_t noise_seed) {
  const EnvSpec& spec = env.spec();
  std::vector<float> obs(spec.obs_dim), act(spec.act_space.dim);
  Rng rng(noise_seed);
  Episode ep;
  env.reset(seed, obs.data());
  while (env.episode_active()) {
    env.expert_act(obs.data(), act.data());
    add_noise(spec, noise, rng, act.data());
    const StepResult r = env.step(act.data(), obs.data());
    ep.ret += r.reward;
    ++ep.length;
    ep.end_flags = r.end_flags;
  }
  return ep;
}

struct Summary {
  double success_rate = 0.0, mean_return = 0.0, mean_length = 0.0;
};

inline Summary evaluate_expert(Env& env, int episodes, double noise, uint64_t seed0 = 1000) {
  Summary s;
  for (int i = 0; i < episodes; ++i) {
    const Episode ep = run_expert(env, seed0 + static_cast<uint64_t>(i), noise,
                                  7777 + static_cast<uint64_t>(i));
    s.success_rate += ep.success() ? 1.0 : 0.0;
    s.mean_return += ep.ret;
    s.mean_length += ep.length;
  }
  s.success_rate /= episodes;
  s.mean_return /= episodes;
  s.mean_length /= episodes;
  return s;
}

// Steps `warmup` expert steps from reset(seed), saves the state, records
// `steps` more (noisy expert), restores, replays the same actions, and
// expects bit-identical observations, rewards and flags.
inline void expect_state_round_trip(Env& env, uint64_t seed, int warmup, int steps,
                                    double noise) {
  const EnvSpec& spec = env.spec();
  ASSERT_GT(spec.state_dim, 0u);
  std::vector<float> obs(spec.obs_dim), act(spec.act_space.dim);
  Rng rng(seed + 1);
  env.reset(seed, obs.data());
  for (int t = 0; t < warmup && env.episode_active(); ++t) {
    env.expert_act(obs.data(), act.data());
    add_noise(spec, noise, rng, act.data());
    env.step(act.data(), obs.data());
  }
  ASSERT_TRUE(env.episode_active());
  std::vector<double> state(spec.state_dim);
  env.get_state(state.data());
  const std::vector<float> saved_obs = obs;
  const uint32_t saved_t = env.steps_in_episode();
  std::vector<std::vector<float>> acts, obs_seq;
  std::vector<StepResult> results;
  for (int t = 0; t < steps && env.episode_active(); ++t) {
    env.expert_act(obs.data(), act.data());
    add_noise(spec, noise, rng, act.data());
    acts.push_back(act);
    results.push_back(env.step(act.data(), obs.data()));
    obs_seq.push_back(obs);
  }
  env.reset(seed + 12345, obs.data());  // disturb, then restore
  env.set_state(state.data(), obs.data());
  EXPECT_EQ(obs, saved_obs);
  EXPECT_EQ(env.steps_in_episode(), saved_t);
  EXPECT_TRUE(env.episode_active());
  for (size_t t = 0; t < acts.size(); ++t) {
    const StepResult r = env.step(acts[t].data(), obs.data());
    ASSERT_EQ(obs, obs_seq[t]) << "step " << t;
    ASSERT_EQ(r.reward, results[t].reward) << "step " << t;
    ASSERT_EQ(r.end_flags, results[t].end_flags) << "step " << t;
  }
  std::vector<double> again(spec.state_dim);
  env.get_state(again.data());
  env.set_state(state.data(), obs.data());
  std::vector<double> back(spec.state_dim);
  env.get_state(back.data());
  EXPECT_EQ(back, state);
}

// Same seed, same actions => same observations; `other` seed differs.
inline void expect_deterministic_reset(Env& env, uint64_t seed, uint64_t other) {
  const EnvSpec& spec = env.spec();
  auto roll = [&](uint64_t s) {
    std::vector<float> obs(spec.obs_dim), act(spec.act_space.dim), all;
    env.reset(s, obs.data());
    all = obs;
    for (int t = 0; t < 20 && env.episode_active(); ++t) {
      env.expert_act(obs.data(), act.data());
      const StepResult r = env.step(act.data(), obs.data());
      all.insert(all.end(), obs.begin(), obs.end());
      all.push_back(r.reward);
    }
    return all;
  };
  const std::vector<float> a = roll(seed), b = roll(seed), c = roll(other);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

}  // namespace envtest
}  // namespace lfd

#endif  // LFD_TESTS_UNIT_ENV_ENV_TEST_UTIL_H_
