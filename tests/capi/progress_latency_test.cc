// Progress and cancellation reach the host within long work, not only between
// rollouts or episodes (issue 18, finding 5): with a slow host env, PPO calls
// the progress callback during its first rollout, and a cancel there stops it
// within a step; lfd_record and lfd_eval do the same within an episode.
//
// The assertions count env steps and callbacks, not seconds: each step of the
// env below sleeps 25 ms, so a 40-step rollout or episode lasts about a second,
// and the reporter's ~100 ms interval gives several calls inside it.
#include <time.h>

#include <cstring>

#include "capi_test_util.h"

namespace {

struct SlowEnv {
  uint64_t steps = 0;
  float x = 0;
};

void sleep_ms(long ms) {
  timespec ts{0, ms * 1000000L};
  nanosleep(&ts, nullptr);
}

int32_t slow_reset(uint64_t, float* obs, void* user) {
  auto* e = static_cast<SlowEnv*>(user);
  e->x = 0;
  obs[0] = 0;
  return 0;
}
int32_t slow_step(const float* act, float* obs, float* reward, uint32_t* flags, void* user) {
  auto* e = static_cast<SlowEnv*>(user);
  sleep_ms(25);
  ++e->steps;
  e->x += 0.01f * act[0];
  obs[0] = e->x;
  *reward = -std::fabs(e->x);
  *flags = 0;
  return 0;
}
int32_t slow_expert(const float*, float* act, void*) {
  act[0] = 0.5f;
  return 0;
}

lfd_env* make_slow_env(SlowEnv* e, uint32_t horizon) {
  lfd_env_callbacks cb =
      lfd_test::box_env_callbacks(1, 1, horizon, /*bounded=*/true, "slow", slow_reset, slow_step);
  cb.expert_act = slow_expert;
  lfd_env* env = nullptr;
  EXPECT_EQ(lfd_env_create_callbacks(&cb, e, &env), LFD_OK) << lfd_last_error();
  return env;
}

struct Calls {
  SlowEnv* env = nullptr;
  int calls = 0;
  uint64_t steps_at_first = 0;
  bool cancel = false;
};
int32_t on_progress(const lfd_progress*, void* user) {
  auto* c = static_cast<Calls*>(user);
  if (c->calls++ == 0) c->steps_at_first = c->env->steps;
  return c->cancel ? 1 : 0;
}

lfd_learner* make_ppo(lfd_env* env) {
  lfd_config* cfg = nullptr;
  EXPECT_EQ(lfd_config_create(&cfg), LFD_OK);
  EXPECT_EQ(lfd_config_parse(cfg, "num_envs=1;steps_per_rollout=40;minibatch_size=20;epochs=1;"
                                  "hidden=8"),
            LFD_OK)
      << lfd_last_error();
  lfd_learner* l = nullptr;
  EXPECT_EQ(lfd_learner_create("ppo", cfg, &l), LFD_OK) << lfd_last_error();
  lfd_config_destroy(cfg);
  EXPECT_EQ(lfd_learner_set_env(l, env), LFD_OK) << lfd_last_error();
  return l;
}

TEST(ProgressLatency, PpoReportsAndCancelsWithinARollout) {
  SlowEnv e;
  lfd_env* env = make_slow_env(&e, 0);
  lfd_learner* l = make_ppo(env);
  Calls c;
  c.env = &e;
  ASSERT_LFD_OK(lfd_learner_train(l, 40, on_progress, &c));  // one rollout of 40 steps
  EXPECT_GE(c.calls, 3);                                      // several inside it, then the end
  EXPECT_LT(c.steps_at_first, 40u);

  Calls cancel;
  cancel.env = &e;
  cancel.cancel = true;
  const uint64_t before = e.steps;
  EXPECT_LFD_ERR(lfd_learner_train(l, 40, on_progress, &cancel), LFD_E_CANCELLED, "cancelled");
  EXPECT_EQ(cancel.calls, 1);
  EXPECT_LT(e.steps - before, 40u);  // stopped inside the rollout
  // The cancelled iteration changed nothing: the learner trains on.
  EXPECT_LFD_OK(lfd_learner_train(l, 40, nullptr, nullptr));
  lfd_learner_destroy(l);
  lfd_env_destroy(env);
}

TEST(ProgressLatency, RecordAndEvalReportAndCancelWithinAnEpisode) {
  SlowEnv e;
  lfd_env* env = make_slow_env(&e, 40);
  lfd_dataset* ds = nullptr;
  ASSERT_LFD_OK(lfd_dataset_create(1, 1, &ds));
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = 1;
  Calls c;
  c.env = &e;
  c.cancel = true;
  EXPECT_LFD_ERR(lfd_record(env, nullptr, &o, ds, on_progress, &c), LFD_E_CANCELLED,
                 "cancelled");
  EXPECT_EQ(c.calls, 1);
  EXPECT_LT(e.steps, 40u);  // inside the first episode
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(ds, &info));
  EXPECT_EQ(info.episodes, 0u);
  EXPECT_EQ(info.open_episode, 0u);

  // Evaluation: a BC policy on one recorded episode, cancelled inside the episode.
  o.episodes = 1;
  ASSERT_LFD_OK(lfd_record(env, nullptr, &o, ds, nullptr, nullptr));
  lfd_learner* bc = nullptr;
  lfd_config* cfg = nullptr;
  ASSERT_LFD_OK(lfd_config_create(&cfg));
  ASSERT_LFD_OK(lfd_config_parse(cfg, "hidden=4;validation_fraction=0;steps=5"));
  ASSERT_LFD_OK(lfd_learner_create("bc", cfg, &bc));
  lfd_config_destroy(cfg);
  ASSERT_LFD_OK(lfd_learner_add_demonstrations(bc, ds));
  ASSERT_LFD_OK(lfd_learner_train(bc, 0, nullptr, nullptr));
  lfd_policy* p = nullptr;
  ASSERT_LFD_OK(lfd_learner_export_policy(bc, &p));
  lfd_eval_options eo;
  ASSERT_LFD_OK(lfd_eval_options_init(&eo, sizeof eo));
  eo.episodes = 1;
  Calls ce;
  ce.env = &e;
  ce.cancel = true;
  eo.progress = on_progress;
  eo.user = &ce;
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  const uint64_t before = e.steps;
  EXPECT_LFD_ERR(lfd_eval(p, env, &eo, &r), LFD_E_CANCELLED, "cancelled");
  EXPECT_LT(e.steps - before, 40u);
  lfd_policy_destroy(p);
  lfd_learner_destroy(bc);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

}  // namespace
