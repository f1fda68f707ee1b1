#include "bt_mapping.h"

#include <gtest/gtest.h>

#include <string>

#include "adapter_error.h"

namespace {

using lfd_bullet::Mapping;
using lfd_bullet::parse_mapping;

TEST(Mapping, ParsesEveryKindOfLine) {
  const Mapping m = parse_mapping(
      "# a ball pushed to a point\n"
      "timestep 0.005\n"
      "substeps 4   # 0.02 s per step\n"
      "horizon 200\n"
      "obs obj:1 pos ball_pos\n"
      "obs obj:1 vel.z\n"
      "obs user:7 quat\n"
      "obs joint 0 1 vel\n"
      "\n"
      "action obj:1 force x 5\n"
      "action obj:1 velocity y 0.5\n"
      "action hinge 0 2.0 10\n"
      "action joint 0 1 0.3\n"
      "reward alive 1\n"
      "reward distance obj:1 1 0 0.5 2\n"
      "reward ctrl 0.01\n"
      "terminate obj:1 pos.z < 0.1\n"
      "success obj:1 1 0 0.5 0.05\n");
  EXPECT_DOUBLE_EQ(m.timestep, 0.005);
  EXPECT_EQ(m.substeps, 4);
  EXPECT_EQ(m.horizon, 200u);
  ASSERT_EQ(m.obs.size(), 4u);
  EXPECT_EQ(m.obs[0].name, "ball_pos");
  EXPECT_EQ(lfd_bullet::obs_size(m.obs[0]), 3u);
  EXPECT_EQ(m.obs[1].name, "obj:1.vel.z");
  EXPECT_EQ(lfd_bullet::obs_size(m.obs[1]), 1u);
  EXPECT_TRUE(m.obs[2].body.by_user_index);
  EXPECT_EQ(m.obs[2].body.index, 7);
  EXPECT_EQ(lfd_bullet::obs_size(m.obs[2]), 4u);
  EXPECT_EQ(m.obs[3].quantity, lfd_bullet::Quantity::kJointVel);
  ASSERT_EQ(m.actions.size(), 4u);
  EXPECT_EQ(m.actions[0].kind, lfd_bullet::ActionKind::kForce);
  EXPECT_EQ(m.actions[1].axis, 1);
  EXPECT_EQ(m.actions[2].kind, lfd_bullet::ActionKind::kHingeMotor);
  EXPECT_DOUBLE_EQ(m.actions[2].max_impulse, 10);
  EXPECT_EQ(m.actions[3].link, 1);
  ASSERT_EQ(m.rewards.size(), 3u);
  EXPECT_DOUBLE_EQ(m.rewards[1].target.point[2], 0.5);
  ASSERT_EQ(m.terminations.size(), 1u);
  EXPECT_TRUE(m.terminations[0].below);
  EXPECT_EQ(m.terminations[0].component, 2);
  ASSERT_EQ(m.successes.size(), 1u);
  EXPECT_DOUBLE_EQ(m.successes[0].radius, 0.05);
}

// Each error is LFD_E_FORMAT and names the line.
void expect_error(const std::string& text, const std::string& fragment) {
  try {
    parse_mapping(text);
    FAIL() << "accepted: " << text;
  } catch (const lfd_adapter::AdapterError& e) {
    EXPECT_EQ(e.status(), LFD_E_FORMAT);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Mapping, ErrorsNameTheLine) {
  const std::string ok = "obs obj:0 pos\naction obj:0 force x 1\n";
  expect_error(ok + "bogus 1\n", "line 3");
  expect_error(ok + "obs obj:x pos\n", "line 3");
  expect_error(ok + "obs obj:0 spin\n", "expected a quantity");
  expect_error("obs obj:0 pos\nobs obj:0 pos\naction obj:0 force x 1\n", "already used on line 1");
  expect_error(ok + "action obj:0 force w 1\n", "axis");
  expect_error(ok + "reward distance obj:0 1 2 1\n", "line 3");
  expect_error(ok + "timestep -1\n", "(0, 1]");
  expect_error(ok + "timestep abc\n", "expected a finite number");
  expect_error(ok + "substeps 0\n", "line 3");
  expect_error(ok + "terminate obj:0 pos < 1\n", "one component");
  expect_error(ok + "success obj:0 0 0 0 -1\n", "radius");
  expect_error("action obj:0 force x 1\n", "no 'obs' line");
  expect_error("obs obj:0 pos\n", "no 'action' line");
}

TEST(Mapping, ParsesGoalsTargetsAxesHoldAndNoise) {
  const Mapping m = parse_mapping(
      "const up 0 0 1\n"
      "goal target uniform 0 1 -1 1\n"
      "goal spot 1 2 3\n"
      "obs goal:target\n"
      "obs const:up lift\n"
      "action obj:1 force x 1\n"
      "reward distance obj:1 goal:target 2 xy\n"
      "reward distance obj:1 obj:2 0.5\n"
      "reward distance obj:1 1 2 3 1 z\n"
      "success obj:1 goal:spot 0.1\n"
      "success obj:1 const:up 0.2 xz\n"
      "success_hold 7\n"
      "reset_noise obj:1 pos 0.1 xy\n"
      "reset_noise user:3 angvel 0.5\n"
      "reset_noise joint 0 1 vel 0.2\n");
  ASSERT_EQ(m.goals.count(), 3u);
  EXPECT_EQ(m.goals.state_dim(), 2u + 3u);  // constants are not state
  ASSERT_EQ(m.obs.size(), 2u);
  EXPECT_EQ(m.obs[0].quantity, lfd_bullet::Quantity::kGoal);
  EXPECT_EQ(lfd_bullet::obs_size(m.obs[0]), 2u);
  EXPECT_EQ(m.obs[0].name, "goal:target");
  EXPECT_EQ(m.obs[1].name, "lift");
  EXPECT_EQ(lfd_bullet::obs_size(m.obs[1]), 3u);
  ASSERT_EQ(m.rewards.size(), 3u);
  EXPECT_EQ(m.rewards[0].target.kind, lfd_bullet::Target::kGoal);
  EXPECT_EQ(m.rewards[0].axes.n, 2);
  EXPECT_DOUBLE_EQ(m.rewards[0].weight, 2);
  EXPECT_EQ(m.rewards[1].target.kind, lfd_bullet::Target::kBody);
  EXPECT_EQ(m.rewards[1].target.body.index, 2);
  EXPECT_EQ(m.rewards[1].axes.n, 3);
  EXPECT_EQ(m.rewards[2].target.kind, lfd_bullet::Target::kPoint);
  EXPECT_DOUBLE_EQ(m.rewards[2].target.point[2], 3);
  EXPECT_EQ(m.rewards[2].axes.n, 1);
  EXPECT_EQ(m.rewards[2].axes.axis[0], 2);
  ASSERT_EQ(m.successes.size(), 2u);
  EXPECT_EQ(m.successes[1].axes.axis[1], 2);
  EXPECT_EQ(m.hold.steps(), 7u);
  ASSERT_EQ(m.noise.size(), 3u);
  EXPECT_EQ(m.noise[0].axes.n, 2);
  EXPECT_EQ(m.noise[1].kind, lfd_bullet::NoiseTerm::kAngVel);
  EXPECT_TRUE(m.noise[1].body.by_user_index);
  EXPECT_EQ(m.noise[2].kind, lfd_bullet::NoiseTerm::kJointVel);
  EXPECT_EQ(m.noise[2].link, 1);
}

TEST(Mapping, GoalErrorsNameTheLine) {
  const std::string ok = "obs obj:0 pos\naction obj:0 force x 1\n";
  expect_error(ok + "obs goal:g\n", "'goal:g' is not declared");
  expect_error("goal g 1\n" + ok + "obs const:g\n", "declared as goal:g");
  expect_error("goal g 1 2\ngoal g 3\n" + ok, "already declared");
  expect_error("goal g uniform 1\n" + ok, "pairs LO HI");
  expect_error("goal g uniform 2 1\n" + ok, "LO 2 is above HI 1");
  expect_error("const c\n" + ok, "line 1");
  expect_error("const c 1 x\n" + ok, "'x' is not a finite number");
  expect_error("goal g 1 2\n" + ok + "success obj:0 goal:g 0.1\n",
               "has 2 values; as a point it needs 3");
  expect_error("goal g 1 2\n" + ok + "success obj:0 goal:g 0.1 xy\n" + "success_hold 0\n",
               "success_hold '0'");
  expect_error(ok + "success_hold 2\nsuccess_hold 3\n", "given twice");
  expect_error(ok + "reward distance obj:0 1 2 3 1 xw\n", "axis selection");
  expect_error(ok + "reward distance obj:0 goal:q 1\n", "line 3");
  expect_error(ok + "reset_noise obj:0 spin 1\n", "pos, vel or angvel");
  expect_error(ok + "reset_noise obj:0 pos -1\n", "half width");
  expect_error(ok + "reset_noise joint 0 0 pos\n", "line 3");
}

}  // namespace
