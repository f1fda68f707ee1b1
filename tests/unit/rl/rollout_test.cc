#include "rl/rollout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/error.h"
#include "unit/status_of.h"

namespace lfd::rl {
namespace {

using lfd::testing::code_of;

std::unique_ptr<VecEnv> make_vec(const std::string& spec, uint32_t n, uint32_t threads) {
  std::vector<std::unique_ptr<Env>> envs;
  for (uint32_t i = 0; i < n; ++i) envs.push_back(make_env(spec, Config()));
  return std::make_unique<VecEnv>(std::move(envs), threads);
}

ActorCritic pendulum_policy() {
  ActorCriticSpec s;
  s.obs_dim = 3;
  s.act_space = ActionSpace::box(1, {-2}, {2});
  s.hidden = {8};
  Rng rng(11);
  return ActorCritic(s, rng);
}

// A counter env without state access: obs = step / 10, reward 1, horizon 5.
class Counter : public Env {
 public:
  Counter() : Env(make_spec()) {}
  static EnvSpec make_spec() {
    EnvSpec s;
    s.name = "test:counter";
    s.obs_dim = 1;
    s.act_space = ActionSpace::box(1, {-1}, {1});
    s.horizon = 5;
    return s;
  }

 protected:
  void do_reset(uint64_t, float* obs) override {
    t_ = 0;
    obs[0] = 0;
  }
  StepResult do_step(const float*, float* obs) override {
    obs[0] = static_cast<float>(++t_) / 10.0f;
    return StepResult{1.0f, 0};
  }

 private:
  int t_ = 0;
};

CollectorOptions opts(uint32_t steps) {
  CollectorOptions o;
  o.steps = steps;
  o.seed = 5;
  return o;
}

TEST(RolloutTest, TruncationIsBootstrappedAndEpisodesAreCounted) {
  auto vec = make_vec("builtin:pendulum", 2, 1);
  ActorCritic ac = pendulum_policy();
  Collector c(opts(250), 3, 2, vec->spec().state_dim);
  Rng rng(1);
  RolloutBuffer buf;
  RolloutEpisodes eps;
  c.collect(*vec, ac, 0, rng, &buf, &eps);
  ASSERT_EQ(buf.size(), 500u);
  EXPECT_EQ(buf.obs.cols(), 500);
  ASSERT_EQ(eps.returns.size(), 2u);
  EXPECT_EQ(eps.lengths[0], 200u);
  for (size_t k = 0; k < buf.size(); ++k) {
    const bool cut = k / 2 == 199;
    EXPECT_EQ(buf.end_flags[k] != 0, cut) << k;
    if (cut) EXPECT_NE(buf.final_value[k], 0.0f);
    else EXPECT_EQ(buf.final_value[k], 0.0f);
    EXPECT_LE(std::fabs(buf.reward[k]), 10.0f);
  }
  for (Eigen::Index j = 0; j < buf.obs.cols(); ++j)
    EXPECT_LE(buf.obs.col(j).cwiseAbs().maxCoeff(), 10.0f);
  EXPECT_EQ(c.obs_stats().count(), 500.0);
  buf.compute_advantages(0.99f, 0.95f);
  EXPECT_EQ(buf.advantage.size(), 500u);
}

TEST(RolloutTest, RawRewardsWithoutScalingAndEpisodesContinueAcrossRollouts) {
  auto vec = make_vec("builtin:pendulum", 2, 1);
  ActorCritic ac = pendulum_policy();
  CollectorOptions o = opts(150);
  o.normalize_reward = false;
  Collector c(o, 3, 2, vec->spec().state_dim);
  Rng rng(1);
  RolloutBuffer buf;
  RolloutEpisodes eps;
  c.collect(*vec, ac, 0, rng, &buf, &eps);
  for (float r : buf.reward) {
    EXPECT_LE(r, 0.0f);
    EXPECT_GE(r, -17.0f);
  }
  EXPECT_TRUE(eps.returns.empty());
  c.collect(*vec, ac, 1, rng, &buf, &eps);
  // The episodes started in rollout 0 end 50 steps into rollout 1.
  for (uint32_t i = 0; i < 2; ++i) EXPECT_TRUE(buf.end_flags[49 * 2 + i] & LFD_END_TRUNCATED);
  ASSERT_EQ(eps.lengths.size(), 2u);
  EXPECT_EQ(eps.lengths[0], 200u);
}

// Like Counter, with a state (its position) that does not hold the step
// count, as adapter envs' states do not.
class StatefulCounter : public Env {
 public:
  StatefulCounter() : Env(make_spec()) {}
  static EnvSpec make_spec() {
    EnvSpec s = Counter::make_spec();
    s.name = "test:stateful_counter";
    s.state_dim = 1;
    return s;
  }

 protected:
  void do_reset(uint64_t, float* obs) override {
    x_ = 0;
    obs[0] = 0;
  }
  StepResult do_step(const float*, float* obs) override {
    obs[0] = static_cast<float>(++x_) / 10.0f;
    return StepResult{1.0f, 0};
  }
  void do_get_state(double* state) override { state[0] = x_; }
  void do_set_state(const double* state, float* obs) override {
    x_ = static_cast<int>(state[0]);
    obs[0] = static_cast<float>(x_) / 10.0f;
  }

 private:
  int x_ = 0;
};

// Rollouts of 3 steps on a 5-step horizon: the episodes continue across
// rollouts (set_state) and still end at exactly 5 steps. (Before
// continue_episode_at, set_state restarted the horizon count every rollout
// and such episodes never ended.)
TEST(RolloutTest, EpisodesContinuedAcrossRolloutsStillEndAtTheHorizon) {
  std::vector<std::unique_ptr<Env>> envs;
  envs.push_back(std::make_unique<StatefulCounter>());
  VecEnv vec(std::move(envs), 1);
  ActorCriticSpec s;
  s.obs_dim = 1;
  s.act_space = ActionSpace::box(1, {-1}, {1});
  s.hidden = {4};
  Rng init(3);
  ActorCritic ac(s, init);
  CollectorOptions o = opts(3);
  o.normalize_reward = false;
  Collector c(o, 1, 1, 1);
  Rng rng(1);
  RolloutBuffer buf;
  RolloutEpisodes eps;  // over all rollouts (collect reports one rollout's)
  for (uint64_t k = 0; k < 10; ++k) {
    RolloutEpisodes one;
    c.collect(vec, ac, k, rng, &buf, &one);
    eps.lengths.insert(eps.lengths.end(), one.lengths.begin(), one.lengths.end());
    eps.returns.insert(eps.returns.end(), one.returns.begin(), one.returns.end());
  }
  ASSERT_EQ(eps.lengths.size(), 6u);  // 30 steps = 6 episodes of 5
  for (size_t e = 0; e < eps.lengths.size(); ++e) {
    EXPECT_EQ(eps.lengths[e], 5u) << e;
    EXPECT_EQ(eps.returns[e], 5.0) << e;
  }
}

TEST(RolloutTest, RewardScalingDividesByTheRunningReturnStd) {
  auto va = make_vec("builtin:pendulum", 2, 1);
  auto vb = make_vec("builtin:pendulum", 2, 1);
  ActorCritic ac = pendulum_policy();
  CollectorOptions raw_opt = opts(100);
  raw_opt.normalize_reward = false;
  Collector scaled(opts(100), 3, 2, 4), raw(raw_opt, 3, 2, 4);
  Rng ra(4), rb(4);
  RolloutBuffer bs, br;
  RolloutEpisodes es, er;
  scaled.collect(*va, ac, 0, ra, &bs, &es);
  raw.collect(*vb, ac, 0, rb, &br, &er);
  EXPECT_EQ(bs.act, br.act);  // rewards do not change what the policy does
  // Replay the discounted returns and their statistics by hand.
  RunningNormalizer rs(1);
  double g[2] = {0, 0};
  for (uint32_t t = 0; t < 100; ++t) {
    float gf[2];
    for (uint32_t i = 0; i < 2; ++i) {
      g[i] = 0.99f * g[i] + br.reward[t * 2 + i];
      gf[i] = static_cast<float>(g[i]);
    }
    rs.update(gf, 2);
    const double scale = 1.0 / std::sqrt(rs.variance(0) + 1e-8);
    for (uint32_t i = 0; i < 2; ++i) {
      const double want = std::min(10.0, std::max(-10.0, br.reward[t * 2 + i] * scale));
      EXPECT_FLOAT_EQ(bs.reward[t * 2 + i], static_cast<float>(want)) << t;
    }
  }
  EXPECT_EQ(scaled.return_stats().state(), rs.state());
}

TEST(RolloutTest, EnvsWithoutStateStartFreshEveryRollout) {
  std::vector<std::unique_ptr<Env>> envs;
  envs.push_back(std::make_unique<Counter>());
  VecEnv vec(std::move(envs), 1);
  ActorCriticSpec s;
  s.obs_dim = 1;
  s.act_space = ActionSpace::box(1, {-1}, {1});
  s.hidden = {4};
  Rng init(1);
  ActorCritic ac(s, init);
  CollectorOptions o = opts(7);
  o.normalize_obs = false;
  o.normalize_reward = false;
  Collector c(o, 1, 1, 0);
  Rng rng(2);
  RolloutBuffer buf;
  RolloutEpisodes eps;
  for (uint64_t k = 0; k < 2; ++k) {
    c.collect(vec, ac, k, rng, &buf, &eps);
    EXPECT_EQ(buf.obs(0, 0), 0.0f);  // a fresh episode
    EXPECT_TRUE(buf.end_flags[4] & LFD_END_TRUNCATED);
    EXPECT_EQ(buf.obs(0, 6), 0.1f);
    EXPECT_EQ(buf.reward[6], 1.0f);
  }
}

TEST(RolloutTest, ThreadCountDoesNotChangeTheRollout) {
  auto v1 = make_vec("builtin:pendulum", 3, 1);
  auto v3 = make_vec("builtin:pendulum", 3, 3);
  ActorCritic ac = pendulum_policy();
  Collector c1(opts(64), 3, 3, 4), c3(opts(64), 3, 3, 4);
  Rng r1(9), r3(9);
  RolloutBuffer b1, b3;
  RolloutEpisodes e1, e3;
  for (uint64_t k = 0; k < 2; ++k) {
    c1.collect(*v1, ac, k, r1, &b1, &e1);
    c3.collect(*v3, ac, k, r3, &b3, &e3);
    EXPECT_EQ(b1.obs, b3.obs);
    EXPECT_EQ(b1.act, b3.act);
    EXPECT_EQ(b1.reward, b3.reward);
    EXPECT_EQ(b1.log_prob, b3.log_prob);
  }
}

TEST(RolloutTest, SavedCollectorResumesBitForBit) {
  auto va = make_vec("builtin:pendulum", 2, 1);
  ActorCritic ac = pendulum_policy();
  Collector a(opts(120), 3, 2, 4);
  Rng ra(3);
  RolloutBuffer ba, bb;
  RolloutEpisodes ea, eb;
  a.collect(*va, ac, 0, ra, &ba, &ea);
  LearnerState st;
  {
    StateArchive ar = StateArchive::saving(&st);
    a.describe(ar);
  }
  const Rng rb_start = ra;
  a.collect(*va, ac, 1, ra, &ba, &ea);
  a.collect(*va, ac, 2, ra, &ba, &ea);

  auto vb = make_vec("builtin:pendulum", 2, 2);  // fresh envs, other thread count
  Collector b(opts(120), 3, 2, 4);
  StateArchive in = StateArchive::loading(st, "test");
  b.describe(in);
  in.finish();
  Rng rb = rb_start;
  b.collect(*vb, ac, 1, rb, &bb, &eb);
  b.collect(*vb, ac, 2, rb, &bb, &eb);
  EXPECT_EQ(ba.obs, bb.obs);
  EXPECT_EQ(ba.act, bb.act);
  EXPECT_EQ(ba.reward, bb.reward);
  EXPECT_EQ(ba.end_flags, bb.end_flags);
  EXPECT_EQ(ea.returns, eb.returns);
  EXPECT_EQ(a.obs_stats().state(), b.obs_stats().state());

  Collector wrong(opts(120), 3, 3, 4);
  try {
    StateArchive w = StateArchive::loading(st, "test");
    wrong.describe(w);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_FORMAT);
  }
  const LearnerState empty;
  StateArchive none = StateArchive::loading(empty, "test");
  EXPECT_THROW(b.describe(none), Error);
}

TEST(RolloutTest, RejectsMismatchedVectorEnv) {
  auto vec = make_vec("builtin:pendulum", 2, 1);
  ActorCritic ac = pendulum_policy();
  Collector c(opts(10), 3, 3, 4);
  Rng rng(1);
  RolloutBuffer buf;
  RolloutEpisodes eps;
  EXPECT_THROW(c.collect(*vec, ac, 0, rng, &buf, &eps), Error);
  EXPECT_THROW(Collector(opts(0), 3, 1, 0), Error);
}

TEST(CollectorTest, SeedObsStatsAddsExactlyTheGivenObservations) {
  CollectorOptions co;
  co.obs_clip = 5.0;
  Collector col(co, 2, 1, 0);
  nn::Matrix obs(2, 3);
  obs << 1, 2, 3,
         -4, 0, 10;
  col.seed_obs_stats(obs);
  RunningNormalizer want(2, 5.0);
  want.update(obs.data(), 3);  // columns are the normalizer's rows
  EXPECT_EQ(col.obs_stats().state(), want.state());
  EXPECT_DOUBLE_EQ(col.obs_stats().mean()[1], 2.0);
  col.seed_obs_stats(obs);
  EXPECT_EQ(col.obs_stats().count(), 6.0);
  EXPECT_EQ(code_of([&] { col.seed_obs_stats(nn::Matrix(3, 1)); }), LFD_E_DIMENSION);
}

}  // namespace
}  // namespace lfd::rl
