// The C API under threads (ctest label "threads": the ThreadSanitizer phase,
// scripts/tsan.sh, runs these against an instrumented liblfd):
// - batches acted on one policy from several threads;
// - host env copies stepped by the pool's workers, their callbacks calling
//   lfd on other handles from there, and the policy not depending on the
//   thread count;
// - a cancel decided on another thread while that thread's calls on the
//   training learner and its env are refused as busy;
// - a destroyed handle that stays destroyed for the threads still using it
//   while its registry slot is reused;
// - handles created and destroyed on many threads at once, past one
//   registry chunk.
// No assertion here depends on timing: threads meet through atomics and
// condition variables (the waits are bounded only so that a broken pool
// fails the test instead of hanging it).
#define LFD_EXPERIMENTAL_API
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "capi/capi_test_util.h"

using lfd_test::point_reach_demos;
using lfd_test::train_bc;

namespace {

constexpr auto kNeverInPractice = std::chrono::seconds(120);

std::vector<unsigned char> serialize(const lfd_policy* p) {
  size_t n = 0;
  EXPECT_LFD_OK(lfd_policy_serialize(p, nullptr, 0, &n));
  std::vector<unsigned char> bytes(n);
  EXPECT_LFD_OK(lfd_policy_serialize(p, bytes.data(), bytes.size(), &n));
  return bytes;
}

// ---- Host env copies on the pool's workers ---------------------------------

struct Copy;

// What all copies share: a policy they act with (many threads on one policy
// is allowed), the threads that ran a callback, and the first-reset meeting.
struct Shared {
  lfd_policy* policy = nullptr;
  std::mutex mutex;
  std::condition_variable met;
  std::set<std::thread::id> threads;
  bool meet = false;    // the first resets of two copies wait for each other
  int arrived = 0;
  bool met_timeout = false;
  std::atomic<int> nested_failures{0};
  std::vector<std::unique_ptr<Copy>> copies;  // [0] is the host's env
};

// One host env: a 1-D point pushed by the action, which also drives a
// builtin:point_reach env of its own with the shared policy's action on it.
struct Copy {
  Shared* shared = nullptr;
  lfd_env* inner = nullptr;
  float inner_obs[6] = {0};
  float x = 0;
  int steps = 0;
  bool first_reset = true;
  ~Copy() { lfd_env_destroy(inner); }
};

void note_thread(Shared* s) {
  std::lock_guard<std::mutex> lock(s->mutex);
  s->threads.insert(std::this_thread::get_id());
}

// Calls on other handles from inside a callback, on whatever thread runs it.
void nested_calls(Copy* c) {
  Shared* s = c->shared;
  float act[2] = {0, 0}, obs[6] = {0}, r = 0;
  uint32_t flags = 0;
  if (lfd_policy_act(s->policy, c->inner_obs, act) != LFD_OK) ++s->nested_failures;
  if (lfd_env_step(c->inner, act, obs, &r, &flags) != LFD_OK) ++s->nested_failures;
  if (flags != 0) {
    if (lfd_env_reset(c->inner, 7, obs) != LFD_OK) ++s->nested_failures;
  }
  std::memcpy(c->inner_obs, obs, sizeof obs);
  // A refused nested call leaves its message on this thread, for this thread.
  const float nan_act[2] = {NAN, 0};
  if (lfd_env_step(c->inner, nan_act, obs, &r, &flags) != LFD_E_NUMERIC ||
      std::string(lfd_last_error()).find("act") == std::string::npos)
    ++s->nested_failures;
}

int32_t copy_reset(uint64_t seed, float* obs, void* user) {
  Copy* c = static_cast<Copy*>(user);
  Shared* s = c->shared;
  note_thread(s);
  if (lfd_env_reset(c->inner, seed, c->inner_obs) != LFD_OK) ++s->nested_failures;
  if (c->first_reset && s->meet) {
    // The vector env's first call runs on the whole pool and hands out one
    // copy at a time: while this reset waits, another thread takes the next.
    std::unique_lock<std::mutex> lock(s->mutex);
    ++s->arrived;
    s->met.notify_all();
    if (!s->met.wait_for(lock, kNeverInPractice, [&] { return s->arrived >= 2; }))
      s->met_timeout = true;
  }
  c->first_reset = false;
  c->x = static_cast<float>(seed % 5) / 5.0f - 0.4f;
  obs[0] = c->x;
  obs[1] = c->inner_obs[0];
  return 0;
}

int32_t copy_step(const float* act, float* obs, float* reward, uint32_t* flags, void* user) {
  Copy* c = static_cast<Copy*>(user);
  note_thread(c->shared);
  nested_calls(c);
  c->x += 0.1f * act[0];
  ++c->steps;
  obs[0] = c->x;
  obs[1] = c->inner_obs[0];
  *reward = -std::fabs(c->x);
  *flags = 0;
  return 0;
}

Shared* g_shared = nullptr;

Copy* new_copy(Shared* s) {
  s->copies.push_back(std::make_unique<Copy>());
  Copy* c = s->copies.back().get();
  c->shared = s;
  EXPECT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &c->inner));
  return c;
}

int32_t copy_clone(void*, void** user_out) {
  *user_out = new_copy(g_shared);
  return 0;
}

struct HostRun {
  std::vector<float> actions;  // the trained policy's, on fixed observations
  size_t threads_seen = 0;
  std::vector<int> steps;
};

HostRun train_on_host_copies(lfd_policy* acting, uint32_t num_threads) {
  Shared shared;
  shared.policy = acting;
  shared.meet = num_threads > 1;
  g_shared = &shared;
  lfd_env_callbacks cb =
      lfd_test::box_env_callbacks(2, 1, 20, /*bounded=*/true, "host:nested", copy_reset, copy_step);
  cb.clone = copy_clone;
  Copy* host = new_copy(&shared);
  lfd_env* env = nullptr;
  EXPECT_LFD_OK(lfd_env_create_callbacks(&cb, host, &env));
  lfd_config* cfg = nullptr;
  lfd_config_create(&cfg);
  EXPECT_LFD_OK(lfd_config_parse(cfg, ("num_envs=4;steps_per_rollout=16;epochs=2;hidden=8;"
                                       "minibatch_size=32;seed=5;num_threads=" +
                                       std::to_string(num_threads)).c_str()));
  lfd_learner* l = nullptr;
  EXPECT_LFD_OK(lfd_learner_create("ppo", cfg, &l));
  EXPECT_LFD_OK(lfd_learner_set_env(l, env));
  EXPECT_LFD_OK(lfd_learner_train(l, 4 * 16 * 3, nullptr, nullptr));
  lfd_policy* p = nullptr;
  EXPECT_LFD_OK(lfd_learner_export_policy(l, &p));
  HostRun run;
  // Its actions, not its bytes: the snapshot's metadata holds the training
  // config, num_threads included.
  for (int i = 0; i < 16 && p; ++i) {
    const float obs[2] = {0.1f * static_cast<float>(i) - 0.8f, 0.05f * static_cast<float>(i)};
    float act = NAN;
    EXPECT_LFD_OK(lfd_policy_act(p, obs, &act));
    run.actions.push_back(act);
  }
  lfd_policy_destroy(p);
  lfd_learner_destroy(l);  // the learner's copies of the env; the Copy objects are ours
  lfd_env_destroy(env);
  lfd_config_destroy(cfg);
  EXPECT_EQ(shared.nested_failures.load(), 0) << "threads " << num_threads;
  EXPECT_FALSE(shared.met_timeout) << "no second thread took a copy in the pool's first call";
  run.threads_seen = shared.threads.size();
  for (const auto& c : shared.copies) run.steps.push_back(c->steps);
  g_shared = nullptr;
  return run;
}

TEST(Threads, HostEnvCopiesRunOnPoolWorkersCallLfdAndGiveTheSamePolicy) {
  lfd_dataset* ds = point_reach_demos(3);
  lfd_policy* acting = train_bc(ds, 20, "hidden=8");
  ASSERT_NE(acting, nullptr);
  const HostRun one = train_on_host_copies(acting, 1);
  const HostRun two = train_on_host_copies(acting, 2);
  EXPECT_EQ(one.threads_seen, 1u);
  EXPECT_GE(two.threads_seen, 2u);
  EXPECT_EQ(one.steps, std::vector<int>(4, 48));
  EXPECT_EQ(two.steps, std::vector<int>(4, 48));
  ASSERT_EQ(one.actions.size(), 16u);
  ASSERT_EQ(two.actions.size(), 16u);
  EXPECT_EQ(std::memcmp(one.actions.data(), two.actions.data(), 16 * sizeof(float)), 0)
      << "the policy depends on the thread count";
  lfd_policy_destroy(acting);
  lfd_dataset_destroy(ds);
}

// ---- Batches on many threads -------------------------------------------------

TEST(Threads, ManyThreadsActInBatchesOnOnePolicyAsOneThreadDoes) {
  // 32 observations: the batched path (per-thread matrices), not one act per row.
  lfd_dataset* ds = point_reach_demos(3);
  lfd_policy* policy = train_bc(ds, 20, "hidden=16,16");
  ASSERT_NE(policy, nullptr);
  constexpr uint32_t kN = 32;
  std::vector<float> obs(kN * 6), expected(kN * 2);
  for (uint32_t i = 0; i < obs.size(); ++i) obs[i] = 0.01f * static_cast<float>(i % 97) - 0.4f;
  ASSERT_LFD_OK(lfd_policy_act_batch(policy, kN, obs.data(), expected.data()));
  std::atomic<int> errors{0}, mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      std::vector<float> act(kN * 2);
      for (int round = 0; round < 200; ++round) {
        if (lfd_policy_act_batch(policy, kN, obs.data(), act.data()) != LFD_OK) ++errors;
        if (act != expected) ++mismatches;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(mismatches.load(), 0);
  lfd_policy_destroy(policy);
  lfd_dataset_destroy(ds);
}

// ---- Cancel from another thread --------------------------------------------

struct TrainControl {
  std::mutex mutex;
  std::condition_variable cv;
  bool in_training = false;  // the first progress call has come
  bool go = false;           // the other thread has made its calls
  std::atomic<bool> cancel{false};
  std::atomic<int> calls{0};
};

int32_t held_progress(const lfd_progress*, void* user) {
  auto* c = static_cast<TrainControl*>(user);
  if (c->calls.fetch_add(1) == 0) {
    std::unique_lock<std::mutex> lock(c->mutex);
    c->in_training = true;
    c->cv.notify_all();
    c->cv.wait_for(lock, kNeverInPractice, [&] { return c->go; });
  }
  return c->cancel.load() ? 1 : 0;
}

TEST(Threads, CancelFromAnotherThreadWhileItsCallsOnTheTrainingHandlesAreBusy) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:pendulum", nullptr, &env));
  lfd_config* cfg = nullptr;
  lfd_config_create(&cfg);
  ASSERT_LFD_OK(lfd_config_parse(cfg, "num_envs=2;num_threads=2;steps_per_rollout=32;hidden=8"));
  lfd_learner* l = nullptr;
  ASSERT_LFD_OK(lfd_learner_create("ppo", cfg, &l));
  ASSERT_LFD_OK(lfd_learner_set_env(l, env));
  TrainControl control;
  lfd_status trained = LFD_OK;
  std::string message;
  std::thread trainer([&] {
    trained = lfd_learner_train(l, 100000000, held_progress, &control);
    message = lfd_last_error();
  });
  bool in_training;
  {
    std::unique_lock<std::mutex> lock(control.mutex);
    in_training = control.cv.wait_for(lock, kNeverInPractice, [&] { return control.in_training; });
  }
  EXPECT_TRUE(in_training);
  // While the training thread waits in its callback, it holds the learner
  // and the env: this thread's calls on them are refused, not raced.
  lfd_train_report report = LFD_TRAIN_REPORT_INIT;
  EXPECT_LFD_ERR(lfd_learner_iterate(l, &report), LFD_E_BUSY, "in use");
  lfd_policy* p = nullptr;
  EXPECT_LFD_ERR(lfd_learner_export_policy(l, &p), LFD_E_BUSY, "learner");
  EXPECT_EQ(p, nullptr);
  EXPECT_LFD_ERR(lfd_learner_destroy(l), LFD_E_BUSY, "learner");
  float obs[3], act[1] = {0.5f}, r;
  uint32_t flags;
  EXPECT_LFD_ERR(lfd_env_step(env, act, obs, &r, &flags), LFD_E_BUSY, "env");
  EXPECT_LFD_ERR(lfd_env_destroy(env), LFD_E_BUSY, "env");
  control.cancel = true;
  {
    std::lock_guard<std::mutex> lock(control.mutex);
    control.go = true;
  }
  control.cv.notify_all();
  trainer.join();
  EXPECT_EQ(trained, LFD_E_CANCELLED) << lfd_status_name(trained) << ": " << message;
  EXPECT_NE(message.find("cancelled"), std::string::npos) << message;
  // Both are usable again on this thread.
  EXPECT_LFD_OK(lfd_learner_train(l, 64, nullptr, nullptr));
  EXPECT_LFD_OK(lfd_learner_export_policy(l, &p));
  EXPECT_LFD_OK(lfd_env_reset(env, 1, obs));
  EXPECT_LFD_OK(lfd_policy_destroy(p));
  EXPECT_LFD_OK(lfd_learner_destroy(l));
  EXPECT_LFD_OK(lfd_env_destroy(env));
  lfd_config_destroy(cfg);
}

// ---- A destroyed handle while its slot is reused ---------------------------

TEST(Threads, ADestroyedPolicyStaysDestroyedForOtherThreadsWhileItsSlotIsReused) {
  lfd_dataset* ds = point_reach_demos(3);
  lfd_policy* policy = train_bc(ds, 5, "hidden=8");
  ASSERT_NE(policy, nullptr);
  const std::vector<unsigned char> bytes = serialize(policy);
  const float obs[6] = {0.1f, -0.2f, 0.0f, 0.0f, 0.5f, 0.5f};
  constexpr int kActors = 3, kStaleCalls = 300, kWarmCalls = 50;
  std::atomic<int> warm{0}, running{kActors}, wrong{0}, revived{0};
  std::vector<std::thread> actors;
  for (int t = 0; t < kActors; ++t)
    actors.emplace_back([&] {
      float a[2];
      int ok = 0, stale = 0;
      while (stale < kStaleCalls) {
        const lfd_status s = lfd_policy_act(policy, obs, a);
        std::this_thread::yield();  // leave the destroying thread moments with no user
        if (s == LFD_OK) {
          if (stale > 0) ++revived;  // acted on whatever took the slot
          if (++ok == kWarmCalls) ++warm;
        } else if (s == LFD_E_BUSY && stale == 0) {
          // A call that meets the destroy in progress is refused as busy.
        } else if (s == LFD_E_INVALID_HANDLE) {
          if (ok < kWarmCalls) ++warm;  // destroyed before this thread warmed up
          ok = kWarmCalls + 1;
          ++stale;
        } else {
          ++wrong;
          ++stale;
        }
      }
      --running;
    });
  while (warm.load() < kActors) std::this_thread::yield();
  // Destroy while they act: busy until no call holds it, then gone.
  lfd_status s;
  while ((s = lfd_policy_destroy(policy)) == LFD_E_BUSY) std::this_thread::yield();
  EXPECT_EQ(s, LFD_OK) << lfd_last_error();
  // New policies take the freed slot (the registry reuses the newest free
  // slot first) under a new generation while the stale handle is still used.
  int reloaded = 0;
  while (running.load() > 0) {
    lfd_policy* fresh = nullptr;
    ASSERT_LFD_OK(lfd_policy_load_memory(bytes.data(), bytes.size(), &fresh));
    float a[2];
    EXPECT_LFD_OK(lfd_policy_act(fresh, obs, a));
    EXPECT_LFD_OK(lfd_policy_destroy(fresh));
    ++reloaded;
  }
  for (auto& t : actors) t.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(revived.load(), 0) << "a destroyed handle acted again (" << reloaded << " reloads)";
  lfd_dataset_destroy(ds);
}

// ---- Many threads creating and destroying handles --------------------------

TEST(Threads, HandlesCreatedAndDestroyedOnManyThreadsPastOneRegistryChunk) {
  // 4 x 300 live handles at the peak: more than one chunk of the registry
  // (1024 slots) is created while the other threads look theirs up.
  constexpr int kThreads = 4, kLive = 300, kRounds = 3;
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < kRounds; ++round) {
        std::vector<lfd_config*> configs(kLive, nullptr);
        std::vector<lfd_dataset*> sets(kLive / 10, nullptr);
        for (int i = 0; i < kLive; ++i) {
          if (lfd_config_create(&configs[i]) != LFD_OK) ++failures;
          if (i % 10 == 0 && lfd_dataset_create(2, 1, &sets[i / 10]) != LFD_OK) ++failures;
        }
        const std::string value = std::to_string(t * 1000 + round);
        for (int i = 0; i < kLive; ++i) {
          char got[32];
          if (lfd_config_set(configs[i], "seed", value.c_str()) != LFD_OK ||
              lfd_config_get(configs[i], "seed", got, sizeof got, nullptr) != LFD_OK ||
              value != got)
            ++failures;
        }
        for (lfd_dataset* d : sets)
          if (lfd_dataset_set_metadata(d, "thread", value.c_str()) != LFD_OK) ++failures;
        for (lfd_config* c : configs)
          if (lfd_config_destroy(c) != LFD_OK) ++failures;
        for (lfd_dataset* d : sets) {
          if (lfd_dataset_destroy(d) != LFD_OK) ++failures;
          // Destroyed is destroyed, also right after another thread reused the slot.
          if (lfd_dataset_set_metadata(d, "k", "v") != LFD_E_INVALID_HANDLE) ++failures;
        }
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
}

}  // namespace
