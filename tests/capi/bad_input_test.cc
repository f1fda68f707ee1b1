// Every public call refuses bad input with a specific status and message and
// changes nothing: NULL / destroyed / wrong-kind handles, wrong dimensions,
// NaN and Inf, failing callbacks, calls in the wrong order, busy handles.
#include <atomic>
#include <cstring>
#include <functional>
#include <thread>

#include "capi/capi_test_util.h"

using lfd_test::point_reach_demos;
using lfd_test::train_bc;

namespace {

// ---- Handles ---------------------------------------------------------------

// One call per public function that takes a handle of the given kind; each
// receives the handle to test in that position and valid other arguments.
using Call = std::function<lfd_status(void*)>;

struct Fixture {
  lfd_config* cfg = nullptr;
  lfd_dataset* ds = nullptr;
  lfd_env* env = nullptr;
  lfd_learner* learner = nullptr;
  lfd_policy* policy = nullptr;
  Fixture() {
    lfd_config_create(&cfg);
    ds = point_reach_demos(3);
    lfd_env_create("builtin:point_reach", nullptr, &env);
    lfd_learner_create("bc", nullptr, &learner);
    policy = train_bc(ds, 5, "hidden=8");
  }
  ~Fixture() {
    lfd_config_destroy(cfg);
    lfd_dataset_destroy(ds);
    lfd_env_destroy(env);
    lfd_learner_destroy(learner);
    lfd_policy_destroy(policy);
  }
};

std::vector<std::pair<std::string, Call>> config_calls() {
  static char buf[64];
  return {
      {"config_set", [](void* h) { return lfd_config_set((lfd_config*)h, "a", "1"); }},
      {"config_get", [](void* h) { return lfd_config_get((lfd_config*)h, "a", buf, 64, nullptr); }},
      {"config_parse", [](void* h) { return lfd_config_parse((lfd_config*)h, "a=1"); }},
      {"config_destroy", [](void* h) { return lfd_config_destroy((lfd_config*)h); }},
  };
}

std::vector<std::pair<std::string, Call>> dataset_calls(Fixture& f) {
  static float obs[6] = {0}, act[2] = {0}, big[4096];
  static char buf[64];
  return {
      {"dataset_set_field", [](void* h) { return lfd_dataset_set_field((lfd_dataset*)h, "x", 0, 1); }},
      {"dataset_set_metadata", [](void* h) { return lfd_dataset_set_metadata((lfd_dataset*)h, "k", "v"); }},
      {"dataset_get_metadata", [](void* h) { return lfd_dataset_get_metadata((lfd_dataset*)h, "k", buf, 64, nullptr); }},
      {"dataset_begin_episode", [](void* h) { return lfd_dataset_begin_episode((lfd_dataset*)h, 0); }},
      {"dataset_add_step", [](void* h) { return lfd_dataset_add_step((lfd_dataset*)h, obs, act, 0.f); }},
      {"dataset_end_episode", [](void* h) { return lfd_dataset_end_episode((lfd_dataset*)h, obs, 0); }},
      {"dataset_discard_episode", [](void* h) { return lfd_dataset_discard_episode((lfd_dataset*)h); }},
      {"dataset_append(dst)", [&f](void* h) { return lfd_dataset_append((lfd_dataset*)h, f.ds); }},
      {"dataset_append(src)", [&f](void* h) {
         lfd_dataset* d = nullptr;
         lfd_dataset_create(6, 2, &d);
         lfd_status s = lfd_dataset_append(d, (lfd_dataset*)h);
         lfd_dataset_destroy(d);
         return s;
       }},
      {"dataset_save", [](void* h) { return lfd_dataset_save((lfd_dataset*)h, "/tmp/lfd_never_written.lfdd"); }},
      {"dataset_info", [](void* h) { struct lfd_dataset_info i = LFD_DATASET_INFO_INIT; return lfd_dataset_info((lfd_dataset*)h, &i); }},
      {"dataset_level_info", [](void* h) { lfd_level_info i = LFD_LEVEL_INFO_INIT; return lfd_dataset_level_info((lfd_dataset*)h, 0, &i); }},
      {"dataset_episode_info", [](void* h) { lfd_episode_info i = LFD_EPISODE_INFO_INIT; return lfd_dataset_episode_info((lfd_dataset*)h, 0, &i); }},
      {"dataset_episode_data", [](void* h) { return lfd_dataset_episode_data((lfd_dataset*)h, 0, big, nullptr, nullptr); }},
      {"learner_add_demonstrations(ds)", [&f](void* h) { return lfd_learner_add_demonstrations(f.learner, (lfd_dataset*)h); }},
      {"record(ds)", [&f](void* h) { lfd_record_options o = LFD_RECORD_OPTIONS_INIT; o.episodes = 1; return lfd_record(f.env, nullptr, &o, (lfd_dataset*)h, nullptr, nullptr); }},
      {"dataset_destroy", [](void* h) { return lfd_dataset_destroy((lfd_dataset*)h); }},
  };
}

std::vector<std::pair<std::string, Call>> env_calls(Fixture& f) {
  static float obs[64], act[2] = {0}, r, lo[2], hi[2];
  static uint32_t flags, off, sz;
  static double state[64];
  static char name[LFD_NAME_MAX];
  return {
      {"env_reset", [](void* h) { return lfd_env_reset((lfd_env*)h, 1, obs); }},
      {"env_step", [](void* h) { return lfd_env_step((lfd_env*)h, act, obs, &r, &flags); }},
      {"env_info", [](void* h) { struct lfd_env_info i = LFD_ENV_INFO_INIT; return lfd_env_info((lfd_env*)h, &i); }},
      {"env_action_bounds", [](void* h) { return lfd_env_action_bounds((lfd_env*)h, lo, hi); }},
      {"env_field", [](void* h) { return lfd_env_field((lfd_env*)h, 0, name, &off, &sz); }},
      {"env_expert_act", [](void* h) { return lfd_env_expert_act((lfd_env*)h, obs, act); }},
      {"env_get_state", [](void* h) { return lfd_env_get_state((lfd_env*)h, state); }},
      {"env_set_state", [](void* h) { return lfd_env_set_state((lfd_env*)h, state, obs); }},
      {"learner_set_env(env)", [&f](void* h) { return lfd_learner_set_env(f.learner, (lfd_env*)h); }},
      {"record(env)", [&f](void* h) { lfd_record_options o = LFD_RECORD_OPTIONS_INIT; return lfd_record((lfd_env*)h, nullptr, &o, f.ds, nullptr, nullptr); }},
      {"evaluate(env)", [&f](void* h) { lfd_eval_result e = LFD_EVAL_RESULT_INIT; return lfd_evaluate(f.policy, (lfd_env*)h, 1, 0, &e); }},
      {"env_destroy", [](void* h) { return lfd_env_destroy((lfd_env*)h); }},
  };
}

std::vector<std::pair<std::string, Call>> learner_calls(Fixture& f) {
  return {
      {"learner_add_demonstrations", [&f](void* h) { return lfd_learner_add_demonstrations((lfd_learner*)h, f.ds); }},
      {"learner_set_env", [&f](void* h) { return lfd_learner_set_env((lfd_learner*)h, f.env); }},
      {"learner_train", [](void* h) { return lfd_learner_train((lfd_learner*)h, 1, nullptr, nullptr); }},
      {"learner_iterate", [](void* h) { lfd_train_report r = LFD_TRAIN_REPORT_INIT; return lfd_learner_iterate((lfd_learner*)h, &r); }},
      {"learner_export_policy", [](void* h) { lfd_policy* p = nullptr; return lfd_learner_export_policy((lfd_learner*)h, &p); }},
      {"learner_save_checkpoint", [](void* h) { return lfd_learner_save_checkpoint((lfd_learner*)h, "/tmp/lfd_never_written.lfdc"); }},
      {"learner_destroy", [](void* h) { return lfd_learner_destroy((lfd_learner*)h); }},
  };
}

std::vector<std::pair<std::string, Call>> policy_calls(Fixture& f) {
  static float obs[6] = {0}, act[2], many[60] = {0}, acts[20];
  static char buf[64];
  return {
      {"policy_save", [](void* h) { return lfd_policy_save((lfd_policy*)h, "/tmp/lfd_never_written.lfdp"); }},
      {"policy_save_memory", [](void* h) { size_t n; return lfd_policy_save_memory((lfd_policy*)h, buf, 64, &n); }},
      {"policy_act", [](void* h) { return lfd_policy_act((lfd_policy*)h, obs, act); }},
      {"policy_act_batch", [](void* h) { return lfd_policy_act_batch((lfd_policy*)h, 10, many, acts); }},
      {"policy_info", [](void* h) { struct lfd_policy_info i = LFD_POLICY_INFO_INIT; return lfd_policy_info((lfd_policy*)h, &i); }},
      {"policy_get_metadata", [](void* h) { return lfd_policy_get_metadata((lfd_policy*)h, "config", buf, 64, nullptr); }},
      {"record(policy)", [&f](void* h) { lfd_record_options o = LFD_RECORD_OPTIONS_INIT; return lfd_record(f.env, (lfd_policy*)h, &o, f.ds, nullptr, nullptr); }},
      {"evaluate(policy)", [&f](void* h) { lfd_eval_result e = LFD_EVAL_RESULT_INIT; return lfd_evaluate((lfd_policy*)h, f.env, 1, 0, &e); }},
      {"policy_destroy", [](void* h) { return lfd_policy_destroy((lfd_policy*)h); }},
  };
}

void expect_refused(const std::vector<std::pair<std::string, Call>>& calls, void* handle,
                    bool null_allowed_for_destroy, const char* what) {
  for (const auto& c : calls) {
    const bool is_destroy = c.first.find("_destroy") != std::string::npos;
    const bool is_record_policy = c.first == "record(policy)";
    if (handle == nullptr && (is_destroy && null_allowed_for_destroy)) {
      EXPECT_EQ(c.second(handle), LFD_OK) << c.first << " (NULL is a no-op)";
      continue;
    }
    // NULL policy = scripted expert; NULL env detaches a learner's env.
    if (handle == nullptr && (is_record_policy || c.first == "learner_set_env(env)")) continue;
    EXPECT_EQ(c.second(handle), LFD_E_INVALID_HANDLE) << c.first << " with " << what << ": "
                                                     << lfd_last_error();
  }
}

TEST(BadHandles, NullIsRefusedByEveryCallAndANoOpForDestroy) {
  Fixture f;
  expect_refused(config_calls(), nullptr, true, "NULL");
  expect_refused(dataset_calls(f), nullptr, true, "NULL");
  expect_refused(env_calls(f), nullptr, true, "NULL");
  expect_refused(learner_calls(f), nullptr, true, "NULL");
  expect_refused(policy_calls(f), nullptr, true, "NULL");
}

TEST(BadHandles, DestroyedHandlesAreRefusedByEveryCall) {
  Fixture f;
  lfd_config* c;
  lfd_config_create(&c);
  lfd_config_destroy(c);
  expect_refused(config_calls(), c, false, "destroyed config");
  lfd_dataset* d = point_reach_demos(1);
  lfd_dataset_destroy(d);
  expect_refused(dataset_calls(f), d, false, "destroyed dataset");
  lfd_env* e;
  lfd_env_create("builtin:point_reach", nullptr, &e);
  lfd_env_destroy(e);
  expect_refused(env_calls(f), e, false, "destroyed env");
  lfd_learner* l;
  lfd_learner_create("bc", nullptr, &l);
  lfd_learner_destroy(l);
  expect_refused(learner_calls(f), l, false, "destroyed learner");
  lfd_policy* p = train_bc(f.ds, 2, "hidden=4");
  lfd_policy_destroy(p);
  expect_refused(policy_calls(f), p, false, "destroyed policy");
  // The slots are reused by new objects; old handles stay dead.
  lfd_config* c2;
  lfd_config_create(&c2);
  EXPECT_NE(c2, c);
  EXPECT_EQ(lfd_config_set(c, "a", "1"), LFD_E_INVALID_HANDLE);
  EXPECT_LFD_OK(lfd_config_set(c2, "a", "1"));
  lfd_config_destroy(c2);
}

TEST(BadHandles, WrongKindIsRefusedNamingBothKinds) {
  Fixture f;
  expect_refused(config_calls(), f.ds, false, "dataset as config");
  expect_refused(dataset_calls(f), f.env, false, "env as dataset");
  expect_refused(env_calls(f), f.policy, false, "policy as env");
  expect_refused(learner_calls(f), f.cfg, false, "config as learner");
  expect_refused(policy_calls(f), f.learner, false, "learner as policy");
  float obs[6] = {0}, act[2];
  EXPECT_LFD_ERR(lfd_policy_act((lfd_policy*)f.env, obs, act), LFD_E_INVALID_HANDLE,
                 "is an env handle; expected a policy");
  // The article follows the kind (issue 20: "a env handle").
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  EXPECT_LFD_ERR(lfd_env_info((lfd_env*)f.policy, &info), LFD_E_INVALID_HANDLE,
                 "is a policy handle; expected an env");
  EXPECT_LFD_ERR(lfd_env_info(nullptr, &info), LFD_E_INVALID_HANDLE, "is NULL; expected an env");
  EXPECT_LFD_ERR(lfd_env_info((lfd_env*)f.ds, &info), LFD_E_INVALID_HANDLE,
                 "is a dataset handle; expected an env");
}

TEST(BadHandles, ForgedPointersAreRefusedNotDereferenced) {
  Fixture f;
  int local = 0;
  void* forged[] = {&local, (void*)0x1, (void*)0xdeadbeef, (void*)~uintptr_t{0},
                    (void*)(uintptr_t{0x12345} << 32 | 0x01000001)};
  for (void* h : forged) {
    expect_refused(dataset_calls(f), h, false, "forged pointer");
    expect_refused(policy_calls(f), h, false, "forged pointer");
  }
}

TEST(BadHandles, DoubleDestroyIsRefused) {
  lfd_env* e;
  ASSERT_LFD_OK(lfd_env_create("builtin:pendulum", nullptr, &e));
  EXPECT_LFD_OK(lfd_env_destroy(e));
  EXPECT_LFD_ERR(lfd_env_destroy(e), LFD_E_INVALID_HANDLE, "already destroyed");
}

// ---- Dimensions ------------------------------------------------------------

TEST(Dimensions, PolicyAndEnvMismatchNamesBothSizes) {
  Fixture f;
  lfd_env* car;
  ASSERT_LFD_OK(lfd_env_create("builtin:mountain_car?actions=continuous", nullptr, &car));
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  r.mean_return = 12345;
  EXPECT_LFD_ERR(lfd_evaluate(f.policy, car, 1, 0, &r), LFD_E_DIMENSION, "6");
  EXPECT_NE(std::string(lfd_last_error()).find("gives 2"), std::string::npos) << lfd_last_error();
  EXPECT_EQ(r.mean_return, 12345);  // untouched
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  EXPECT_LFD_ERR(lfd_record(car, nullptr, &o, f.ds, nullptr, nullptr), LFD_E_DIMENSION,
                 "dataset has 6 observation values");
  EXPECT_LFD_ERR(lfd_record(car, f.policy, &o, f.ds, nullptr, nullptr), LFD_E_DIMENSION, "6");
  lfd_env_destroy(car);
}

TEST(Dimensions, LearnerRefusesMismatchedDatasetsAndEnvs) {
  Fixture f;
  ASSERT_LFD_OK(lfd_learner_add_demonstrations(f.learner, f.ds));
  lfd_dataset* other;
  lfd_dataset_create(5, 2, &other);
  lfd_dataset_begin_episode(other, 0);
  float o[5] = {0}, a[2] = {0};
  lfd_dataset_add_step(other, o, a, 0);
  lfd_dataset_end_episode(other, o, LFD_END_TRUNCATED);
  EXPECT_LFD_ERR(lfd_learner_add_demonstrations(f.learner, other), LFD_E_DIMENSION,
                 "dataset has 5 observation values, earlier demonstrations have 6");
  lfd_env* pend;
  lfd_env_create("builtin:pendulum", nullptr, &pend);
  EXPECT_LFD_ERR(lfd_learner_set_env(f.learner, pend), LFD_E_DIMENSION, "3 observation values");
  lfd_dataset* disc;
  lfd_dataset_create_discrete(6, 3, &disc);
  EXPECT_LFD_ERR(lfd_dataset_append(f.ds, disc), LFD_E_DIMENSION, "discrete(3)");
  lfd_dataset_destroy(disc);
  lfd_dataset_destroy(other);
  lfd_env_destroy(pend);
}

// ---- NaN / Inf ---------------------------------------------------------------

TEST(Numeric, NanAndInfAreRefusedAndChangeNothing) {
  Fixture f;
  lfd_dataset* ds;
  lfd_dataset_create(3, 1, &ds);
  ASSERT_LFD_OK(lfd_dataset_begin_episode(ds, 0));
  float good[3] = {1, 2, 3}, a[1] = {0.5f}, bad[3] = {1, NAN, 3}, inf[1] = {INFINITY};
  ASSERT_LFD_OK(lfd_dataset_add_step(ds, good, a, 1.0f));
  EXPECT_LFD_ERR(lfd_dataset_add_step(ds, bad, a, 1.0f), LFD_E_NUMERIC, "obs[1]");
  EXPECT_LFD_ERR(lfd_dataset_add_step(ds, good, inf, 1.0f), LFD_E_NUMERIC, "act[0]");
  EXPECT_EQ(lfd_dataset_add_step(ds, good, a, NAN), LFD_E_NUMERIC);
  EXPECT_EQ(lfd_dataset_end_episode(ds, bad, 0), LFD_E_NUMERIC);
  ASSERT_LFD_OK(lfd_dataset_end_episode(ds, good, LFD_END_TRUNCATED));
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(ds, &info));
  EXPECT_EQ(info.episodes, 1u);
  EXPECT_EQ(info.steps, 1u);  // none of the refused steps was kept
  lfd_dataset_destroy(ds);

  float obs[6], nan_act[2] = {NAN, 0}, r = 7;
  uint32_t flags = 99;
  ASSERT_LFD_OK(lfd_env_reset(f.env, 3, obs));
  float before[6];
  std::memcpy(before, obs, sizeof obs);
  EXPECT_LFD_ERR(lfd_env_step(f.env, nan_act, obs, &r, &flags), LFD_E_NUMERIC, "act[0]");
  EXPECT_EQ(0, std::memcmp(before, obs, sizeof obs));
  EXPECT_EQ(r, 7);
  EXPECT_EQ(flags, 99u);

  float pobs[6] = {0, 0, 0, INFINITY, 0, 0}, pact[2] = {42, 42};
  EXPECT_LFD_ERR(lfd_policy_act(f.policy, pobs, pact), LFD_E_NUMERIC, "obs[3]");
  EXPECT_EQ(pact[0], 42);
  float many[12] = {0}, acts[4] = {42, 42, 42, 42};
  many[10] = NAN;
  EXPECT_EQ(lfd_policy_act_batch(f.policy, 2, many, acts), LFD_E_NUMERIC);
  EXPECT_EQ(acts[0], 42);

  double state[16];
  struct lfd_env_info ei = LFD_ENV_INFO_INIT;
  lfd_env_info(f.env, &ei);
  ASSERT_GT(ei.state_dim, 0u);
  ASSERT_LFD_OK(lfd_env_get_state(f.env, state));
  state[0] = NAN;
  EXPECT_EQ(lfd_env_set_state(f.env, state, obs), LFD_E_NUMERIC);
}

// ---- Callbacks -------------------------------------------------------------

struct HostEnv {
  int fail_reset = 0, fail_step = 0;
  int destroyed = 0;
  float x = 0;
};

int32_t host_reset(uint64_t, float* obs, void* user) {
  HostEnv* h = static_cast<HostEnv*>(user);
  if (h->fail_reset) return h->fail_reset;
  h->x = 0;
  obs[0] = h->x;
  return 0;
}
int32_t host_step(const float* act, float* obs, float* r, uint32_t* flags, void* user) {
  HostEnv* h = static_cast<HostEnv*>(user);
  if (h->fail_step) return h->fail_step;
  h->x += act[0];
  obs[0] = h->x;
  *r = -std::fabs(h->x - 1);
  *flags = 0;
  return 0;
}
void host_destroy(void* user) { static_cast<HostEnv*>(user)->destroyed++; }

lfd_env_callbacks host_callbacks() {
  lfd_env_callbacks cb =
      lfd_test::box_env_callbacks(1, 1, 10, /*bounded=*/false, "host", host_reset, host_step);
  cb.destroy = host_destroy;
  return cb;
}

// Issue 18, finding 10: every number a host callback hands back is checked,
// not only steps and resets.
int32_t nan_get_state(double* state, void*) {
  state[0] = 1.0;
  state[1] = NAN;
  return 0;
}
int32_t ok_set_state(const double*, float* obs, void*) {
  obs[0] = 0.0f;
  return 0;
}
int32_t nan_expert(const float*, float* act, void*) {
  act[0] = INFINITY;
  return 0;
}

TEST(Callbacks, NonFiniteStatesAndExpertActionsFromTheHostAreRefused) {
  HostEnv host;
  lfd_env_callbacks cb = host_callbacks();
  cb.state_dim = 2;
  cb.get_state = nan_get_state;
  cb.set_state = ok_set_state;
  cb.expert_act = nan_expert;
  lfd_env* env;
  ASSERT_LFD_OK(lfd_env_create_callbacks(&cb, &host, &env));
  float obs[1];
  ASSERT_LFD_OK(lfd_env_reset(env, 0, obs));
  double state[2] = {7, 7};
  EXPECT_LFD_ERR(lfd_env_get_state(env, state), LFD_E_NUMERIC, "state[1] is NaN");
  EXPECT_EQ(state[0], 7);  // outputs only on success
  float act[1] = {3};
  EXPECT_LFD_ERR(lfd_env_expert_act(env, obs, act), LFD_E_NUMERIC, "act[0] is infinite");
  EXPECT_EQ(act[0], 3);
  // Recording with that expert stops with the same error and keeps nothing.
  lfd_dataset* ds;
  ASSERT_LFD_OK(lfd_dataset_create(1, 1, &ds));
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = 1;
  EXPECT_LFD_ERR(lfd_record(env, nullptr, &o, ds, nullptr, nullptr), LFD_E_NUMERIC,
                 "non-finite action");
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(ds, &info));
  EXPECT_EQ(info.episodes, 0u);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

TEST(Callbacks, FailingCallbacksGiveCallbackErrors) {
  HostEnv host;
  lfd_env_callbacks cb = host_callbacks();
  lfd_env* env;
  ASSERT_LFD_OK(lfd_env_create_callbacks(&cb, &host, &env));
  float obs[1] = {5}, act[1] = {0.1f}, r;
  uint32_t flags;
  host.fail_reset = 3;
  EXPECT_LFD_ERR(lfd_env_reset(env, 0, obs), LFD_E_CALLBACK, "reset");
  EXPECT_EQ(obs[0], 5);
  host.fail_reset = 0;
  ASSERT_LFD_OK(lfd_env_reset(env, 0, obs));
  host.fail_step = 1;
  EXPECT_LFD_ERR(lfd_env_step(env, act, obs, &r, &flags), LFD_E_CALLBACK, "step");
  // Recording and evaluating through a failing host env fail the same way.
  lfd_dataset* ds;
  lfd_dataset_create(1, 1, &ds);
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = 1;
  host.fail_step = 0;
  EXPECT_EQ(lfd_record(env, nullptr, &o, ds, nullptr, nullptr), LFD_E_UNSUPPORTED);  // no expert
  lfd_dataset_begin_episode(ds, 0);
  lfd_dataset_add_step(ds, obs, act, 0);
  lfd_dataset_end_episode(ds, obs, LFD_END_TRUNCATED);
  lfd_policy* p = train_bc(ds, 3, "hidden=4;validation_fraction=0");
  ASSERT_NE(p, nullptr) << lfd_last_error();
  host.fail_step = 2;
  lfd_eval_result e = LFD_EVAL_RESULT_INIT;
  EXPECT_LFD_ERR(lfd_evaluate(p, env, 2, 0, &e), LFD_E_CALLBACK, "returned 2");
  EXPECT_LFD_ERR(lfd_record(env, p, &o, ds, nullptr, nullptr), LFD_E_CALLBACK, "step");
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  lfd_dataset_info(ds, &info);
  EXPECT_EQ(info.episodes, 1u);   // the failed recording left nothing behind
  EXPECT_EQ(info.open_episode, 0u);
  lfd_policy_destroy(p);
  lfd_dataset_destroy(ds);
  EXPECT_EQ(host.destroyed, 0);
  lfd_env_destroy(env);
  EXPECT_EQ(host.destroyed, 1);
}

TEST(Callbacks, InvalidCallbackTablesAreRefusedNamingTheField) {
  HostEnv host;
  lfd_env* env = nullptr;
  lfd_env_callbacks cb = host_callbacks();
  cb.step = nullptr;
  EXPECT_LFD_ERR(lfd_env_create_callbacks(&cb, &host, &env), LFD_E_INVALID_ARGUMENT, "step");
  cb = host_callbacks();
  cb.struct_size = 8;
  EXPECT_LFD_ERR(lfd_env_create_callbacks(&cb, &host, &env), LFD_E_INVALID_ARGUMENT, "struct_size");
  cb = host_callbacks();
  cb.obs_dim = 0;
  EXPECT_LFD_ERR(lfd_env_create_callbacks(&cb, &host, &env), LFD_E_INVALID_ARGUMENT, "obs_dim");
  EXPECT_EQ(env, nullptr);
  EXPECT_EQ(host.destroyed, 0);
}

int32_t host_expert(const float* obs, float* act, void*) {
  act[0] = 1.0f - obs[0];
  return 0;
}

TEST(Callbacks, FieldsAndExpertOfVersion2AreUsed) {
  HostEnv host;
  lfd_env_callbacks cb = host_callbacks();
  const char* names[] = {"x"};
  const uint32_t offsets[] = {0}, sizes[] = {1};
  cb.num_fields = 1;
  cb.field_names = names;
  cb.field_offsets = offsets;
  cb.field_sizes = sizes;
  cb.expert_act = host_expert;
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create_callbacks(&cb, &host, &env));
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_LFD_OK(lfd_env_info(env, &info));
  EXPECT_EQ(info.num_fields, 1u);
  EXPECT_EQ(info.has_expert, 1u);
  char name[LFD_NAME_MAX];
  ASSERT_LFD_OK(lfd_env_field(env, 0, name, nullptr, nullptr));
  EXPECT_STREQ(name, "x");
  float obs[1] = {0.25f}, act[1] = {0};
  ASSERT_LFD_OK(lfd_env_expert_act(env, obs, act));
  EXPECT_FLOAT_EQ(act[0], 0.75f);
  lfd_env_destroy(env);

  // A field outside the observation, or a name missing, is refused.
  const uint32_t far[] = {1};
  cb.field_offsets = far;
  EXPECT_LFD_ERR(lfd_env_create_callbacks(&cb, &host, &env), LFD_E_INVALID_ARGUMENT,
                 "field 'x' covers [1, 2)");
  cb.field_offsets = offsets;
  cb.field_names = nullptr;
  EXPECT_LFD_ERR(lfd_env_create_callbacks(&cb, &host, &env), LFD_E_INVALID_ARGUMENT,
                 "field_names");
}

TEST(Callbacks, Version1TablesAreStillAccepted) {
  // A host built against lfd 1.0 passes the smaller table: the later fields
  // are not read (here they hold garbage that must be ignored).
  HostEnv host;
  lfd_env_callbacks cb = host_callbacks();
  cb.struct_size = LFD_ENV_CALLBACKS_V1_SIZE;
  cb.num_fields = 77;
  cb.expert_act = reinterpret_cast<int32_t (*)(const float*, float*, void*)>(0x1);
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create_callbacks(&cb, &host, &env));
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_LFD_OK(lfd_env_info(env, &info));
  EXPECT_EQ(info.num_fields, 0u);
  EXPECT_EQ(info.has_expert, 0u);
  lfd_env_destroy(env);
}

// ---- Order, config, names ----------------------------------------------------

TEST(State, CallsInTheWrongOrderAreRefused) {
  lfd_dataset* ds;
  lfd_dataset_create(2, 1, &ds);
  float o[2] = {0}, a[1] = {0};
  EXPECT_LFD_ERR(lfd_dataset_add_step(ds, o, a, 0), LFD_E_STATE, "begin");
  EXPECT_EQ(lfd_dataset_end_episode(ds, o, 0), LFD_E_STATE);
  ASSERT_LFD_OK(lfd_dataset_begin_episode(ds, 0));
  EXPECT_EQ(lfd_dataset_begin_episode(ds, 0), LFD_E_STATE);
  EXPECT_EQ(lfd_dataset_end_episode(ds, o, 0), LFD_E_STATE);  // no step yet
  lfd_dataset_destroy(ds);

  lfd_learner* l;
  lfd_learner_create("bc", nullptr, &l);
  lfd_policy* p = nullptr;
  EXPECT_LFD_ERR(lfd_learner_export_policy(l, &p), LFD_E_STATE, "not been trained");
  EXPECT_EQ(p, nullptr);
  EXPECT_LFD_ERR(lfd_learner_train(l, 10, nullptr, nullptr), LFD_E_STATE, "no demonstrations");
  lfd_learner_destroy(l);

  lfd_env* env;
  lfd_env_create("builtin:point_reach", nullptr, &env);
  float obs[6], act[2] = {0}, r;
  uint32_t flags;
  EXPECT_LFD_ERR(lfd_env_step(env, act, obs, &r, &flags), LFD_E_STATE, "reset");
  lfd_env_destroy(env);
}

TEST(Config, UnknownKeysAndBadValuesAreNamed) {
  lfd_config* cfg;
  lfd_config_create(&cfg);
  lfd_config_set(cfg, "learning_rate", "0.1");
  lfd_learner* l = nullptr;
  EXPECT_LFD_ERR(lfd_learner_create("bc", cfg, &l), LFD_E_CONFIG, "'learning_rate'");
  EXPECT_NE(std::string(lfd_last_error()).find("lr"), std::string::npos) << lfd_last_error();
  EXPECT_EQ(l, nullptr);
  lfd_config_destroy(cfg);
  lfd_config_create(&cfg);
  lfd_config_set(cfg, "lr", "fast");
  EXPECT_LFD_ERR(lfd_learner_create("bc", cfg, &l), LFD_E_CONFIG, "not a number");
  EXPECT_LFD_ERR(lfd_config_set(cfg, "Bad Key", "1"), LFD_E_INVALID_ARGUMENT, "Bad Key");
  EXPECT_LFD_ERR(lfd_config_parse(cfg, "a=1;novalue"), LFD_E_INVALID_ARGUMENT, "novalue");
  char buf[8];
  EXPECT_EQ(lfd_config_get(cfg, "a", buf, sizeof buf, nullptr), LFD_E_NOT_FOUND);  // all or nothing
  lfd_config_destroy(cfg);
  EXPECT_LFD_ERR(lfd_learner_create("dagger", nullptr, &l), LFD_E_NOT_FOUND, "bc");
  lfd_env* env = nullptr;
  EXPECT_LFD_ERR(lfd_env_create("builtin:nope", nullptr, &env), LFD_E_NOT_FOUND, "point_reach");
  EXPECT_LFD_ERR(lfd_env_create("builtin:point_reach?colour=red", nullptr, &env), LFD_E_CONFIG,
                 "colour");
}

TEST(Structs, TooSmallStructSizeIsRefused) {
  Fixture f;
  struct lfd_env_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = 4;
  EXPECT_LFD_ERR(lfd_env_info(f.env, &info), LFD_E_INVALID_ARGUMENT, "struct_size");
  EXPECT_EQ(info.obs_dim, 0u);
}

TEST(Errors, LastErrorIsClearedBySuccessAndStatusNamesAreStable) {
  EXPECT_EQ(lfd_config_create(nullptr), LFD_E_INVALID_ARGUMENT);
  EXPECT_STRNE(lfd_last_error(), "");
  lfd_config* c;
  ASSERT_LFD_OK(lfd_config_create(&c));
  EXPECT_STREQ(lfd_last_error(), "");
  lfd_config_destroy(c);
  EXPECT_STREQ(lfd_status_name(LFD_E_FORMAT), "LFD_E_FORMAT");
  EXPECT_STREQ(lfd_status_name(12345), "LFD_E_UNKNOWN");
}

// ---- Threads ---------------------------------------------------------------

struct Reentry {
  lfd_learner* learner;
  lfd_status iterate_status = LFD_OK, destroy_status = LFD_OK;
  int calls = 0;
};

int32_t reenter(const lfd_progress* p, void* user) {
  Reentry* r = static_cast<Reentry*>(user);
  if (r->calls++ == 0) {
    lfd_train_report rep = LFD_TRAIN_REPORT_INIT;
    r->iterate_status = lfd_learner_iterate(r->learner, &rep);
    r->destroy_status = lfd_learner_destroy(r->learner);
  }
  (void)p;
  return 0;
}

TEST(Busy, AHandleInUseIsRefusedNotRaced) {
  lfd_dataset* ds = point_reach_demos(3);
  lfd_learner* l;
  lfd_learner_create("bc", nullptr, &l);
  lfd_learner_add_demonstrations(l, ds);
  Reentry r{l};
  ASSERT_LFD_OK(lfd_learner_train(l, 50, reenter, &r));
  EXPECT_GE(r.calls, 1);
  EXPECT_EQ(r.iterate_status, LFD_E_BUSY);
  EXPECT_EQ(r.destroy_status, LFD_E_BUSY);
  EXPECT_LFD_OK(lfd_learner_destroy(l));  // free again once train returned
  lfd_dataset_destroy(ds);
}

int32_t cancel_at_once(const lfd_progress*, void*) { return 1; }

TEST(Cancel, ProgressCallbackCancelsAndLeavesTheLearnerUsable) {
  lfd_dataset* ds = point_reach_demos(3);
  lfd_learner* l;
  lfd_learner_create("bc", nullptr, &l);
  lfd_learner_add_demonstrations(l, ds);
  EXPECT_LFD_ERR(lfd_learner_train(l, 100000, cancel_at_once, nullptr), LFD_E_CANCELLED,
                 "cancelled");
  EXPECT_LFD_OK(lfd_learner_train(l, 5, nullptr, nullptr));
  lfd_policy* p = nullptr;
  EXPECT_LFD_OK(lfd_learner_export_policy(l, &p));
  lfd_policy_destroy(p);
  lfd_learner_destroy(l);
  lfd_dataset_destroy(ds);
}

TEST(Threads, ManyThreadsActOnOnePolicyConsistently) {
  Fixture f;
  float obs[6] = {0.1f, -0.2f, 0.0f, 0.0f, 0.5f, 0.5f}, expected[2];
  ASSERT_LFD_OK(lfd_policy_act(f.policy, obs, expected));
  std::atomic<int> mismatches{0}, errors{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      float a[2];
      for (int i = 0; i < 2000; ++i) {
        if (lfd_policy_act(f.policy, obs, a) != LFD_OK) errors++;
        if (a[0] != expected[0] || a[1] != expected[1]) mismatches++;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(mismatches.load(), 0);
}

TEST(Threads, ConcurrentMutationOfOneDatasetGetsBusyNotARace) {
  lfd_dataset* ds;
  lfd_dataset_create(2, 1, &ds);
  std::atomic<int> ok{0}, busy{0}, other{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < 2000; ++i) {
        const lfd_status s = lfd_dataset_set_metadata(ds, "k", "v");
        (s == LFD_OK ? ok : s == LFD_E_BUSY ? busy : other)++;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(ok.load() + busy.load(), 8000);
  lfd_dataset_destroy(ds);
}

}  // namespace
