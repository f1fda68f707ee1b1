// Behavior cloning through the public C API: learns the built-in tasks from
// their scripted experts, and is bit-reproducible for a seed.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "lfd/lfd.h"

namespace {

#define ASSERT_LFD_OK(expr) ASSERT_EQ((expr), LFD_OK) << lfd_last_error()

lfd_dataset* record(lfd_env* env, uint32_t episodes, float noise, int32_t level, uint64_t seed) {
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  EXPECT_EQ(lfd_env_info(env, &info), LFD_OK);
  lfd_dataset* ds = nullptr;
  if (info.action_kind == LFD_SPACE_DISCRETE)
    EXPECT_EQ(lfd_dataset_create_discrete(info.obs_dim, info.n_actions, &ds), LFD_OK);
  else
    EXPECT_EQ(lfd_dataset_create(info.obs_dim, info.act_dim, &ds), LFD_OK);
  lfd_record_options opt = LFD_RECORD_OPTIONS_INIT;
  opt.episodes = episodes;
  opt.noise = noise;
  opt.quality_level = level;
  opt.seed = seed;
  EXPECT_EQ(lfd_record(env, nullptr, &opt, ds, nullptr, nullptr), LFD_OK) << lfd_last_error();
  return ds;
}

lfd_policy* train_bc(const lfd_dataset* ds, const char* config, uint64_t steps) {
  lfd_config* cfg = nullptr;
  EXPECT_EQ(lfd_config_create(&cfg), LFD_OK);
  EXPECT_EQ(lfd_config_parse(cfg, config), LFD_OK) << lfd_last_error();
  lfd_learner* learner = nullptr;
  EXPECT_EQ(lfd_learner_create("bc", cfg, &learner), LFD_OK) << lfd_last_error();
  EXPECT_EQ(lfd_learner_add_demonstrations(learner, ds), LFD_OK) << lfd_last_error();
  EXPECT_EQ(lfd_learner_train(learner, steps, nullptr, nullptr), LFD_OK) << lfd_last_error();
  lfd_policy* policy = nullptr;
  EXPECT_EQ(lfd_learner_export_policy(learner, &policy), LFD_OK) << lfd_last_error();
  lfd_learner_destroy(learner);
  lfd_config_destroy(cfg);
  return policy;
}

TEST(BcLearning, PointReachFromExpertReaches95Percent) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &env));
  lfd_dataset* ds = record(env, 200, 0.0f, 0, 1000);
  lfd_policy* policy = train_bc(ds, "seed=1;hidden=64,64", 4000);
  ASSERT_NE(policy, nullptr);
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  ASSERT_LFD_OK(lfd_evaluate(policy, env, 200, 777777, &r));
  EXPECT_GE(r.success_rate, 0.95) << "mean return " << r.mean_return;
  lfd_policy_destroy(policy);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

TEST(BcLearning, DiscreteMountainCarIsSolved) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:mountain_car", nullptr, &env));
  lfd_dataset* ds = record(env, 50, 0.0f, 0, 5000);
  lfd_policy* policy = train_bc(ds, "seed=3;hidden=64,64", 6000);
  ASSERT_NE(policy, nullptr);
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  ASSERT_LFD_OK(lfd_evaluate(policy, env, 100, 424242, &r));
  EXPECT_GE(r.success_rate, 0.95) << "mean return " << r.mean_return;
  EXPECT_GT(r.mean_return, -200.0);
  lfd_policy_destroy(policy);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

std::vector<char> policy_bytes(lfd_policy* p) {
  size_t n = 0;
  EXPECT_EQ(lfd_policy_save_memory(p, nullptr, 0, &n), LFD_E_INVALID_ARGUMENT);
  std::vector<char> buf(n);
  EXPECT_EQ(lfd_policy_save_memory(p, buf.data(), buf.size(), &n), LFD_OK);
  return buf;
}

TEST(BcLearning, SameSeedGivesBitIdenticalPolicyFile) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &env));
  lfd_dataset* ds = record(env, 20, 0.3f, 1, 9);
  lfd_policy* a = train_bc(ds, "seed=5;hidden=32,32", 300);
  lfd_policy* b = train_bc(ds, "seed=5;hidden=32,32", 300);
  lfd_policy* c = train_bc(ds, "seed=6;hidden=32,32", 300);
  EXPECT_EQ(policy_bytes(a), policy_bytes(b));
  EXPECT_NE(policy_bytes(a), policy_bytes(c));
  lfd_policy_destroy(a);
  lfd_policy_destroy(b);
  lfd_policy_destroy(c);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
}

}  // namespace
