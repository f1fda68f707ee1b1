// Tests of DWBC (sdk/learners/dwbc/).
#include "learners/dwbc/dwbc.h"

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

using lfd::testing::code_of;

Config small() {
  return Config{{"hidden", "32,32"}, {"batch_size", "64"}, {"steps", "600"},
                {"d_update_every", "5"}, {"lr", "1e-3"},    {"seed", "2"}};
}

TEST(DwbcTest, DiscriminatorTellsTheExpertApartAndThePolicyReachesTheFlag) {
  std::unique_ptr<Env> env = make_env("builtin:mountain_car?actions=continuous", Config());
  const Dataset ds = testing::ranked_mountain_car(*env);
  DwbcLearner l(small());
  l.add_demonstrations(ds);
  l.train(0, nullptr, nullptr);
  double de = 0, dother = 0;
  l.mean_discriminator(&de, &dother);
  EXPECT_GT(de, dother + 0.1);
  EXPECT_GE(evaluate(Policy(l.export_policy()), *env, 10, 99).success_rate, 0.9);
}

TEST(DwbcTest, ResumeIsBitExactAndOneLevelIsRefused) {
  std::unique_ptr<Env> env = make_env("builtin:mountain_car?actions=continuous", Config());
  const Dataset ds = testing::ranked_mountain_car(*env);
  std::unique_ptr<Learner> straight = make_learner("dwbc", small());
  straight->add_demonstrations(ds);
  straight->train(0, nullptr, nullptr);
  std::unique_ptr<Learner> first = make_learner("dwbc", small());
  first->add_demonstrations(ds);
  first->train(250, nullptr, nullptr);
  const std::vector<uint8_t> b = serialize_checkpoint(first->save_state());
  std::unique_ptr<Learner> resumed = restore_learner(parse_checkpoint(b.data(), b.size()));
  resumed->train(0, nullptr, nullptr);
  EXPECT_EQ(serialize_policy(resumed->export_policy()), serialize_policy(straight->export_policy()));

  Dataset one(ds.obs_dim(), ds.action_space());
  one.add_episode(ds.episodes()[0]);
  DwbcLearner l(small());
  l.add_demonstrations(one);
  std::string msg;
  EXPECT_EQ(code_of([&] { l.train(0, nullptr, nullptr); }, &msg), LFD_E_STATE);
  EXPECT_NE(msg.find("at least one other"), std::string::npos) << msg;
}

}  // namespace
}  // namespace lfd
