// lfd_vec_env_*: thread-count independence, auto-reset, validation.
#include <cmath>
#include <vector>

#include "capi/capi_test_util.h"

namespace {

struct Trace {
  std::vector<float> obs, reward, final_obs;
  std::vector<uint32_t> flags;
};

// Steps `steps` times with a fixed pseudo-random action stream.
Trace run(const char* spec, uint32_t n, uint32_t threads, uint32_t steps) {
  Trace t;
  lfd_vec_env* v = nullptr;
  EXPECT_LFD_OK(lfd_vec_env_create(spec, nullptr, n, threads, &v));
  if (v == nullptr) return t;
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  uint32_t count = 0;
  EXPECT_LFD_OK(lfd_vec_env_info(v, &info, &count));
  EXPECT_EQ(count, n);
  std::vector<float> obs(n * info.obs_dim), fin(n * info.obs_dim, 0.0f), act(n * info.act_dim);
  std::vector<float> rew(n);
  std::vector<uint32_t> flags(n);
  EXPECT_LFD_OK(lfd_vec_env_reset(v, 42, obs.data()));
  t.obs.insert(t.obs.end(), obs.begin(), obs.end());
  uint32_t x = 12345;
  for (uint32_t s = 0; s < steps; ++s) {
    for (float& a : act) {
      x = x * 1664525u + 1013904223u;
      a = static_cast<float>(x >> 8) / static_cast<float>(1u << 24) * 2.0f - 1.0f;
    }
    EXPECT_LFD_OK(lfd_vec_env_step(v, act.data(), obs.data(), rew.data(), flags.data(),
                                   fin.data()));
    t.obs.insert(t.obs.end(), obs.begin(), obs.end());
    t.reward.insert(t.reward.end(), rew.begin(), rew.end());
    t.flags.insert(t.flags.end(), flags.begin(), flags.end());
    t.final_obs.insert(t.final_obs.end(), fin.begin(), fin.end());
  }
  EXPECT_LFD_OK(lfd_vec_env_destroy(v));
  return t;
}

TEST(VecEnvTest, OneAndTwoThreadsGiveIdenticalTrajectories) {
  // point_reach episodes end often within 300 steps, so auto-reset is covered.
  const Trace a = run("builtin:point_reach", 5, 1, 300);
  const Trace b = run("builtin:point_reach", 5, 2, 300);
  const Trace c = run("builtin:point_reach", 5, 5, 300);
  ASSERT_FALSE(a.obs.empty());
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.final_obs, b.final_obs);
  EXPECT_EQ(a.obs, c.obs);
  uint32_t ends = 0;
  for (uint32_t f : a.flags) ends += (f & (LFD_END_TERMINATED | LFD_END_TRUNCATED)) ? 1 : 0;
  EXPECT_GT(ends, 0u) << "no episode ended; auto-reset untested";
}

// The same for the simulator adapters (liblfd_mujoco, liblfd_bullet, loaded
// from beside liblfd): their steps run on the pool's workers, each env on
// whichever thread claims it, and give what one thread gives. Hopper falls
// and cartpole's pole drops within 200 random steps, so auto-reset runs too.
void expect_two_threads_step_as_one(const char* spec) {
  const Trace a = run(spec, 4, 1, 200);
  const Trace b = run(spec, 4, 2, 200);
  ASSERT_FALSE(a.obs.empty()) << spec;
  EXPECT_EQ(a.obs, b.obs) << spec;
  EXPECT_EQ(a.reward, b.reward) << spec;
  EXPECT_EQ(a.flags, b.flags) << spec;
  EXPECT_EQ(a.final_obs, b.final_obs) << spec;
  uint32_t ends = 0;
  for (uint32_t f : a.flags) ends += (f & (LFD_END_TERMINATED | LFD_END_TRUNCATED)) ? 1 : 0;
  EXPECT_GT(ends, 0u) << spec << ": no episode ended; auto-reset untested";
}

TEST(VecEnvTest, MujocoHopperOnTwoThreadsGivesTheTrajectoriesOfOne) {
  expect_two_threads_step_as_one("mujoco:hopper");
}

TEST(VecEnvTest, BulletCartpoleOnTwoThreadsGivesTheTrajectoriesOfOne) {
  expect_two_threads_step_as_one("bullet:cartpole");
}

TEST(VecEnvTest, EnvsGetDistinctSeedsAndAutoResetStartsANewEpisode) {
  lfd_vec_env* v = nullptr;
  ASSERT_LFD_OK(lfd_vec_env_create("builtin:pendulum", nullptr, 3, 2, &v));
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_LFD_OK(lfd_vec_env_info(v, &info, nullptr));
  const uint32_t od = info.obs_dim;
  std::vector<float> obs(3 * od), fin(3 * od, 7.0f), act(3, 0.0f), rew(3);
  std::vector<uint32_t> flags(3);
  ASSERT_LFD_OK(lfd_vec_env_reset(v, 7, obs.data()));
  EXPECT_NE(std::vector<float>(obs.begin(), obs.begin() + od),
            std::vector<float>(obs.begin() + od, obs.begin() + 2 * od));
  // Step to the horizon: every env ends at the same step and is reset.
  for (uint32_t s = 0; s < info.horizon; ++s) {
    ASSERT_LFD_OK(lfd_vec_env_step(v, act.data(), obs.data(), rew.data(), flags.data(),
                                   fin.data()));
    if (s + 1 < info.horizon) {
      EXPECT_EQ(flags[0], 0u);
      EXPECT_EQ(fin[0], 7.0f) << "rows of envs that did not end stay as they were";
    }
  }
  for (uint32_t i = 0; i < 3; ++i) EXPECT_TRUE(flags[i] & LFD_END_TRUNCATED);
  // The new episode's first observation differs from the last one of the old.
  EXPECT_NE(std::vector<float>(obs.begin(), obs.begin() + od),
            std::vector<float>(fin.begin(), fin.begin() + od));
  lfd_vec_env_destroy(v);
}

TEST(VecEnvTest, RefusesBadInputAndChangesNothing) {
  lfd_vec_env* v = nullptr;
  EXPECT_LFD_ERR(lfd_vec_env_create("builtin:point_reach", nullptr, 0, 1, &v),
                 LFD_E_INVALID_ARGUMENT, "num_envs is 0");
  EXPECT_LFD_ERR(lfd_vec_env_create("builtin:nope", nullptr, 2, 1, &v), LFD_E_NOT_FOUND, "nope");
  ASSERT_LFD_OK(lfd_vec_env_create("builtin:point_reach", nullptr, 2, 0, &v));
  std::vector<float> obs(12), act(4, 0.1f), rew(2);
  std::vector<uint32_t> flags(2);
  EXPECT_LFD_ERR(lfd_vec_env_step(v, act.data(), obs.data(), rew.data(), flags.data(), nullptr),
                 LFD_E_STATE, "must be reset");
  ASSERT_LFD_OK(lfd_vec_env_reset(v, 1, obs.data()));
  const std::vector<float> before = obs;
  act[3] = NAN;
  EXPECT_LFD_ERR(lfd_vec_env_step(v, act.data(), obs.data(), rew.data(), flags.data(), nullptr),
                 LFD_E_NUMERIC, "env 1 of the vector env");
  EXPECT_EQ(obs, before);
  // Nothing stepped: the same action stream still gives the same result as
  // a fresh vector env.
  act[3] = 0.1f;
  ASSERT_LFD_OK(lfd_vec_env_step(v, act.data(), obs.data(), rew.data(), flags.data(), nullptr));
  lfd_vec_env* w = nullptr;
  ASSERT_LFD_OK(lfd_vec_env_create("builtin:point_reach", nullptr, 2, 1, &w));
  std::vector<float> obs2(12);
  ASSERT_LFD_OK(lfd_vec_env_reset(w, 1, obs2.data()));
  ASSERT_LFD_OK(lfd_vec_env_step(w, act.data(), obs2.data(), rew.data(), flags.data(), nullptr));
  EXPECT_EQ(obs, obs2);
  // Wrong handle kinds.
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &env));
  EXPECT_LFD_ERR(lfd_vec_env_reset(reinterpret_cast<lfd_vec_env*>(env), 1, obs.data()),
                 LFD_E_INVALID_HANDLE, "venv");
  EXPECT_LFD_ERR(lfd_env_reset(reinterpret_cast<lfd_env*>(v), 1, obs.data()),
                 LFD_E_INVALID_HANDLE, "env");
  lfd_env_destroy(env);
  EXPECT_LFD_OK(lfd_vec_env_destroy(v));
  EXPECT_LFD_OK(lfd_vec_env_destroy(w));
  EXPECT_LFD_OK(lfd_vec_env_destroy(nullptr));
  EXPECT_LFD_ERR(lfd_vec_env_destroy(v), LFD_E_INVALID_HANDLE, "venv");
}

}  // namespace
