// lfd_bullet_recorder_* on a host's world: what it records from the host's
// own loop equals what stepping the attached env gives, and every misuse is
// refused with its own status and message, changing nothing.
#include "bt_recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bullet/bullet_test_util.h"
#include "lfd/lfd.h"
#include "lfd/lfd_bullet.h"

namespace {

using lfd_bullet_test::HostWorld;

// The ball pushed in the plane to a goal drawn at each reset, from a start
// drawn too; success held 3 steps.
const char* kMapping =
    "timestep 0.005\n"
    "substeps 4\n"
    "horizon 60\n"
    "goal target uniform 0.4 0.8 -0.3 0.3\n"
    "const scale 2\n"
    "obs obj:1 pos ball_pos\n"
    "obs obj:1 vel ball_vel\n"
    "obs goal:target\n"
    "obs const:scale\n"
    "action obj:1 force x 10\n"
    "action obj:1 force y 10\n"
    "reward distance obj:1 goal:target 1 xy\n"
    "reward ctrl 0.1\n"
    "success obj:1 goal:target 0.1 xy\n"
    "success_hold 3\n"
    "reset_noise obj:1 pos 0.05 xy\n"
    "reset_noise obj:1 vel 0.2 xy\n";
constexpr uint32_t kObs = 9;

// What the host's controller does: PD towards the goal seen in obs.
void controller(const float* obs, float* act) {
  for (int k = 0; k < 2; ++k) {
    const float a = 2.0f * (obs[6 + k] - obs[k]) - 1.0f * obs[3 + k];
    act[k] = std::max(-1.0f, std::min(1.0f, a));
  }
}

struct Recorded {
  std::vector<float> obs, act, rewards;
  uint32_t flags = 0;
};

Recorded episode_of(const lfd_dataset* ds, uint64_t index) {
  lfd_episode_info ei = LFD_EPISODE_INFO_INIT;
  EXPECT_EQ(lfd_dataset_episode_info(ds, index, &ei), LFD_OK) << lfd_last_error();
  Recorded r;
  r.obs.resize((ei.steps + 1) * kObs);
  r.act.resize(ei.steps * 2);
  r.rewards.resize(ei.steps);
  EXPECT_EQ(lfd_dataset_episode_data(ds, index, r.obs.data(), r.act.data(), r.rewards.data()),
            LFD_OK);
  r.flags = ei.end_flags;
  return r;
}

class BtRecorderTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(lfd_dataset_create(kObs, 2, &ds_), LFD_OK); }
  void TearDown() override {
    EXPECT_EQ(lfd_bullet_recorder_destroy(rec_), LFD_OK);
    lfd_env_destroy(env_);
    lfd_dataset_destroy(ds_);
  }
  lfd_bullet_recorder* create(const char* mapping = kMapping, const lfd_config* cfg = nullptr) {
    lfd_bullet_recorder* r = nullptr;
    EXPECT_EQ(lfd_bullet_recorder_create(&h_.world, mapping, cfg, ds_, &r), LFD_OK)
        << lfd_last_error();
    return r;
  }
  // The host's own step: the mapping's actions applied as lfd applies them
  // (forces scaled by 10, the body woken), then its 4 physics calls.
  void host_step(const float* act) {
    for (int k = 0; k < 4; ++k) {
      h_.ball->applyCentralForce(btVector3(10.0f * act[0], 10.0f * act[1], 0));
      h_.ball->activate();
      h_.world.stepSimulation(0.005f, 0, 0.005f);
    }
  }
  std::string error() const { return lfd_last_error(); }

  HostWorld h_;
  lfd_dataset* ds_ = nullptr;
  lfd_bullet_recorder* rec_ = nullptr;
  lfd_env* env_ = nullptr;
};

// The test the issue asks for: the episodes the recorder makes of the host's
// loop are, bit for bit, those that stepping the attached env by hand gives
// from the same start and goal with the same actions.
TEST_F(BtRecorderTest, RecordedEpisodesEqualThoseOfSteppingTheEnvByHand) {
  ASSERT_EQ(lfd_bullet_env_attach(&h_.world, kMapping, nullptr, &env_), LFD_OK) << error();
  lfd_dataset* by_hand = nullptr;
  ASSERT_EQ(lfd_dataset_create_for_env(env_, &by_hand), LFD_OK);
  rec_ = create();
  ASSERT_NE(rec_, nullptr);
  for (uint64_t seed : {3u, 4u}) {
    // By hand: reset, then the controller through lfd_env_step.
    float obs[kObs], first[kObs];
    ASSERT_EQ(lfd_env_reset(env_, seed, obs), LFD_OK) << error();
    std::copy(obs, obs + kObs, first);
    ASSERT_EQ(lfd_dataset_begin_episode(by_hand, 0), LFD_OK);
    uint32_t flags = 0;
    while (flags == 0) {
      float act[2], next[kObs], r;
      controller(obs, act);
      ASSERT_EQ(lfd_env_step(env_, act, next, &r, &flags), LFD_OK) << error();
      ASSERT_EQ(lfd_dataset_add_step(by_hand, obs, act, r), LFD_OK);
      std::copy(next, next + kObs, obs);
    }
    ASSERT_EQ(lfd_dataset_end_episode(by_hand, obs, flags), LFD_OK);

    // The host's loop from the same start (the env's reset puts the world
    // there) with the same goal, recorded.
    ASSERT_EQ(lfd_env_reset(env_, seed, obs), LFD_OK);
    // The drawn goal as the env holds it (double; the observation rounds it
    // to float): the state after the bodies (2 x 18), the step count and
    // the success streak.
    std::vector<double> state(36 + 1 + 1 + 2);
    ASSERT_EQ(lfd_env_get_state(env_, state.data()), LFD_OK);
    const double goal[2] = {state[38], state[39]};
    EXPECT_EQ(static_cast<float>(goal[0]), first[6]);
    ASSERT_EQ(lfd_bullet_recorder_set_goal(rec_, "target", goal, 2), LFD_OK) << error();
    ASSERT_EQ(lfd_bullet_recorder_begin(rec_, 0), LFD_OK) << error();
    flags = 0;
    while (flags == 0) {
      float act[2], r;
      controller(obs, act);
      host_step(act);
      ASSERT_EQ(lfd_bullet_recorder_step(rec_, act, &r, &flags), LFD_OK) << error();
      // What the host would observe itself.
      const btVector3& p = h_.ball->getWorldTransform().getOrigin();
      const btVector3& v = h_.ball->getLinearVelocity();
      const float seen[kObs] = {p.x(), p.y(), p.z(), v.x(), v.y(), v.z(), first[6], first[7], 2};
      std::copy(seen, seen + kObs, obs);
    }
  }
  struct lfd_dataset_info a = LFD_DATASET_INFO_INIT, b = LFD_DATASET_INFO_INIT;
  ASSERT_EQ(lfd_dataset_info(ds_, &a), LFD_OK);
  ASSERT_EQ(lfd_dataset_info(by_hand, &b), LFD_OK);
  ASSERT_EQ(a.episodes, 2u);
  ASSERT_EQ(b.episodes, 2u);
  EXPECT_GT(a.success_rate, 0.0);  // the controller reaches and holds: not a trivial run
  for (uint64_t e = 0; e < 2; ++e) {
    const Recorded rec = episode_of(ds_, e), hand = episode_of(by_hand, e);
    EXPECT_EQ(rec.obs, hand.obs) << "episode " << e;
    EXPECT_EQ(rec.act, hand.act);
    EXPECT_EQ(rec.rewards, hand.rewards);
    EXPECT_EQ(rec.flags, hand.flags);
  }
  // Two seeds, two different episodes.
  EXPECT_NE(episode_of(ds_, 0).obs[0], episode_of(ds_, 1).obs[0]);
  lfd_dataset_destroy(by_hand);
}

TEST_F(BtRecorderTest, TheDatasetGetsTheMappingsFieldsAndBounds) {
  rec_ = create();
  ASSERT_NE(rec_, nullptr);
  float lo[2], hi[2];
  ASSERT_EQ(lfd_dataset_action_bounds(ds_, lo, hi), LFD_OK);
  EXPECT_EQ(lo[0], -1.0f);
  EXPECT_EQ(hi[1], 1.0f);
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_EQ(lfd_dataset_info(ds_, &info), LFD_OK);
  ASSERT_EQ(info.num_fields, 4u);
  char name[LFD_NAME_MAX];
  uint32_t off = 0, size = 0;
  ASSERT_EQ(lfd_dataset_field(ds_, 2, name, &off, &size), LFD_OK);
  EXPECT_STREQ(name, "goal:target");
  EXPECT_EQ(off, 6u);
  EXPECT_EQ(size, 2u);
  // A dataset with other bounds is refused and left as it was.
  lfd_dataset* other = nullptr;
  ASSERT_EQ(lfd_dataset_create(kObs, 2, &other), LFD_OK);
  const float wlo[2] = {-2, -2}, whi[2] = {2, 2};
  ASSERT_EQ(lfd_dataset_set_action_bounds(other, wlo, whi), LFD_OK);
  lfd_bullet_recorder* r = nullptr;
  EXPECT_EQ(lfd_bullet_recorder_create(&h_.world, kMapping, nullptr, other, &r), LFD_E_DIMENSION);
  EXPECT_NE(error().find("action bounds [-2, 2] for action 0 differ"), std::string::npos)
      << error();
  EXPECT_EQ(r, nullptr);
  ASSERT_EQ(lfd_dataset_info(other, &info), LFD_OK);
  EXPECT_EQ(info.num_fields, 0u);
  lfd_dataset_destroy(other);
}

TEST_F(BtRecorderTest, MisuseIsRefusedWithItsOwnStatusAndMessage) {
  lfd_bullet_recorder* r = nullptr;
  EXPECT_EQ(lfd_bullet_recorder_create(nullptr, kMapping, nullptr, ds_, &r),
            LFD_E_INVALID_ARGUMENT);
  EXPECT_NE(error().find("'world' is NULL"), std::string::npos) << error();
  EXPECT_EQ(lfd_bullet_recorder_create(&h_.world, nullptr, nullptr, ds_, &r),
            LFD_E_INVALID_ARGUMENT);
  EXPECT_NE(error().find("'mapping' is NULL"), std::string::npos);
  EXPECT_EQ(lfd_bullet_recorder_create(&h_.world, kMapping, nullptr, ds_, nullptr),
            LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(lfd_bullet_recorder_create(&h_.world, kMapping, nullptr, nullptr, &r),
            LFD_E_INVALID_HANDLE);
  EXPECT_EQ(
      lfd_bullet_recorder_create(&h_.world, "obs obj:1 pos\nobs goal:nope\n", nullptr, ds_, &r),
      LFD_E_FORMAT);
  EXPECT_NE(error().find("line 2"), std::string::npos) << error();
  lfd_dataset* wrong = nullptr;
  ASSERT_EQ(lfd_dataset_create(kObs + 1, 2, &wrong), LFD_OK);
  EXPECT_EQ(lfd_bullet_recorder_create(&h_.world, kMapping, nullptr, wrong, &r), LFD_E_DIMENSION);
  EXPECT_NE(error().find("obs_dim 10"), std::string::npos) << error();
  lfd_dataset_destroy(wrong);
  lfd_dataset* disc = nullptr;
  ASSERT_EQ(lfd_dataset_create_discrete(kObs, 3, &disc), LFD_OK);
  EXPECT_EQ(lfd_bullet_recorder_create(&h_.world, kMapping, nullptr, disc, &r), LFD_E_DIMENSION);
  EXPECT_NE(error().find("discrete"), std::string::npos);
  lfd_dataset_destroy(disc);
  lfd_config* cfg = nullptr;
  ASSERT_EQ(lfd_config_create(&cfg), LFD_OK);
  ASSERT_EQ(lfd_config_set(cfg, "horizn", "5"), LFD_OK);
  EXPECT_EQ(lfd_bullet_recorder_create(&h_.world, kMapping, cfg, ds_, &r), LFD_E_CONFIG);
  EXPECT_NE(error().find("horizon"), std::string::npos) << error();
  lfd_config_destroy(cfg);
  EXPECT_EQ(r, nullptr);

  rec_ = create();
  ASSERT_NE(rec_, nullptr);
  const float act[2] = {0.5f, 0.0f}, nan_act[2] = {0.0f, NAN};
  EXPECT_EQ(lfd_bullet_recorder_step(rec_, act, nullptr, nullptr), LFD_E_STATE);
  EXPECT_NE(error().find("call lfd_bullet_recorder_begin first"), std::string::npos) << error();
  EXPECT_EQ(lfd_bullet_recorder_end(rec_, 0), LFD_E_STATE);
  ASSERT_EQ(lfd_bullet_recorder_begin(rec_, 0), LFD_OK);
  EXPECT_EQ(lfd_bullet_recorder_begin(rec_, 0), LFD_E_STATE);
  EXPECT_NE(error().find("lfd_bullet_recorder_end"), std::string::npos);
  host_step(act);
  EXPECT_EQ(lfd_bullet_recorder_step(rec_, nan_act, nullptr, nullptr), LFD_E_NUMERIC);
  EXPECT_NE(error().find("act[1] is nan"), std::string::npos) << error();
  EXPECT_EQ(lfd_bullet_recorder_step(rec_, nullptr, nullptr, nullptr), LFD_E_INVALID_ARGUMENT);
  // Goals: unknown, wrong size, NaN, a constant, NULLs.
  const double g2[2] = {0.5, 0.0}, g3[3] = {0, 0, 0}, gnan[2] = {NAN, 0};
  EXPECT_EQ(lfd_bullet_recorder_set_goal(rec_, "targte", g2, 2), LFD_E_NOT_FOUND);
  EXPECT_NE(error().find("its goals: target"), std::string::npos) << error();
  EXPECT_EQ(lfd_bullet_recorder_set_goal(rec_, "target", g3, 3), LFD_E_DIMENSION);
  EXPECT_NE(error().find("has 2 values; 3 given"), std::string::npos) << error();
  EXPECT_EQ(lfd_bullet_recorder_set_goal(rec_, "target", gnan, 2), LFD_E_NUMERIC);
  EXPECT_EQ(lfd_bullet_recorder_set_goal(rec_, "scale", g2, 1), LFD_E_UNSUPPORTED);
  EXPECT_EQ(lfd_bullet_recorder_set_goal(rec_, nullptr, g2, 2), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(lfd_bullet_recorder_set_goal(rec_, "target", nullptr, 2), LFD_E_INVALID_ARGUMENT);
  // None of that recorded anything or closed the episode: a good step does.
  float reward = 0;
  uint32_t flags = 1;
  ASSERT_EQ(lfd_bullet_recorder_step(rec_, act, &reward, &flags), LFD_OK) << error();
  EXPECT_EQ(flags, 0u);
  ASSERT_EQ(lfd_bullet_recorder_end(rec_, LFD_END_TRUNCATED), LFD_OK);
  lfd_episode_info ei = LFD_EPISODE_INFO_INIT;
  ASSERT_EQ(lfd_dataset_episode_info(ds_, 0, &ei), LFD_OK);
  EXPECT_EQ(ei.steps, 1u);

  // Handles: forged, NULL, another kind, destroyed.
  int local = 0;
  auto* forged = reinterpret_cast<lfd_bullet_recorder*>(&local);
  EXPECT_EQ(lfd_bullet_recorder_begin(forged, 0), LFD_E_INVALID_HANDLE);
  EXPECT_EQ(lfd_bullet_recorder_begin(nullptr, 0), LFD_E_INVALID_HANDLE);
  EXPECT_EQ(lfd_bullet_recorder_destroy(forged), LFD_E_INVALID_HANDLE);
  EXPECT_EQ(lfd_bullet_recorder_destroy(nullptr), LFD_OK);
  lfd_bullet_recorder* gone = rec_;
  ASSERT_EQ(lfd_bullet_recorder_destroy(rec_), LFD_OK);
  rec_ = nullptr;
  EXPECT_EQ(lfd_bullet_recorder_step(gone, act, nullptr, nullptr), LFD_E_INVALID_HANDLE);
  EXPECT_EQ(lfd_bullet_recorder_destroy(gone), LFD_E_INVALID_HANDLE);
  EXPECT_NE(error().find("destroyed"), std::string::npos);
}

// A body the host breaks ends the episode as a simulation failure without
// the bad transition; a broken world cannot begin one.
TEST_F(BtRecorderTest, ABrokenWorldIsASimFailureNotATransition) {
  rec_ = create();
  ASSERT_NE(rec_, nullptr);
  const float act[2] = {0.2f, 0.0f};
  ASSERT_EQ(lfd_bullet_recorder_begin(rec_, 0), LFD_OK);
  host_step(act);
  ASSERT_EQ(lfd_bullet_recorder_step(rec_, act, nullptr, nullptr), LFD_OK);
  h_.ball->setLinearVelocity(btVector3(NAN, 0, 0));
  uint32_t flags = 0;
  float reward = 1;
  ASSERT_EQ(lfd_bullet_recorder_step(rec_, act, &reward, &flags), LFD_OK) << error();
  EXPECT_EQ(flags, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
  EXPECT_EQ(reward, 0.0f);
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_EQ(lfd_dataset_info(ds_, &info), LFD_OK);
  EXPECT_EQ(info.episodes, 1u);
  EXPECT_EQ(info.steps, 1u);
  EXPECT_EQ(lfd_bullet_recorder_begin(rec_, 0), LFD_E_NUMERIC);
  EXPECT_NE(error().find("cannot begin there"), std::string::npos) << error();
  h_.ball->setLinearVelocity(btVector3(0, 0, 0));
  EXPECT_EQ(lfd_bullet_recorder_begin(rec_, 0), LFD_OK);
}

// Held success: the episode ends as SUCCESS only once the ball has been
// within the radius on success_hold steps running, and the horizon option
// overrides the mapping's.
TEST_F(BtRecorderTest, SuccessMustBeHeldAndTheHorizonEnds) {
  lfd_dataset_destroy(ds_);
  ASSERT_EQ(lfd_dataset_create(3, 2, &ds_), LFD_OK);
  rec_ = create(
      "obs obj:1 pos\naction obj:1 force x 1\naction obj:1 force y 1\n"
      "goal g 0 0 0.1\nsuccess obj:1 goal:g 0.05\nsuccess_hold 4\nhorizon 50\n");
  ASSERT_NE(rec_, nullptr);
  ASSERT_EQ(lfd_bullet_recorder_begin(rec_, 0), LFD_OK);
  const float zero[2] = {0, 0};
  uint32_t flags = 0;
  int steps = 0;
  while (flags == 0) {
    host_step(zero);
    ASSERT_EQ(lfd_bullet_recorder_step(rec_, zero, nullptr, &flags), LFD_OK);
    ++steps;
  }
  EXPECT_EQ(steps, 4);
  EXPECT_EQ(flags, LFD_END_SUCCESS | LFD_END_TERMINATED);
  // The goal moved away: no success, the horizon (from cfg) ends it.
  lfd_bullet_recorder* r2 = nullptr;
  lfd_config* cfg = nullptr;
  ASSERT_EQ(lfd_config_create(&cfg), LFD_OK);
  ASSERT_EQ(lfd_config_set(cfg, "horizon", "6"), LFD_OK);
  ASSERT_EQ(lfd_bullet_recorder_create(&h_.world,
                                       "obs obj:1 pos\naction obj:1 force x 1\n"
                                       "action obj:1 force y 1\ngoal g 0 0 0.1\n"
                                       "success obj:1 goal:g 0.05\nsuccess_hold 4\n",
                                       cfg, ds_, &r2),
            LFD_OK)
      << error();
  const double far[3] = {1, 0, 0.1};
  ASSERT_EQ(lfd_bullet_recorder_set_goal(r2, "g", far, 3), LFD_OK);
  ASSERT_EQ(lfd_bullet_recorder_begin(r2, 0), LFD_OK);
  flags = 0;
  steps = 0;
  while (flags == 0) {
    host_step(zero);
    ASSERT_EQ(lfd_bullet_recorder_step(r2, zero, nullptr, &flags), LFD_OK);
    ++steps;
  }
  EXPECT_EQ(steps, 6);
  EXPECT_EQ(flags, LFD_END_TRUNCATED);
  EXPECT_EQ(lfd_bullet_recorder_destroy(r2), LFD_OK);
  lfd_config_destroy(cfg);
}

}  // namespace
