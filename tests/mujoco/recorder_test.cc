#include "recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lfd/lfd.h"
#include "lfd/lfd_mujoco.h"
#include "mujoco/mj_test_util.h"

namespace {

// Reward terms recomputed by hand (no Mapping): alive, ctrl cost, velocity.
constexpr const char* kMapping = R"(
obs q qpos slider hinge
obs v qvel slider hinge
action push
reward 1 alive
reward -0.5 ctrl_sq
reward 3 velocity body:cart x
terminate qpos slider outside -2 2
horizon 25
)";

class RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    m_ = lfd_mujoco_test::load_text(lfd_mujoco_test::kCartXml);
    ASSERT_NE(m_, nullptr);
    d_ = mj_makeData(m_);
    ASSERT_EQ(lfd_dataset_create(4, 1, &ds_), LFD_OK);
  }
  void TearDown() override {
    lfd_mujoco_recorder_destroy(rec_);
    lfd_dataset_destroy(ds_);
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  lfd_dataset* ds_ = nullptr;
  lfd_mujoco_recorder* rec_ = nullptr;
};

TEST_F(RecorderTest, RecordsEpisodesWhoseRewardsMatchARecomputation) {
  ASSERT_EQ(lfd_mujoco_recorder_create(m_, d_, kMapping, nullptr, ds_, &rec_), LFD_OK)
      << lfd_last_error();
  const int cart = mj_name2id(m_, mjOBJ_BODY, "cart");
  std::vector<double> expected_returns;
  for (int ep = 0; ep < 2; ++ep) {
    mj_resetData(m_, d_);
    mj_forward(m_, d_);
    ASSERT_EQ(lfd_mujoco_recorder_begin(rec_, ep), LFD_OK) << lfd_last_error();
    double ret = 0.0;
    uint32_t flags = 0;
    int steps = 0;
    while (flags == 0) {
      const float act = ep == 0 ? 0.3f : (steps % 3 ? 1.0f : -0.2f);
      const double x0 = d_->xpos[3 * cart], t0 = d_->time;
      d_->ctrl[0] = act;
      mj_step(m_, d_);  // the host's loop: one or more steps per record
      mj_step(m_, d_);
      float r = 0;
      ASSERT_EQ(lfd_mujoco_recorder_step(rec_, &act, &r, &flags), LFD_OK) << lfd_last_error();
      const double expect = 1.0 - 0.5 * act * act + 3.0 * (d_->xpos[3 * cart] - x0) / (d_->time - t0);
      EXPECT_NEAR(r, expect, 1e-4) << "episode " << ep << " step " << steps;
      ret += r;
      ++steps;
      ASSERT_LE(steps, 25);
    }
    expected_returns.push_back(ret);
    if (steps == 25) {
      EXPECT_EQ(flags, LFD_END_TRUNCATED);
    } else {
      EXPECT_EQ(flags, LFD_END_TERMINATED);
    }
  }
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_EQ(lfd_dataset_info(ds_, &info), LFD_OK);
  EXPECT_EQ(info.episodes, 2u);
  EXPECT_EQ(info.num_fields, 2u);
  for (uint32_t e = 0; e < 2; ++e) {
    lfd_episode_info ei = LFD_EPISODE_INFO_INIT;
    ASSERT_EQ(lfd_dataset_episode_info(ds_, e, &ei), LFD_OK);
    EXPECT_NEAR(ei.episode_return, expected_returns[e], 1e-3);
    EXPECT_EQ(ei.quality_level, static_cast<int32_t>(e));
  }
}

TEST_F(RecorderTest, HandlesAreValidated) {
  ASSERT_EQ(lfd_mujoco_recorder_create(m_, d_, kMapping, nullptr, ds_, &rec_), LFD_OK);
  int forged = 0;
  auto* fake = reinterpret_cast<lfd_mujoco_recorder*>(&forged);
  EXPECT_EQ(lfd_mujoco_recorder_begin(fake, 0), LFD_E_INVALID_HANDLE);
  EXPECT_EQ(lfd_mujoco_recorder_destroy(fake), LFD_E_INVALID_HANDLE);
  EXPECT_EQ(lfd_mujoco_recorder_begin(nullptr, 0), LFD_E_INVALID_HANDLE);
  EXPECT_EQ(lfd_mujoco_recorder_destroy(nullptr), LFD_OK);
  lfd_mujoco_recorder* gone = rec_;
  ASSERT_EQ(lfd_mujoco_recorder_destroy(rec_), LFD_OK);
  rec_ = nullptr;
  const float act = 0;
  EXPECT_EQ(lfd_mujoco_recorder_step(gone, &act, nullptr, nullptr), LFD_E_INVALID_HANDLE);
  EXPECT_EQ(lfd_mujoco_recorder_end(gone, 0), LFD_E_INVALID_HANDLE);
  EXPECT_EQ(lfd_mujoco_recorder_destroy(gone), LFD_E_INVALID_HANDLE);
}

// Issue 18, finding 11: a destroyed recorder's handle never names a later
// recorder, even one that reuses its memory (handles are never reissued).
TEST_F(RecorderTest, AStaleHandleNeverNamesALaterRecorder) {
  std::vector<lfd_mujoco_recorder*> seen;
  for (int i = 0; i < 50; ++i) {
    lfd_mujoco_recorder* r = nullptr;
    ASSERT_EQ(lfd_mujoco_recorder_create(m_, d_, kMapping, nullptr, ds_, &r), LFD_OK)
        << lfd_last_error();
    for (lfd_mujoco_recorder* old : seen) ASSERT_NE(old, r) << "handle reissued at " << i;
    ASSERT_EQ(lfd_mujoco_recorder_destroy(r), LFD_OK);
    // Freed and allocated again (same size): the old handle must stay dead.
    EXPECT_EQ(lfd_mujoco_recorder_begin(r, 0), LFD_E_INVALID_HANDLE);
    seen.push_back(r);
  }
  lfd_mujoco_recorder* live = nullptr;
  ASSERT_EQ(lfd_mujoco_recorder_create(m_, d_, kMapping, nullptr, ds_, &live), LFD_OK);
  for (lfd_mujoco_recorder* old : seen) EXPECT_EQ(lfd_mujoco_recorder_destroy(old), LFD_E_INVALID_HANDLE);
  EXPECT_EQ(lfd_mujoco_recorder_destroy(live), LFD_OK);
}

TEST_F(RecorderTest, OrderNumbersAndDims) {
  ASSERT_EQ(lfd_mujoco_recorder_create(m_, d_, kMapping, nullptr, ds_, &rec_), LFD_OK);
  const float act = 0.1f;
  EXPECT_EQ(lfd_mujoco_recorder_step(rec_, &act, nullptr, nullptr), LFD_E_STATE);
  EXPECT_EQ(lfd_mujoco_recorder_end(rec_, 0), LFD_E_STATE);
  mj_forward(m_, d_);
  ASSERT_EQ(lfd_mujoco_recorder_begin(rec_, 0), LFD_OK);
  EXPECT_EQ(lfd_mujoco_recorder_begin(rec_, 0), LFD_E_STATE);
  const float nan = NAN;
  EXPECT_EQ(lfd_mujoco_recorder_step(rec_, &nan, nullptr, nullptr), LFD_E_NUMERIC);
  mj_step(m_, d_);
  ASSERT_EQ(lfd_mujoco_recorder_step(rec_, &act, nullptr, nullptr), LFD_OK);
  ASSERT_EQ(lfd_mujoco_recorder_end(rec_, LFD_END_TRUNCATED), LFD_OK) << lfd_last_error();
  lfd_dataset* wrong = nullptr;
  ASSERT_EQ(lfd_dataset_create(5, 1, &wrong), LFD_OK);
  lfd_mujoco_recorder* r2 = nullptr;
  EXPECT_EQ(lfd_mujoco_recorder_create(m_, d_, kMapping, nullptr, wrong, &r2), LFD_E_DIMENSION);
  lfd_dataset_destroy(wrong);
  EXPECT_EQ(lfd_mujoco_recorder_create(m_, d_, "obs q qpos nope\naction push\n", nullptr, ds_,
                                       &r2),
            LFD_E_FORMAT);
  EXPECT_EQ(r2, nullptr);
}

TEST_F(RecorderTest, MuJoCoAutoResetEndsTheEpisodeAsSimFailure) {
  ASSERT_EQ(lfd_mujoco_recorder_create(m_, d_, kMapping, nullptr, ds_, &rec_), LFD_OK);
  mj_forward(m_, d_);
  ASSERT_EQ(lfd_mujoco_recorder_begin(rec_, 0), LFD_OK);
  const float act = 0.0f;
  mj_step(m_, d_);
  ASSERT_EQ(lfd_mujoco_recorder_step(rec_, &act, nullptr, nullptr), LFD_OK);
  d_->qvel[1] = 1e15;
  mju_user_warning = [](const char*) {};  // the host's own warning handler
  mj_step(m_, d_);                        // MuJoCo resets the data
  mju_user_warning = nullptr;
  uint32_t flags = 0;
  ASSERT_EQ(lfd_mujoco_recorder_step(rec_, &act, nullptr, &flags), LFD_OK) << lfd_last_error();
  EXPECT_EQ(flags, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  ASSERT_EQ(lfd_dataset_info(ds_, &info), LFD_OK);
  EXPECT_EQ(info.episodes, 1u);
  EXPECT_EQ(info.steps, 1u);  // the bad transition is not recorded
}

}  // namespace
