#include <gtest/gtest.h>

#include <cmath>

#include "bullet_test_util.h"

namespace {

using lfd_bullet_test::Episode;
using lfd_bullet_test::expert;
using lfd_bullet_test::make;
using lfd_bullet_test::random_policy;
using lfd_bullet_test::rollout;

TEST(Push, DimsAndFields) {
  auto t = make("push");
  const auto& s = t->shape();
  EXPECT_EQ(s.name, "bullet:push");
  EXPECT_EQ(s.obs_dim, 17u);
  EXPECT_EQ(s.act_dim, 2u);
  EXPECT_EQ(s.horizon, 100u);
  const char* names[] = {"pusher_pos",     "pusher_vel",    "object_pos",
                         "object_rel_pos", "object_rot",    "object_velp",
                         "object_velr",    "achieved_goal", "desired_goal"};
  ASSERT_EQ(s.fields.size(), 9u);
  uint32_t offset = 0;
  for (size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(s.fields[i].name, names[i]);
    EXPECT_EQ(s.fields[i].offset, offset);
    offset += s.fields[i].size;
  }
  EXPECT_EQ(offset, 17u);
  EXPECT_EQ(s.state_dim, 18u * 2 + 1 + 2);  // box, pusher, step count, goal
}

TEST(Push, CanonicalNameListsNonDefaultOptions) {
  EXPECT_EQ(make("push", {{"reward", "sparse"}})->shape().name, "bullet:push");
  EXPECT_EQ(make("push", {{"reward", "dense"}, {"end_on_success", "true"}, {"max_speed", "0.25"}})
                ->shape()
                .name,
            "bullet:push?end_on_success=true&max_speed=0.25&reward=dense");
}

TEST(Push, ResetIsDeterministic) {
  auto t = make("push");
  const Episode a = rollout(*t, 5, expert(*t));
  rollout(*t, 6, random_policy(6, 2));
  const Episode b = rollout(*t, 5, expert(*t));
  EXPECT_EQ(a.obs, b.obs);
  // And the same state gives the same continuation.
  std::vector<float> obs(17);
  std::vector<double> s(t->shape().state_dim);
  t->reset(9, obs.data());
  t->get_state(s.data());
  const Episode c = rollout(*t, 9, random_policy(1, 2), 30);
  t->set_state(s.data(), obs.data());
  EXPECT_EQ(obs, c.obs[0]);
  auto policy = random_policy(1, 2);
  std::vector<float> act(2);
  for (size_t k = 0; k < c.act.size(); ++k) {
    policy(obs.data(), act.data());
    float r;
    uint32_t f;
    t->step(act.data(), obs.data(), &r, &f);
    ASSERT_EQ(obs, c.obs[k + 1]) << "step " << k;
  }
}

// Sparse reward -1/0 and success from the object-goal distance, recomputed
// from the observation's achieved and desired goals; the relative position
// is object - pusher.
TEST(Push, RewardAndSuccessRecomputed) {
  auto t = make("push");
  const Episode e = rollout(*t, 2, expert(*t));
  ASSERT_EQ(e.rewards.size(), 100u);
  for (size_t k = 0; k < e.rewards.size(); ++k) {
    const float* o = e.obs[k + 1].data();
    const double d = std::hypot(double(o[13]) - o[15], double(o[14]) - o[16]);
    EXPECT_EQ(e.rewards[k], d < 0.05 ? 0.0f : -1.0f) << "step " << k;
    EXPECT_FLOAT_EQ(o[6], o[4] - o[0]);
    EXPECT_FLOAT_EQ(o[13], o[4]);
    EXPECT_NEAR(o[8] * o[8] + o[9] * o[9], 1.0f, 1e-4);
  }
  const float* last = e.obs.back().data();
  const bool done = std::hypot(last[13] - last[15], last[14] - last[16]) < 0.05f;
  EXPECT_EQ((e.end_flags & LFD_END_SUCCESS) != 0, done);
  auto d = make("push", {{"reward", "dense"}});
  const Episode f = rollout(*d, 2, random_policy(2, 2), 20);
  for (size_t k = 0; k < f.rewards.size(); ++k) {
    const float* o = f.obs[k + 1].data();
    EXPECT_NEAR(f.rewards[k], -std::hypot(double(o[13]) - o[15], double(o[14]) - o[16]), 1e-5);
  }
}

TEST(Push, ExpertPushesToTheGoal) {
  auto t = make("push");
  int success = 0;
  for (uint64_t seed = 0; seed < 20; ++seed)
    success += (rollout(*t, seed, expert(*t)).end_flags & LFD_END_SUCCESS) ? 1 : 0;
  EXPECT_GE(success, 18);  // measured: 100/100
  auto s = make("push", {{"end_on_success", "true"}});
  const Episode e = rollout(*s, 3, expert(*s));
  EXPECT_EQ(e.end_flags, LFD_END_SUCCESS | LFD_END_TERMINATED);
  EXPECT_LT(e.rewards.size(), 100u);
}

// A uniform random policy practically never succeeds: return -100.
TEST(Push, RandomPolicyReturnInRange) {
  auto t = make("push");
  double sum = 0;
  for (uint64_t seed = 0; seed < 10; ++seed) sum += rollout(*t, seed, random_policy(seed, 2)).ret;
  EXPECT_LE(sum / 10, -90.0);
}

// The pusher cannot tunnel through the box at its top speed.
TEST(Push, FastPusherDoesNotTunnel) {
  auto t = make("push", {{"max_speed", "5"}});
  std::vector<float> obs(17);
  std::vector<double> s(t->shape().state_dim);
  t->reset(0, obs.data());
  t->get_state(s.data());
  // Box at the origin, unrotated; pusher 0.3 m to its left; drive right.
  for (int i = 0; i < 9; ++i) s[3 + i] = (i % 4 == 0) ? 1 : 0;
  s[0] = 0, s[1] = 0;
  s[18] = -0.3, s[19] = 0;
  t->set_state(s.data(), obs.data());
  const float right[2] = {1, 0};
  float r;
  uint32_t f;
  for (int k = 0; k < 3; ++k) t->step(right, obs.data(), &r, &f);
  EXPECT_LT(obs[0], obs[4]);  // still behind the box
  EXPECT_GT(obs[4], 0.05f);   // which it pushed
}

}  // namespace
