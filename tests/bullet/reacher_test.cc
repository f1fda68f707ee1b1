#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <gtest/gtest.h>

#include <cmath>

#include "bullet_test_util.h"

namespace {

using lfd_bullet_test::Episode;
using lfd_bullet_test::expert;
using lfd_bullet_test::make;
using lfd_bullet_test::random_policy;
using lfd_bullet_test::rollout;

TEST(Reacher, DimsAndFields) {
  auto t = make("reacher");
  const auto& s = t->shape();
  EXPECT_EQ(s.name, "bullet:reacher");
  EXPECT_EQ(s.obs_dim, 10u);
  EXPECT_EQ(s.act_dim, 2u);
  EXPECT_EQ(s.horizon, 50u);
  ASSERT_EQ(s.fields.size(), 5u);
  EXPECT_EQ(s.fields[2].name, "goal");
  EXPECT_EQ(s.fields[2].offset, 4u);
  EXPECT_EQ(s.fields[4].name, "fingertip_minus_goal");
  EXPECT_EQ(s.fields[4].offset, 8u);
  EXPECT_EQ(s.state_dim, 2u + 2u + 1u + 2u);  // q, q_dot, step count, goal
}

TEST(Reacher, ResetIsDeterministicAndGoalInReach) {
  auto t = make("reacher");
  const Episode a = rollout(*t, 11, random_policy(3, 2));
  rollout(*t, 12, random_policy(4, 2));
  const Episode b = rollout(*t, 11, random_policy(3, 2));
  EXPECT_EQ(a.obs, b.obs);
  std::vector<float> obs(10);
  for (uint64_t seed = 0; seed < 50; ++seed) {
    t->reset(seed, obs.data());
    EXPECT_LT(std::hypot(obs[4], obs[5]), 0.2f);
  }
}

// The fingertip in the observation matches Bullet's own forward
// kinematics of the arm's second link (the task computes it analytically),
// and the reward is -|tip - goal| - |a|^2.
TEST(Reacher, FingertipAndRewardRecomputed) {
  auto t = make("reacher");
  auto* mw = dynamic_cast<btMultiBodyDynamicsWorld*>(t->world());
  ASSERT_NE(mw, nullptr);
  btMultiBody* mb = mw->getMultiBody(0);
  auto policy = random_policy(9, 2);
  std::vector<float> obs(10), act(2);
  t->reset(21, obs.data());
  for (int k = 0; k < 50; ++k) {
    policy(obs.data(), act.data());
    float r;
    uint32_t flags;
    t->step(act.data(), obs.data(), &r, &flags);
    const btVector3 tip = mb->localPosToWorld(1, btVector3(0.055f, 0, 0));
    EXPECT_NEAR(obs[8], tip.x() - obs[4], 1e-5);
    EXPECT_NEAR(obs[9], tip.y() - obs[5], 1e-5);
    const double want = -std::hypot(double(obs[8]), double(obs[9])) -
                        (double(act[0]) * act[0] + double(act[1]) * act[1]);
    EXPECT_NEAR(r, want, 1e-5);
    if (flags) break;
  }
}

TEST(Reacher, ExpertReachesAndSparseRewardCounts) {
  auto t = make("reacher");
  int success = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const Episode e = rollout(*t, seed, expert(*t));
    EXPECT_EQ(e.rewards.size(), 50u);
    success += (e.end_flags & LFD_END_SUCCESS) ? 1 : 0;
    EXPECT_GT(e.ret, -25.0);
  }
  EXPECT_GE(success, 18);  // measured: 100/100
  auto s = make("reacher", {{"reward", "sparse"}, {"end_on_success", "true"}});
  const Episode e = rollout(*s, 4, expert(*s));
  ASSERT_EQ(e.end_flags, LFD_END_SUCCESS | LFD_END_TERMINATED);
  for (size_t k = 0; k < e.rewards.size(); ++k) {
    const float* o = e.obs[k + 1].data();
    const bool in = std::hypot(o[8], o[9]) < 0.02f;
    EXPECT_EQ(e.rewards[k], in ? 0.0f : -1.0f);
    EXPECT_EQ(in, k + 1 == e.rewards.size());
  }
}

// Documented range: a uniform random policy gets about -44 (control cost
// 2/3 per step plus the distance).
TEST(Reacher, RandomPolicyReturnInRange) {
  auto t = make("reacher");
  double sum = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) sum += rollout(*t, seed, random_policy(seed, 2)).ret;
  EXPECT_GT(sum / 20, -60.0);
  EXPECT_LT(sum / 20, -35.0);
}

}  // namespace
