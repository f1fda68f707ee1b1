#include "mj_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "adapter_error.h"
#include "mujoco/mj_test_util.h"

namespace lfd_mujoco {
namespace {

using lfd_adapter::AdapterError;

class MappingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    m_ = lfd_mujoco_test::load_text(lfd_mujoco_test::kCartXml);
    ASSERT_NE(m_, nullptr);
    d_ = mj_makeData(m_);
    mj_forward(m_, d_);
  }
  void TearDown() override {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  // The LFD_E_FORMAT message for a mapping text ("" if it was accepted).
  std::string refuse(const std::string& text) {
    try {
      Mapping map(text.c_str(), m_);
    } catch (const AdapterError& e) {
      EXPECT_EQ(e.status(), LFD_E_FORMAT) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "accepted: " << text;
    return "";
  }
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

TEST_F(MappingTest, LayoutOfTheFullExample) {
  Mapping map(lfd_mujoco_test::kCartMapping, m_);
  // cart 2, pole 1, pole_vel 1, tip 2, rel 3, sens 1
  EXPECT_EQ(map.obs_dim(), 10u);
  EXPECT_EQ(map.act_dim(), 1u);
  ASSERT_EQ(map.fields().size(), 6u);
  EXPECT_EQ(map.fields()[0].name, "cart");
  EXPECT_EQ(map.fields()[0].size, 2u);
  EXPECT_EQ(map.fields()[4].name, "rel");
  EXPECT_EQ(map.fields()[4].offset, 6u);
  EXPECT_EQ(map.fields()[4].size, 3u);
  EXPECT_EQ(map.horizon(), 200u);
  EXPECT_EQ(map.frame_skip(), 2);
  ASSERT_EQ(map.low().size(), 1u);
  EXPECT_EQ(map.low()[0], -1.0f);
  EXPECT_EQ(map.high()[0], 1.0f);
  EXPECT_TRUE(map.has_success());
}

TEST_F(MappingTest, ObserveReadsTheModel) {
  Mapping map(lfd_mujoco_test::kCartMapping, m_);
  d_->qpos[0] = 0.3;
  d_->qpos[1] = 0.2;
  d_->qvel[0] = -1.5;
  d_->qvel[1] = 0.7;
  mj_forward(m_, d_);
  float obs[10];
  map.observe(d_, obs);
  const int tip = mj_name2id(m_, mjOBJ_SITE, "tip");
  const int target = mj_name2id(m_, mjOBJ_BODY, "target");
  EXPECT_FLOAT_EQ(obs[0], 0.3f);
  EXPECT_FLOAT_EQ(obs[1], -1.5f);
  EXPECT_FLOAT_EQ(obs[2], 0.2f);
  EXPECT_FLOAT_EQ(obs[3], 0.7f);
  EXPECT_FLOAT_EQ(obs[4], static_cast<float>(d_->site_xpos[3 * tip + 0]));
  EXPECT_FLOAT_EQ(obs[5], static_cast<float>(d_->site_xpos[3 * tip + 2]));
  for (int k = 0; k < 3; ++k)
    EXPECT_FLOAT_EQ(obs[6 + k], static_cast<float>(d_->xpos[3 * target + k] -
                                                   d_->site_xpos[3 * tip + k]));
  EXPECT_FLOAT_EQ(obs[9], 0.2f);  // jointpos sensor
}

TEST_F(MappingTest, RewardAndEndFlagsRecomputed) {
  Mapping map(lfd_mujoco_test::kCartMapping, m_);
  map.snapshot(d_);
  const int cart = mj_name2id(m_, mjOBJ_BODY, "cart");
  const int tip = mj_name2id(m_, mjOBJ_SITE, "tip");
  const int target = mj_name2id(m_, mjOBJ_BODY, "target");
  const double x0 = d_->xpos[3 * cart];
  const double t0 = d_->time;
  const float act[1] = {0.5f};
  map.apply(act, d_);
  EXPECT_EQ(d_->ctrl[0], 0.5);
  for (int i = 0; i < 2; ++i) mj_step(m_, d_);
  double dist = 0;
  for (int k = 0; k < 3; ++k) {
    const double dk = d_->xpos[3 * target + k] - d_->site_xpos[3 * tip + k];
    dist += dk * dk;
  }
  dist = std::sqrt(dist);
  const double expect = 1.0 - 0.1 * 0.25 + 2.0 * (d_->xpos[3 * cart] - x0) / (d_->time - t0) -
                        dist + (dist < 0.1 ? 5.0 : 0.0);
  EXPECT_NEAR(map.reward(d_, act), expect, 1e-5);
  EXPECT_EQ(map.end_flags(d_), 0u);
  // Tip below 0.7 (the pole hangs down): terminated.
  d_->qpos[1] = 3.0;
  mj_forward(m_, d_);
  EXPECT_EQ(map.end_flags(d_), LFD_END_TERMINATED);
  // Tip on the target: success (which ends the episode too).
  Mapping near("obs q qpos slider\naction push\nsuccess distance site:tip body:target below 1.2\n",
               m_);
  d_->qpos[1] = 0.0;
  mj_forward(m_, d_);
  EXPECT_EQ(near.end_flags(d_), LFD_END_SUCCESS | LFD_END_TERMINATED);
}

TEST_F(MappingTest, UnknownNamesAreRefusedNamingThemAndTheCloseOnes) {
  const std::string msg = refuse("obs a qpos slider\nobs b pos body:cartt\naction push\n");
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'cartt'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("closest: 'cart'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("target"), std::string::npos) << msg;  // the valid names
  const std::string act = refuse("obs a qpos slider\naction pushh\n");
  EXPECT_NE(act.find("no actuator named 'pushh'"), std::string::npos) << act;
  EXPECT_NE(act.find("'push'"), std::string::npos) << act;
  EXPECT_NE(refuse("obs a qpos sliderr\naction push\n").find("no joint named 'sliderr'"),
            std::string::npos);
  EXPECT_NE(refuse("obs a sensor nope\naction push\n").find("no sensor named 'nope'"),
            std::string::npos);
  EXPECT_NE(refuse("obs a pos site:nope\naction push\n").find("no site named"),
            std::string::npos);
}

TEST_F(MappingTest, SyntaxErrorsNameTheLine) {
  EXPECT_NE(refuse("obs a qpos slider\naction push\nfly away\n").find("line 3: unknown keyword "
                                                                       "'fly'"),
            std::string::npos);
  EXPECT_NE(refuse("obs a qpos slider\naction push\nreward abc alive\n").find("line 3"),
            std::string::npos);
  EXPECT_NE(refuse("obs a pos cart\naction push\n").find("body:NAME"), std::string::npos);
  // A vector where one value is needed.
  EXPECT_NE(refuse("obs a qpos slider\naction push\nterminate pos body:cart below 1\n")
                .find("single value"),
            std::string::npos);
  EXPECT_NE(refuse("obs a qpos slider\naction push\nterminate pos body:cart z sideways 1\n")
                .find("unknown condition"),
            std::string::npos);
  EXPECT_NE(refuse("obs a qpos slider\naction push\nhorizon -3\n").find("horizon"),
            std::string::npos);
  EXPECT_NE(refuse("obs a qpos slider\nobs b qvel slider\nobs a qpos hinge\naction push\n")
                .find("adjacent"),
            std::string::npos);
  EXPECT_NE(refuse("obs a qpos slider\naction push push\n").find("twice"), std::string::npos);
  EXPECT_NE(refuse("action push\n").find("no 'obs' line"), std::string::npos);
  EXPECT_NE(refuse("obs a qpos slider\n").find("no 'action' line"), std::string::npos);
  EXPECT_NE(refuse("obs a qpos slider extra\naction push\n").find("line 1"), std::string::npos);
  // Issue 18, finding 9: a setting given twice is refused, not "last wins".
  EXPECT_NE(refuse("obs a qpos slider\naction push\nhorizon 10\nhorizon 20\n")
                .find("line 4: horizon is given again (first on line 3)"),
            std::string::npos);
  EXPECT_NE(refuse("obs a qpos slider\naction push\nframe_skip 2\nframe_skip 2\n")
                .find("frame_skip is given again"),
            std::string::npos);
}

TEST_F(MappingTest, AllActuatorsUnlimitedBoundsAndCtrlObservation) {
  Mapping map("obs c ctrl\naction *\n", m_);
  EXPECT_EQ(map.act_dim(), 2u);
  EXPECT_EQ(map.obs_dim(), 2u);
  // push is limited, twist is not: its bound is the float range.
  ASSERT_EQ(map.high().size(), 2u);
  EXPECT_EQ(map.high()[0], 1.0f);
  EXPECT_GT(map.high()[1], 1e38f);
  const float act[2] = {0.25f, -3.0f};
  map.apply(act, d_);
  float obs[2];
  map.observe(d_, obs);
  EXPECT_EQ(obs[0], 0.25f);
  EXPECT_EQ(obs[1], -3.0f);
  Mapping twist("obs q qvel hinge\naction twist\n", m_);
  EXPECT_TRUE(twist.low().empty());
}

// Issue 20: constants and goals observed and measured to, distances over
// chosen axes, success held for N steps, goals as state.
TEST_F(MappingTest, GoalsConstantsAxesAndHeldSuccess) {
  Mapping map(
      "const bias 1 2\n"
      "goal aim 1 0 1.1\n"
      "goal spot uniform 0 1 -1 -0.5\n"
      "obs b pos const:bias\n"
      "obs g pos goal:aim xz\n"
      "obs s pos goal:spot\n"
      "obs to relpos site:tip goal:aim x\n"
      "action push\n"
      "reward -1 distance site:tip goal:aim xy\n"
      "reward -2 distance site:tip goal:spot xy\n"
      "success distance site:tip goal:aim x below 0.05\n"
      "success_hold 3\n",
      m_);
  EXPECT_EQ(map.obs_dim(), 2u + 2u + 2u + 1u);
  EXPECT_EQ(map.success_hold(), 3u);
  EXPECT_EQ(map.state_dim(), 1u + 3u + 2u);  // streak, aim, spot (not the constant)
  const int tip = mj_name2id(m_, mjOBJ_SITE, "tip");
  const double* p = d_->site_xpos + 3 * tip;
  float obs[7];
  map.observe(d_, obs);
  EXPECT_EQ(obs[0], 1.0f);
  EXPECT_EQ(obs[1], 2.0f);
  EXPECT_FLOAT_EQ(obs[2], 1.0f);   // aim x
  EXPECT_FLOAT_EQ(obs[3], 1.1f);   // aim z
  EXPECT_FLOAT_EQ(obs[4], 0.5f);   // spot: the centre of its box until drawn
  EXPECT_FLOAT_EQ(obs[5], -0.75f);
  EXPECT_FLOAT_EQ(obs[6], static_cast<float>(1.0 - p[0]));
  const float act[1] = {0};
  // spot is 2-D: its values pair with the axes x, y.
  const double expect = -std::hypot(p[0] - 1.0, p[1]) - 2 * std::hypot(p[0] - 0.5, p[1] + 0.75);
  EXPECT_NEAR(map.reward(d_, act), expect, 1e-6);
  // Goals drawn from a seed: the same seed, the same goal; inside the box.
  lfd_adapter::Rng r1(9), r2(9), r3(10);
  map.sample_goals(r1);
  map.observe(d_, obs);
  const float s0 = obs[4], s1 = obs[5];
  EXPECT_GE(s0, 0.0f);
  EXPECT_LE(s0, 1.0f);
  EXPECT_LE(s1, -0.5f);
  map.sample_goals(r3);
  map.observe(d_, obs);
  EXPECT_NE(obs[4], s0);
  map.sample_goals(r2);
  map.observe(d_, obs);
  EXPECT_EQ(obs[4], s0);
  // Held success: the tip's x is far from aim's; set aim onto it.
  EXPECT_EQ(map.end_flags(d_), 0u);
  const double on[3] = {p[0], 5, 5};  // only x is measured
  map.goals().set("aim", on, 3);
  map.begin_episode();
  EXPECT_EQ(map.end_flags(d_), 0u);
  EXPECT_EQ(map.end_flags(d_), 0u);
  EXPECT_EQ(map.end_flags(d_), LFD_END_SUCCESS | LFD_END_TERMINATED);
  double state[6];
  map.get_state(state);
  EXPECT_EQ(state[0], 3.0);
  EXPECT_EQ(state[1], p[0]);
  // Setting goals: the errors of Goals::set, nothing changed by them.
  const double two[2] = {0, 0};
  auto status_of = [&](const char* name, const double* v, uint32_t n) {
    try {
      map.goals().set(name, v, n);
    } catch (const AdapterError& e) {
      return e.status();
    }
    return LFD_OK;
  };
  EXPECT_EQ(status_of("bias", two, 2), LFD_E_UNSUPPORTED);
  EXPECT_EQ(status_of("aim", two, 2), LFD_E_DIMENSION);
  EXPECT_EQ(status_of("nope", two, 2), LFD_E_NOT_FOUND);
  map.get_state(state);
  EXPECT_EQ(state[1], p[0]);
}

TEST_F(MappingTest, GoalLinesAreChecked) {
  EXPECT_NE(refuse("obs a pos goal:g\naction push\n").find("'goal:g' is not declared"),
            std::string::npos);
  EXPECT_NE(refuse("goal g 1 2\nobs a relpos site:tip goal:g\naction push\n")
                .find("line 2: goal:g has 2 values"),
            std::string::npos);
  EXPECT_NE(refuse("goal g 1 2 3\nobs a linvel goal:g\naction push\n").find("a point"),
            std::string::npos);
  EXPECT_NE(refuse("const c 1\nconst c 2\nobs a pos const:c\naction push\n")
                .find("already declared"),
            std::string::npos);
  EXPECT_NE(refuse("obs a qpos slider\naction push\nsuccess_hold 0\n").find("success_hold"),
            std::string::npos);
  EXPECT_NE(refuse("obs a qpos slider\naction push\nsuccess distance site:tip body:target xq "
                   "below 1\n")
                .find("line 3"),
            std::string::npos);
}

TEST_F(MappingTest, ClosestNames) {
  const std::vector<std::string> c = closest_names("torsoo", {"torso", "thigh", "foot"}, 3);
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c[0], "torso");
}

}  // namespace
}  // namespace lfd_mujoco
