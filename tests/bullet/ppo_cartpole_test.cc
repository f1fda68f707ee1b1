// PPO (the "ppo" learner) solves bullet:cartpole within a documented budget
// (docs/learners/ppo.md), through liblfd's public API and the adapter loader.
#include <gtest/gtest.h>

#include "lfd/lfd.h"

namespace {

struct CartpoleRun {
  double first_return = 0;  // evaluation after one rollout
  double final_return = 0;  // after the whole budget
};

double evaluate(lfd_learner* learner, lfd_env* env) {
  lfd_policy* policy = nullptr;
  EXPECT_EQ(lfd_learner_export_policy(learner, &policy), LFD_OK) << lfd_last_error();
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  EXPECT_EQ(lfd_evaluate(policy, env, 10, 1000000, &r), LFD_OK) << lfd_last_error();
  lfd_policy_destroy(policy);
  return r.mean_return;
}

CartpoleRun train_cartpole(const char* seed) {
  CartpoleRun run;
  lfd_env* env = nullptr;
  EXPECT_EQ(lfd_env_create("bullet:cartpole", nullptr, &env), LFD_OK) << lfd_last_error();
  lfd_config* cfg = nullptr;
  EXPECT_EQ(lfd_config_create(&cfg), LFD_OK);
  const char* kv[][2] = {{"num_envs", "4"}, {"steps_per_rollout", "256"}, {"steps", "20480"},
                         {"seed", seed}};
  for (const auto& p : kv) EXPECT_EQ(lfd_config_set(cfg, p[0], p[1]), LFD_OK);
  lfd_learner* learner = nullptr;
  EXPECT_EQ(lfd_learner_create("ppo", cfg, &learner), LFD_OK) << lfd_last_error();
  EXPECT_EQ(lfd_learner_set_env(learner, env), LFD_OK) << lfd_last_error();
  lfd_train_report rep = LFD_TRAIN_REPORT_INIT;
  EXPECT_EQ(lfd_learner_iterate(learner, &rep), LFD_OK) << lfd_last_error();
  run.first_return = evaluate(learner, env);
  EXPECT_EQ(lfd_learner_train(learner, 0, nullptr, nullptr), LFD_OK) << lfd_last_error();
  run.final_return = evaluate(learner, env);
  lfd_learner_destroy(learner);
  lfd_config_destroy(cfg);
  lfd_env_destroy(env);
  return run;
}

// The pole falls within ~50 steps after one rollout; 20480 steps (20
// rollouts of 4 x 256) balance it for the whole 500-step horizon.
TEST(PpoCartpole, SolvesWithinBudget) {
  for (const char* seed : {"0", "1"}) {
    const CartpoleRun run = train_cartpole(seed);
    EXPECT_LT(run.first_return, 200.0) << "seed " << seed;
    EXPECT_GE(run.final_return, 475.0) << "seed " << seed;
  }
}

}  // namespace
