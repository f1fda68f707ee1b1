// Allocation-failure injection (issue 18; SQLite's OOM loop): this binary
// replaces the global operator new so that, while armed, the n-th allocation
// throws std::bad_alloc. Each public call below runs with n = 1, 2, ... until
// it succeeds; every failed attempt must return LFD_E_OUT_OF_MEMORY with a
// message naming the call (never abort, never another status), leave the
// handles it was given as they were (the next unarmed call works and sees
// the old state), and leak nothing (LeakSanitizer, in the asan preset).
//
// operator new covers the standard containers, strings and std::function;
// Eigen's buffers come from malloc and are not counted here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <new>
#include <string>
#include <vector>

#define LFD_EXPERIMENTAL_API  // lfd_policy_export_onnx*
#include "lfd/lfd.h"

namespace {
std::atomic<long> g_countdown{0};  // > 0: armed; the allocation that brings it to 0 fails
std::atomic<long> g_failed{0};

void* counted_alloc(size_t n) {
  if (g_countdown.load(std::memory_order_relaxed) > 0 &&
      g_countdown.fetch_sub(1, std::memory_order_relaxed) == 1) {
    g_failed.fetch_add(1, std::memory_order_relaxed);
    throw std::bad_alloc();
  }
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(size_t n) { return counted_alloc(n); }
void* operator new[](size_t n) { return counted_alloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }

namespace {

struct Armed {
  explicit Armed(long n) { g_countdown.store(n); }
  ~Armed() { g_countdown.store(0); }
};

// Runs `call` with the n-th allocation failing, n = 1, 2, ..., until it
// returns LFD_OK; `check` runs unarmed after every failure (the state must
// be as before). Returns the number of failures injected.
long oom_loop(const char* name, const std::function<lfd_status()>& call,
              const std::function<void()>& check = nullptr) {
  long failures = 0;
  for (long n = 1; n < 200000; ++n) {
    lfd_status s;
    {
      Armed armed(n);
      s = call();
    }
    if (s == LFD_OK) return failures;
    ++failures;
    EXPECT_EQ(s, LFD_E_OUT_OF_MEMORY) << name << " at allocation " << n << ": "
                                      << lfd_status_name(s) << ": " << lfd_last_error();
    EXPECT_NE(std::string(lfd_last_error()).find(name), std::string::npos)
        << "message: " << lfd_last_error();
    if (check) check();
    if (::testing::Test::HasFailure()) return failures;
  }
  ADD_FAILURE() << name << " never succeeded";
  return failures;
}

long g_total = 0;

lfd_dataset* recorded(lfd_env* env, uint32_t episodes) {
  lfd_dataset* ds = nullptr;
  EXPECT_EQ(lfd_dataset_create_for_env(env, &ds), LFD_OK);
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = episodes;
  EXPECT_EQ(lfd_record(env, nullptr, &o, ds, nullptr, nullptr), LFD_OK) << lfd_last_error();
  return ds;
}

uint64_t episodes_of(const lfd_dataset* ds) {
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  EXPECT_EQ(lfd_dataset_info(ds, &info), LFD_OK);
  return info.episodes;
}

TEST(OomInjection, ConfigEnvAndDatasetCalls) {
  lfd_config* cfg = nullptr;
  g_total += oom_loop("lfd_config_create", [&] { return lfd_config_create(&cfg); });
  g_total += oom_loop("lfd_config_parse",
                      [&] { return lfd_config_parse(cfg, "hidden=16;steps=20;seed=3"); });
  lfd_env* env = nullptr;
  g_total += oom_loop("lfd_env_create",
                      [&] { return lfd_env_create("builtin:point_reach", nullptr, &env); });
  float obs[6];
  g_total += oom_loop("lfd_env_reset", [&] { return lfd_env_reset(env, 1, obs); });
  lfd_dataset* ds = recorded(env, 2);
  const uint64_t before = episodes_of(ds);
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = 2;
  g_total += oom_loop(
      "lfd_record", [&] { return lfd_record(env, nullptr, &o, ds, nullptr, nullptr); },
      [&] {
        // The episodes recorded before the failure stay (lfd.h); no open episode is left.
        struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
        ASSERT_EQ(lfd_dataset_info(ds, &info), LFD_OK);
        EXPECT_EQ(info.open_episode, 0u);
        EXPECT_GE(info.episodes, before);
      });
  char dir[] = "/tmp/lfd_oom_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/d.lfdd";
  g_total += oom_loop("lfd_dataset_save", [&] { return lfd_dataset_save(ds, path.c_str()); });
  lfd_dataset* copy = nullptr;
  g_total += oom_loop("lfd_dataset_load", [&] { return lfd_dataset_load(path.c_str(), &copy); });
  std::remove(path.c_str());
  rmdir(dir);
  EXPECT_EQ(episodes_of(copy), episodes_of(ds));
  lfd_dataset_destroy(copy);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
  lfd_config_destroy(cfg);
}

TEST(OomInjection, LearnerPolicyAndEvaluationCalls) {
  lfd_env* env = nullptr;
  ASSERT_EQ(lfd_env_create("builtin:point_reach", nullptr, &env), LFD_OK);
  lfd_dataset* ds = recorded(env, 3);
  lfd_config* cfg = nullptr;
  ASSERT_EQ(lfd_config_create(&cfg), LFD_OK);
  ASSERT_EQ(lfd_config_parse(cfg, "hidden=16;steps=20;validation_fraction=0"), LFD_OK);
  lfd_learner* bc = nullptr;
  g_total += oom_loop("lfd_learner_create", [&] { return lfd_learner_create("bc", cfg, &bc); });
  g_total += oom_loop("lfd_learner_add_demonstrations",
                      [&] { return lfd_learner_add_demonstrations(bc, ds); });
  g_total += oom_loop("lfd_learner_train", [&] { return lfd_learner_train(bc, 0, nullptr, nullptr); });
  lfd_policy* p = nullptr;
  g_total += oom_loop("lfd_learner_export_policy", [&] { return lfd_learner_export_policy(bc, &p); });
  size_t size = 0;
  ASSERT_EQ(lfd_policy_serialize(p, nullptr, 0, &size), LFD_OK);
  std::vector<unsigned char> bytes(size);
  ASSERT_EQ(lfd_policy_serialize(p, bytes.data(), bytes.size(), &size), LFD_OK);
  lfd_policy* q = nullptr;
  g_total += oom_loop("lfd_policy_load_memory", [&] {
    return lfd_policy_load_memory(bytes.data(), bytes.size(), &q);
  });
  float obs[6] = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f}, a1[2], a2[2];
  g_total += oom_loop("lfd_policy_act", [&] { return lfd_policy_act(q, obs, a1); });
  ASSERT_EQ(lfd_policy_act(p, obs, a2), LFD_OK);
  EXPECT_EQ(a1[0], a2[0]);
  size_t onnx_size = 0;
  ASSERT_EQ(lfd_policy_export_onnx_memory(q, nullptr, 0, &onnx_size), LFD_OK);
  std::vector<unsigned char> onnx(onnx_size);
  g_total += oom_loop("lfd_policy_export_onnx_memory", [&] {
    return lfd_policy_export_onnx_memory(q, onnx.data(), onnx.size(), &onnx_size);
  });
  char onnx_dir[] = "/tmp/lfd_oom_onnx_XXXXXX";
  ASSERT_NE(mkdtemp(onnx_dir), nullptr);
  const std::string onnx_path = std::string(onnx_dir) + "/p.onnx";
  g_total += oom_loop("lfd_policy_export_onnx", [&] {
    return lfd_policy_export_onnx(q, onnx_path.c_str());
  });
  std::remove(onnx_path.c_str());
  rmdir(onnx_dir);
  lfd_eval_options eo;
  ASSERT_EQ(lfd_eval_options_init(&eo, sizeof eo), LFD_OK);
  eo.episodes = 2;
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  g_total += oom_loop("lfd_eval", [&] { return lfd_eval(q, env, &eo, &r); });
  std::printf("allocation failures injected: %ld\n", g_total);
  lfd_policy_destroy(q);
  lfd_policy_destroy(p);
  lfd_learner_destroy(bc);
  lfd_config_destroy(cfg);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

}  // namespace
