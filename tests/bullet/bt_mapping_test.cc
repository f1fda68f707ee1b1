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
  EXPECT_DOUBLE_EQ(m.rewards[1].point[2], 0.5);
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

}  // namespace
