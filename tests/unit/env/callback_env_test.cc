#include "env/callback_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "unit/env/env_test_util.h"

namespace lfd {
namespace {

// A 1-D host simulator: x += a each step; state = {x, steps}.
struct Host {
  double x = 0.0;
  int steps = 0;
  int resets = 0;
  int destroyed = 0;
  int32_t fail_reset = 0, fail_step = 0, fail_get = 0, fail_set = 0;
  bool nan_obs = false;
  bool throw_in_step = false;
  uint32_t flags = 0;
  float last_act = 0.0f;
};

int32_t host_reset(uint64_t seed, float* obs, void* user) {
  Host* h = static_cast<Host*>(user);
  if (h->fail_reset) return h->fail_reset;
  h->x = static_cast<double>(seed);
  h->steps = 0;
  ++h->resets;
  obs[0] = static_cast<float>(h->x);
  obs[1] = 0.0f;
  return 0;
}

int32_t host_step(const float* act, float* obs, float* reward, uint32_t* flags, void* user) {
  Host* h = static_cast<Host*>(user);
  if (h->throw_in_step) throw std::runtime_error("host bug");
  if (h->fail_step) return h->fail_step;
  h->last_act = act[0];
  h->x += act[0];
  ++h->steps;
  obs[0] = h->nan_obs ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(h->x);
  obs[1] = static_cast<float>(h->steps);
  *reward = static_cast<float>(-std::fabs(h->x));
  *flags = h->flags;
  return 0;
}

int32_t host_get_state(double* s, void* user) {
  Host* h = static_cast<Host*>(user);
  if (h->fail_get) return h->fail_get;
  s[0] = h->x;
  s[1] = h->steps;
  return 0;
}

int32_t host_set_state(const double* s, float* obs, void* user) {
  Host* h = static_cast<Host*>(user);
  if (h->fail_set) return h->fail_set;
  h->x = s[0];
  h->steps = static_cast<int>(s[1]);
  obs[0] = static_cast<float>(h->x);
  obs[1] = static_cast<float>(h->steps);
  return 0;
}

void host_destroy(void* user) { ++static_cast<Host*>(user)->destroyed; }

const float kLow[1] = {-1.0f}, kHigh[1] = {1.0f};

lfd_env_callbacks box_callbacks() {
  lfd_env_callbacks cb;
  std::memset(&cb, 0, sizeof cb);
  cb.struct_size = sizeof cb;
  cb.obs_dim = 2;
  cb.act_dim = 1;
  cb.action_kind = LFD_SPACE_BOX;
  cb.n_actions = 0;
  cb.horizon = 4;
  cb.state_dim = 2;
  cb.action_low = kLow;
  cb.action_high = kHigh;
  cb.name = "host_line";
  cb.reset = host_reset;
  cb.step = host_step;
  cb.get_state = host_get_state;
  cb.set_state = host_set_state;
  cb.destroy = host_destroy;
  return cb;
}

TEST(CallbackEnvTest, SpecComesFromTheStruct) {
  Host h;
  auto env = make_callback_env(box_callbacks(), &h);
  const EnvSpec& s = env->spec();
  EXPECT_EQ(s.name, "host_line");
  EXPECT_EQ(s.obs_dim, 2u);
  EXPECT_EQ(s.act_space.kind, static_cast<uint32_t>(LFD_SPACE_BOX));
  EXPECT_EQ(s.act_space.dim, 1u);
  EXPECT_EQ(s.act_space.low, std::vector<float>{-1.0f});
  EXPECT_EQ(s.act_space.high, std::vector<float>{1.0f});
  EXPECT_EQ(s.horizon, 4u);
  EXPECT_EQ(s.state_dim, 2u);
  EXPECT_FALSE(s.has_expert);
}

TEST(CallbackEnvTest, BoundsAndNameAreCopied) {
  Host h;
  float low[1] = {-1.0f}, high[1] = {1.0f};
  char name[16] = "temp_name";
  lfd_env_callbacks cb = box_callbacks();
  cb.action_low = low;
  cb.action_high = high;
  cb.name = name;
  auto env = make_callback_env(cb, &h);
  low[0] = -5.0f;
  high[0] = 5.0f;
  name[0] = 'X';
  EXPECT_EQ(env->spec().name, "temp_name");
  float obs[2], act[1] = {3.0f};
  env->reset(0, obs);
  env->step(act, obs);
  EXPECT_EQ(h.last_act, 1.0f);  // clipped with the copied bounds
}

TEST(CallbackEnvTest, StepsThroughTheHost) {
  Host h;
  auto env = make_callback_env(box_callbacks(), &h);
  float obs[2], act[1] = {0.5f};
  env->reset(2, obs);
  EXPECT_EQ(obs[0], 2.0f);
  StepResult r = env->step(act, obs);
  EXPECT_EQ(obs[0], 2.5f);
  EXPECT_EQ(r.reward, -2.5f);
  EXPECT_EQ(r.end_flags, 0u);
  env->step(act, obs);
  env->step(act, obs);
  EXPECT_EQ(env->step(act, obs).end_flags, LFD_END_TRUNCATED);  // horizon 4, applied by lfd
}

TEST(CallbackEnvTest, DestroyIsCalledExactlyOnce) {
  Host h;
  {
    auto env = make_callback_env(box_callbacks(), &h);
    float obs[2];
    env->reset(0, obs);
    EXPECT_EQ(h.destroyed, 0);
  }
  EXPECT_EQ(h.destroyed, 1);
  // A rejected table never owns the host: destroy is not called.
  lfd_env_callbacks cb = box_callbacks();
  cb.obs_dim = 0;
  EXPECT_THROW(make_callback_env(cb, &h), Error);
  EXPECT_EQ(h.destroyed, 1);
  // destroy is optional.
  cb = box_callbacks();
  cb.destroy = nullptr;
  EXPECT_NO_THROW(make_callback_env(cb, &h).reset());
}

TEST(CallbackEnvTest, NullNameDefaultsToCallback) {
  Host h;
  lfd_env_callbacks cb = box_callbacks();
  cb.name = nullptr;
  EXPECT_EQ(make_callback_env(cb, &h)->spec().name, "callback");
}

struct BadCase {
  const char* what;
  void (*edit)(lfd_env_callbacks&);
  const char* message;
};

TEST(CallbackEnvTest, ValidationNamesTheField) {
  static float nan_low[1] = {std::numeric_limits<float>::quiet_NaN()};
  static float inf_high[1] = {std::numeric_limits<float>::infinity()};
  static float low2[1] = {2.0f};
  static char long_name[200];
  std::memset(long_name, 'a', sizeof long_name - 1);
  const BadCase cases[] = {
      {"small struct", [](lfd_env_callbacks& c) { c.struct_size = 8; }, "cb->struct_size is 8"},
      {"no reset", [](lfd_env_callbacks& c) { c.reset = nullptr; }, "cb->reset is NULL"},
      {"no step", [](lfd_env_callbacks& c) { c.step = nullptr; }, "cb->step is NULL"},
      {"obs 0", [](lfd_env_callbacks& c) { c.obs_dim = 0; }, "cb->obs_dim is 0"},
      {"obs big", [](lfd_env_callbacks& c) { c.obs_dim = 65537; }, "cb->obs_dim is 65537"},
      {"kind", [](lfd_env_callbacks& c) { c.action_kind = 7; }, "cb->action_kind is 7"},
      {"box act 0", [](lfd_env_callbacks& c) { c.act_dim = 0; }, "cb->act_dim is 0"},
      {"box n", [](lfd_env_callbacks& c) { c.n_actions = 3; }, "cb->n_actions is 3"},
      {"discrete act_dim",
       [](lfd_env_callbacks& c) {
         c.action_kind = LFD_SPACE_DISCRETE, c.act_dim = 2, c.n_actions = 3;
         c.action_low = c.action_high = nullptr;
       },
       "cb->act_dim is 2; discrete actions need act_dim 1"},
      {"discrete n",
       [](lfd_env_callbacks& c) {
         c.action_kind = LFD_SPACE_DISCRETE, c.n_actions = 1;
         c.action_low = c.action_high = nullptr;
       },
       "cb->n_actions is 1; discrete actions need 2.."},
      {"discrete bounds",
       [](lfd_env_callbacks& c) { c.action_kind = LFD_SPACE_DISCRETE, c.n_actions = 2; },
       "must be NULL for discrete"},
      {"low only", [](lfd_env_callbacks& c) { c.action_high = nullptr; },
       "cb->action_high is NULL but cb->action_low is not"},
      {"high only", [](lfd_env_callbacks& c) { c.action_low = nullptr; },
       "cb->action_low is NULL but cb->action_high is not"},
      {"nan low", [](lfd_env_callbacks& c) { c.action_low = nan_low; },
       "cb->action_low[0] is NaN"},
      {"inf high", [](lfd_env_callbacks& c) { c.action_high = inf_high; },
       "cb->action_high[0] is infinite"},
      {"low > high", [](lfd_env_callbacks& c) { c.action_low = low2; },
       "cb->action_low[0] = 2 is above cb->action_high[0] = 1"},
      {"empty name", [](lfd_env_callbacks& c) { c.name = ""; }, "cb->name has 0 bytes"},
      {"long name", [](lfd_env_callbacks& c) { c.name = long_name; }, "cb->name has 199 bytes"},
  };
  for (const BadCase& bc : cases) {
    SCOPED_TRACE(bc.what);
    Host h;
    lfd_env_callbacks cb = box_callbacks();
    bc.edit(cb);
    EXPECT_LFD_ERROR(make_callback_env(cb, &h), LFD_E_INVALID_ARGUMENT, bc.message);
  }
}

TEST(CallbackEnvTest, DiscreteAndUnboundedAreAccepted) {
  Host h;
  lfd_env_callbacks cb = box_callbacks();
  cb.action_kind = LFD_SPACE_DISCRETE;
  cb.n_actions = 4;
  cb.action_low = cb.action_high = nullptr;
  auto env = make_callback_env(cb, &h);
  EXPECT_TRUE(env->spec().act_space.is_discrete());
  EXPECT_EQ(env->spec().act_space.n, 4u);
  float obs[2], bad[1] = {4.0f};
  env->reset(0, obs);
  EXPECT_LFD_ERROR(env->step(bad, obs), LFD_E_INVALID_ARGUMENT, "0..3");

  cb = box_callbacks();
  cb.action_low = cb.action_high = nullptr;
  env = make_callback_env(cb, &h);
  EXPECT_FALSE(env->spec().act_space.bounded());
  float big[1] = {100.0f};
  env->reset(0, obs);
  env->step(big, obs);
  EXPECT_EQ(h.last_act, 100.0f);  // unbounded: not clipped
}

TEST(CallbackEnvTest, LargerStructSizeFromANewerHostIsAccepted) {
  Host h;
  struct Bigger {
    lfd_env_callbacks cb;
    uint64_t future_field;
  } big;
  big.cb = box_callbacks();
  big.cb.struct_size = sizeof big;
  big.future_field = 99;
  EXPECT_NO_THROW(make_callback_env(big.cb, &h));
}

TEST(CallbackEnvTest, NonZeroReturnIsCallbackError) {
  Host h;
  auto env = make_callback_env(box_callbacks(), &h);
  float obs[2], act[1] = {0.0f};
  double state[2];
  h.fail_reset = 5;
  EXPECT_LFD_ERROR(env->reset(0, obs), LFD_E_CALLBACK,
                   "env callback 'reset' of 'host_line' returned 5");
  h.fail_reset = 0;
  env->reset(0, obs);
  h.fail_step = 3;
  EXPECT_LFD_ERROR(env->step(act, obs), LFD_E_CALLBACK,
                   "env callback 'step' of 'host_line' returned 3");
  EXPECT_EQ(env->steps_in_episode(), 0u);
  // The failed step ended the episode: stepping on is LFD_E_STATE until a reset.
  EXPECT_FALSE(env->episode_active());
  h.fail_step = 0;
  EXPECT_LFD_ERROR(env->step(act, obs), LFD_E_STATE, "last step failed; call reset");
  env->reset(0, obs);
  EXPECT_NO_THROW(env->step(act, obs));
  h.fail_get = -1;
  EXPECT_LFD_ERROR(env->get_state(state), LFD_E_CALLBACK,
                   "env callback 'get_state' of 'host_line' returned -1");
  h.fail_set = 2;
  EXPECT_LFD_ERROR(env->set_state(state, obs), LFD_E_CALLBACK,
                   "env callback 'set_state' of 'host_line' returned 2");
}

TEST(CallbackEnvTest, ThrowingCallbackIsCallbackError) {
  Host h;
  auto env = make_callback_env(box_callbacks(), &h);
  float obs[2], act[1] = {0.0f};
  env->reset(0, obs);
  h.throw_in_step = true;
  EXPECT_LFD_ERROR(env->step(act, obs), LFD_E_CALLBACK, "'step' of 'host_line' threw");
}

TEST(CallbackEnvTest, NonFiniteHostObservationEndsWithSimFailure) {
  Host h;
  auto env = make_callback_env(box_callbacks(), &h);
  float obs[2], act[1] = {0.0f};
  env->reset(0, obs);
  h.nan_obs = true;
  const StepResult r = env->step(act, obs);
  EXPECT_EQ(r.end_flags, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
  EXPECT_EQ(r.reward, 0.0f);
  EXPECT_TRUE(std::isfinite(obs[0]));
  EXPECT_FALSE(env->episode_active());
}

TEST(CallbackEnvTest, HostEndFlagsAreNormalized) {
  struct Case {
    uint32_t host, expected;
  };
  const Case cases[] = {
      {LFD_END_TERMINATED | LFD_END_SUCCESS, LFD_END_TERMINATED | LFD_END_SUCCESS},
      {LFD_END_SUCCESS, LFD_END_TERMINATED | LFD_END_SUCCESS},
      {LFD_END_SIM_FAILURE, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE},
      {LFD_END_TRUNCATED | 0x100u, LFD_END_TRUNCATED},
      {0xF0u, 0u},  // unknown bits only: masked, the episode goes on
  };
  for (const Case& c : cases) {
    Host h;
    auto env = make_callback_env(box_callbacks(), &h);
    float obs[2], act[1] = {0.0f};
    env->reset(0, obs);
    h.flags = c.host;
    EXPECT_EQ(env->step(act, obs).end_flags, c.expected) << "host flags " << c.host;
    EXPECT_EQ(env->episode_active(), c.expected == 0u);
  }
}

TEST(CallbackEnvTest, StateRoundTrip) {
  Host h;
  auto env = make_callback_env(box_callbacks(), &h);
  float obs[2], act[1] = {0.25f};
  double state[2];
  env->reset(1, obs);
  env->step(act, obs);
  env->get_state(state);
  EXPECT_EQ(state[0], 1.25);
  env->step(act, obs);
  float restored[2];
  env->set_state(state, restored);
  EXPECT_EQ(restored[0], 1.25f);
  EXPECT_EQ(env->steps_in_episode(), 0u);  // documented: a host state restarts the horizon
  const StepResult r = env->step(act, obs);
  EXPECT_EQ(obs[0], 1.5f);
  EXPECT_EQ(r.reward, -1.5f);
}

TEST(CallbackEnvTest, StateNeedsBothCallbacksAndADim) {
  for (int which = 0; which < 3; ++which) {
    Host h;
    lfd_env_callbacks cb = box_callbacks();
    if (which == 0) cb.get_state = nullptr;
    if (which == 1) cb.set_state = nullptr;
    if (which == 2) cb.state_dim = 0;
    auto env = make_callback_env(cb, &h);
    EXPECT_EQ(env->spec().state_dim, 0u);
    float obs[2];
    double state[2] = {0, 0};
    env->reset(0, obs);
    EXPECT_LFD_ERROR(env->get_state(state), LFD_E_UNSUPPORTED,
                     "env 'host_line' does not support get_state/set_state");
    EXPECT_LFD_ERROR(env->set_state(state, obs), LFD_E_UNSUPPORTED, "does not support");
  }
}

TEST(CallbackEnvTest, NoExpert) {
  Host h;
  auto env = make_callback_env(box_callbacks(), &h);
  float obs[2] = {0, 0}, act[1];
  EXPECT_LFD_ERROR(env->expert_act(obs, act), LFD_E_UNSUPPORTED,
                   "env 'host_line' has no scripted expert");
}

}  // namespace
}  // namespace lfd
