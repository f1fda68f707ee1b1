// Tests of DemoDICE (sdk/learners/demodice/).
#include "learners/demodice/demodice.h"

#include <gtest/gtest.h>

#include <memory>

#include "core/error.h"
#include "data/checkpoint_io.h"
#include "data/policy_io.h"
#include "eval/evaluate.h"
#include "learners/learner_registry.h"
#include "policy/policy.h"
#include "unit/learners/ranked_demos.h"
#include "unit/status_of.h"

namespace lfd {
namespace {

Config small() {
  return Config{{"hidden", "32,32"}, {"batch_size", "64"}, {"steps", "800"}, {"lr", "1e-3"},
                {"seed", "2"}};
}

TEST(DemoDiceTest, RewardPrefersTheExpertAndThePolicyReachesTheFlag) {
  std::unique_ptr<Env> env = make_env("builtin:mountain_car?actions=continuous", Config());
  const Dataset ds = testing::ranked_mountain_car(*env);
  DemoDiceLearner l(small());
  l.add_demonstrations(ds);
  l.train(0, nullptr, nullptr);
  double re = 0, rother = 0;
  l.mean_reward(&re, &rother);
  EXPECT_GT(re, rother + 0.5);
  EXPECT_GE(evaluate(Policy(l.export_policy()), *env, 10, 99).success_rate, 0.9);
}

TEST(DemoDiceTest, ResumeIsBitExact) {
  std::unique_ptr<Env> env = make_env("builtin:mountain_car?actions=continuous", Config());
  const Dataset ds = testing::ranked_mountain_car(*env);
  Config c = small();
  c["steps"] = "300";
  std::unique_ptr<Learner> straight = make_learner("demodice", c);
  straight->add_demonstrations(ds);
  straight->train(0, nullptr, nullptr);
  std::unique_ptr<Learner> first = make_learner("demodice", c);
  first->add_demonstrations(ds);
  first->train(120, nullptr, nullptr);
  const std::vector<uint8_t> b = serialize_checkpoint(first->save_state());
  std::unique_ptr<Learner> resumed = restore_learner(parse_checkpoint(b.data(), b.size()));
  resumed->train(0, nullptr, nullptr);
  EXPECT_EQ(serialize_policy(resumed->export_policy()), serialize_policy(straight->export_policy()));
}

}  // namespace
}  // namespace lfd
