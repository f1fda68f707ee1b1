#include "env/env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "unit/env/env_test_util.h"

namespace lfd {
namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

// A scriptable env: obs = [seed, t, last action...]; what do_step returns is
// set by the test.
class ToyEnv : public Env {
 public:
  explicit ToyEnv(EnvSpec spec) : Env(std::move(spec)) {}
  static EnvSpec box_spec(uint32_t horizon = 5, uint32_t state_dim = 0) {
    EnvSpec s;
    s.name = "toy";
    s.obs_dim = 2;
    s.act_space = ActionSpace::box(2, {-1.0f, -1.0f}, {1.0f, 1.0f});
    s.horizon = horizon;
    s.state_dim = state_dim;
    return s;
  }
  static EnvSpec discrete_spec() {
    EnvSpec s = box_spec();
    s.act_space = ActionSpace::discrete(3);
    return s;
  }

  float next_reward = 1.0f;
  uint32_t next_flags = 0;
  float next_obs0 = 0.0f;
  float reset_obs0 = 0.0f;
  std::vector<float> seen;
  int steps = 0;
  double state_t = -1;  // what do_set_state restores, if >= 0

 protected:
  void do_reset(uint64_t seed, float* obs) override {
    obs[0] = reset_obs0;
    obs[1] = static_cast<float>(seed);
    steps = 0;
  }
  StepResult do_step(const float* act, float* obs) override {
    seen.assign(act, act + spec_.act_space.dim);
    ++steps;
    obs[0] = next_obs0;
    obs[1] = static_cast<float>(steps);
    return {next_reward, next_flags};
  }
  void do_get_state(double* s) override {
    for (uint32_t i = 0; i < spec_.state_dim; ++i) s[i] = steps;
  }
  void do_set_state(const double* s, float* obs) override {
    steps = static_cast<int>(s[0]);
    obs[0] = 0.0f;
    obs[1] = static_cast<float>(steps);
    if (state_t >= 0) restore_steps_in_episode(static_cast<uint32_t>(state_t));
  }
};

TEST(EnvTest, StepBeforeResetIsStateError) {
  ToyEnv env(ToyEnv::box_spec());
  float act[2] = {0, 0}, obs[2];
  EXPECT_FALSE(env.episode_active());
  EXPECT_LFD_ERROR(env.step(act, obs), LFD_E_STATE, "env 'toy' must be reset before step");
}

TEST(EnvTest, StepAfterEndIsStateError) {
  ToyEnv env(ToyEnv::box_spec());
  float act[2] = {0, 0}, obs[2];
  env.reset(3, obs);
  env.next_flags = LFD_END_TERMINATED;
  StepResult r = env.step(act, obs);
  EXPECT_EQ(r.end_flags, LFD_END_TERMINATED);
  EXPECT_FALSE(env.episode_active());
  EXPECT_LFD_ERROR(env.step(act, obs), LFD_E_STATE, "episode has ended; call reset");
  env.next_flags = 0;
  env.reset(4, obs);
  EXPECT_TRUE(env.episode_active());
  EXPECT_EQ(env.steps_in_episode(), 0u);
  EXPECT_NO_THROW(env.step(act, obs));
}

TEST(EnvTest, ContinueEpisodeAtMovesTheHorizonCount) {
  EnvSpec spec = ToyEnv::box_spec();
  spec.horizon = 4;
  ToyEnv env(spec);
  float act[2] = {0, 0}, obs[2];
  EXPECT_LFD_ERROR(env.continue_episode_at(1), LFD_E_STATE, "no active episode");
  env.reset(1, obs);
  EXPECT_LFD_ERROR(env.continue_episode_at(4), LFD_E_INVALID_ARGUMENT, "step 4 of a 4-step");
  EXPECT_EQ(env.steps_in_episode(), 0u);
  env.continue_episode_at(3);
  EXPECT_EQ(env.step(act, obs).end_flags, LFD_END_TRUNCATED);
}

TEST(EnvTest, ResetWritesObservationAndCounts) {
  ToyEnv env(ToyEnv::box_spec());
  float act[2] = {0, 0}, obs[2];
  env.reset(42, obs);
  EXPECT_EQ(obs[1], 42.0f);
  env.step(act, obs);
  env.step(act, obs);
  EXPECT_EQ(env.steps_in_episode(), 2u);
}

TEST(EnvTest, NonFiniteResetObservationIsNumeric) {
  ToyEnv env(ToyEnv::box_spec());
  float obs[2], act[2] = {0, 0};
  env.reset_obs0 = kInf;
  EXPECT_LFD_ERROR(env.reset(1, obs), LFD_E_NUMERIC, "non-finite observation at reset");
  EXPECT_FALSE(env.episode_active());
  EXPECT_LFD_ERROR(env.step(act, obs), LFD_E_STATE, "must be reset before step");
}

TEST(EnvTest, NaNActionIsNumericAndChangesNothing) {
  ToyEnv env(ToyEnv::box_spec());
  float obs[2];
  env.reset(1, obs);
  float act[2] = {0.0f, kNaN};
  EXPECT_LFD_ERROR(env.step(act, obs), LFD_E_NUMERIC, "act[1] is NaN");
  float inf_act[2] = {-kInf, 0.0f};
  EXPECT_LFD_ERROR(env.step(inf_act, obs), LFD_E_NUMERIC, "act[0] is infinite");
  EXPECT_EQ(env.steps, 0);
  EXPECT_EQ(env.steps_in_episode(), 0u);
  EXPECT_TRUE(env.episode_active());
}

TEST(EnvTest, BadDiscreteIndexIsInvalidArgument) {
  ToyEnv env(ToyEnv::discrete_spec());
  float obs[2];
  env.reset(1, obs);
  for (float bad : {3.0f, -1.0f, 0.5f}) {
    float act[1] = {bad};
    EXPECT_LFD_ERROR(env.step(act, obs), LFD_E_INVALID_ARGUMENT, "integer index in 0..2");
  }
  float nan_act[1] = {kNaN};
  EXPECT_LFD_ERROR(env.step(nan_act, obs), LFD_E_NUMERIC, "NaN");
  float ok[1] = {2.0f};
  env.step(ok, obs);
  ASSERT_EQ(env.seen.size(), 1u);
  EXPECT_EQ(env.seen[0], 2.0f);
}

TEST(EnvTest, BoxActionsAreClippedOnACopy) {
  ToyEnv env(ToyEnv::box_spec());
  float obs[2];
  env.reset(1, obs);
  const float act[2] = {5.0f, -0.25f};
  env.step(act, obs);
  ASSERT_EQ(env.seen.size(), 2u);
  EXPECT_EQ(env.seen[0], 1.0f);
  EXPECT_EQ(env.seen[1], -0.25f);
  EXPECT_EQ(act[0], 5.0f);  // the caller's array is untouched
}

TEST(EnvTest, NonFiniteObservationEndsWithSimFailure) {
  ToyEnv env(ToyEnv::box_spec());
  float obs[2], act[2] = {0, 0};
  env.reset(1, obs);
  env.next_obs0 = kNaN;
  env.next_flags = LFD_END_TERMINATED | LFD_END_SUCCESS;  // not trusted after a NaN
  const StepResult r = env.step(act, obs);
  EXPECT_EQ(r.end_flags, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
  EXPECT_EQ(r.reward, 0.0f);
  EXPECT_EQ(obs[0], 0.0f);  // replaced
  EXPECT_EQ(obs[1], 1.0f);  // finite values kept
  EXPECT_FALSE(env.episode_active());
}

TEST(EnvTest, NonFiniteRewardEndsWithSimFailure) {
  ToyEnv env(ToyEnv::box_spec());
  float obs[2], act[2] = {0, 0};
  env.reset(1, obs);
  env.next_reward = -kInf;
  const StepResult r = env.step(act, obs);
  EXPECT_EQ(r.end_flags, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
  EXPECT_EQ(r.reward, 0.0f);
  EXPECT_FALSE(env.episode_active());
}

TEST(EnvTest, HorizonTruncatesExactlyAtTheHorizon) {
  ToyEnv env(ToyEnv::box_spec(/*horizon=*/5));
  float obs[2], act[2] = {0, 0};
  env.reset(1, obs);
  for (int t = 1; t <= 4; ++t) {
    EXPECT_EQ(env.step(act, obs).end_flags, 0u) << "step " << t;
    EXPECT_TRUE(env.episode_active());
  }
  EXPECT_EQ(env.step(act, obs).end_flags, LFD_END_TRUNCATED);
  EXPECT_EQ(env.steps_in_episode(), 5u);
  EXPECT_FALSE(env.episode_active());
}

TEST(EnvTest, TerminationAtTheHorizonIsNotTruncation) {
  ToyEnv env(ToyEnv::box_spec(/*horizon=*/1));
  float obs[2], act[2] = {0, 0};
  env.reset(1, obs);
  env.next_flags = LFD_END_TERMINATED | LFD_END_SUCCESS;
  EXPECT_EQ(env.step(act, obs).end_flags, LFD_END_TERMINATED | LFD_END_SUCCESS);
}

TEST(EnvTest, EndFlagsAreNormalized) {
  struct Case {
    uint32_t task, expected;
  };
  const Case cases[] = {
      {LFD_END_SUCCESS, LFD_END_TERMINATED | LFD_END_SUCCESS},
      {LFD_END_SIM_FAILURE, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE},
      {LFD_END_TRUNCATED | LFD_END_SUCCESS, LFD_END_TRUNCATED | LFD_END_SUCCESS},
      {0x30u, 0u},
  };
  for (const Case& c : cases) {
    ToyEnv env(ToyEnv::box_spec());
    float obs[2], act[2] = {0, 0};
    env.reset(1, obs);
    env.next_flags = c.task;
    EXPECT_EQ(env.step(act, obs).end_flags, c.expected) << c.task;
    EXPECT_EQ(env.episode_active(), c.expected == 0u);
  }
}

TEST(EnvTest, ZeroHorizonNeverTruncates) {
  ToyEnv env(ToyEnv::box_spec(/*horizon=*/0));
  float obs[2], act[2] = {0, 0};
  env.reset(1, obs);
  for (int t = 0; t < 1000; ++t) ASSERT_EQ(env.step(act, obs).end_flags, 0u);
}

TEST(EnvTest, DefaultsAreUnsupportedNamingTheEnv) {
  ToyEnv env(ToyEnv::box_spec());
  float obs[2] = {0, 0}, act[2];
  double state[1];
  EXPECT_LFD_ERROR(env.expert_act(obs, act), LFD_E_UNSUPPORTED,
                   "env 'toy' has no scripted expert");
  EXPECT_LFD_ERROR(env.get_state(state), LFD_E_UNSUPPORTED, "env 'toy' does not support");
  EXPECT_LFD_ERROR(env.set_state(state, obs), LFD_E_UNSUPPORTED, "env 'toy' does not support");
}

TEST(EnvTest, ExpertRejectsNonFiniteObservation) {
  ToyEnv env(ToyEnv::box_spec());
  float obs[2] = {kNaN, 0}, act[2];
  EXPECT_LFD_ERROR(env.expert_act(obs, act), LFD_E_NUMERIC, "obs[0] is NaN");
}

TEST(EnvTest, NullPointersAreInvalidArgument) {
  ToyEnv env(ToyEnv::box_spec());
  float obs[2], act[2] = {0, 0};
  EXPECT_LFD_ERROR(env.reset(1, nullptr), LFD_E_INVALID_ARGUMENT, "obs is NULL");
  env.reset(1, obs);
  EXPECT_LFD_ERROR(env.step(nullptr, obs), LFD_E_INVALID_ARGUMENT, "act is NULL");
  EXPECT_LFD_ERROR(env.step(act, nullptr), LFD_E_INVALID_ARGUMENT, "obs is NULL");
}

TEST(EnvTest, GetStateNeedsAReset) {
  ToyEnv env(ToyEnv::box_spec(5, /*state_dim=*/1));
  double state[1];
  EXPECT_LFD_ERROR(env.get_state(state), LFD_E_STATE, "must be reset before get_state");
}

TEST(EnvTest, SetStateReactivatesAndRestartsTheCount) {
  ToyEnv env(ToyEnv::box_spec(/*horizon=*/3, /*state_dim=*/1));
  float obs[2], act[2] = {0, 0};
  env.reset(1, obs);
  env.step(act, obs);
  env.step(act, obs);
  EXPECT_EQ(env.step(act, obs).end_flags, LFD_END_TRUNCATED);
  const double state[1] = {1.0};
  env.set_state(state, obs);
  EXPECT_TRUE(env.episode_active());
  EXPECT_EQ(env.steps_in_episode(), 0u);  // the toy does not restore its counter
  EXPECT_EQ(obs[1], 1.0f);
  EXPECT_EQ(env.step(act, obs).end_flags, 0u);
}

TEST(EnvTest, SetStateMayRestoreTheStepCounter) {
  ToyEnv env(ToyEnv::box_spec(/*horizon=*/3, /*state_dim=*/1));
  float obs[2], act[2] = {0, 0};
  env.state_t = 2;
  const double state[1] = {0.0};
  env.set_state(state, obs);  // no reset needed
  EXPECT_EQ(env.steps_in_episode(), 2u);
  EXPECT_EQ(env.step(act, obs).end_flags, LFD_END_TRUNCATED);
}

TEST(EnvTest, SetStateRejectsNonFiniteState) {
  ToyEnv env(ToyEnv::box_spec(5, /*state_dim=*/1));
  float obs[2];
  const double state[1] = {std::nan("")};
  EXPECT_LFD_ERROR(env.set_state(state, obs), LFD_E_NUMERIC, "state[0] is NaN");
  EXPECT_FALSE(env.episode_active());
}

}  // namespace
}  // namespace lfd
