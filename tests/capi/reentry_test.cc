// Re-entry from host callbacks (issue 18, findings 1 and 11): a callback env
// whose step or reset uses another lfd env on the same thread must get its own
// outputs back, and lfd_last_error() describes the outer call only.
#include "capi_test_util.h"

#include <cstring>

namespace {

// An outer env of obs_dim outer_dim whose reset and step write their own
// observation first and then drive an inner lfd env (a wrapper env).
struct Wrapper {
  lfd_env* inner = nullptr;
  uint32_t outer_dim = 0, inner_dim = 6;
  bool nested_failure = false;  // also make a nested call that fails
};

constexpr float kOuterObs[] = {1.5f, -2.5f, 3.25f, -4.75f, 5.5f, -6.125f, 7.0f};

int32_t wrapper_reset(uint64_t seed, float* obs_out, void* user) {
  auto* w = static_cast<Wrapper*>(user);
  std::copy(kOuterObs, kOuterObs + w->outer_dim, obs_out);  // written before the nested call
  std::vector<float> inner_obs(w->inner_dim);
  if (lfd_env_reset(w->inner, seed, inner_obs.data()) != LFD_OK) return 1;
  if (w->nested_failure) lfd_env_reset(w->inner, seed, nullptr);  // fails: obs_out is NULL
  return 0;
}

int32_t wrapper_step(const float* act, float* obs_out, float* reward_out, uint32_t* end_flags_out,
                     void* user) {
  auto* w = static_cast<Wrapper*>(user);
  std::copy(kOuterObs, kOuterObs + w->outer_dim, obs_out);
  std::vector<float> inner_obs(w->inner_dim);
  float r = 0;
  uint32_t flags = 0;
  if (lfd_env_step(w->inner, act, inner_obs.data(), &r, &flags) != LFD_OK) return 1;
  *reward_out = 0.5f;
  *end_flags_out = 0;
  return 0;
}

lfd_env_callbacks wrapper_callbacks(uint32_t obs_dim) {
  return lfd_test::box_env_callbacks(obs_dim, 2, 50, /*bounded=*/false, "wrapper", wrapper_reset,
                                     wrapper_step);
}

class Reentry : public ::testing::TestWithParam<uint32_t> {};

// obs_dim 2 (smaller than point_reach's 6: the nested call needs more staging
// than the outer one; this was a heap-use-after-free) and 6 (equal: the outer
// call returned the inner env's observation).
TEST_P(Reentry, ANestedEnvCallDoesNotTouchTheOuterCallsOutputs) {
  const uint32_t outer_dim = GetParam();
  lfd_env* inner = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &inner));
  struct lfd_env_info info;
  info.struct_size = sizeof info;
  ASSERT_LFD_OK(lfd_env_info(inner, &info));
  ASSERT_EQ(info.obs_dim, 6u);
  Wrapper w;
  w.inner = inner;
  w.outer_dim = outer_dim;
  lfd_env_callbacks cb = wrapper_callbacks(outer_dim);
  lfd_env* outer = nullptr;
  ASSERT_LFD_OK(lfd_env_create_callbacks(&cb, &w, &outer));

  std::vector<float> obs(outer_dim, 0.0f);
  ASSERT_LFD_OK(lfd_env_reset(outer, 7, obs.data()));
  for (uint32_t i = 0; i < outer_dim; ++i) EXPECT_EQ(obs[i], kOuterObs[i]) << "reset, " << i;
  const float act[2] = {0.1f, -0.2f};
  for (int t = 0; t < 5; ++t) {
    std::fill(obs.begin(), obs.end(), 0.0f);
    float reward = 0;
    uint32_t flags = 0;
    ASSERT_LFD_OK(lfd_env_step(outer, act, obs.data(), &reward, &flags));
    for (uint32_t i = 0; i < outer_dim; ++i) EXPECT_EQ(obs[i], kOuterObs[i]) << "step, " << i;
    EXPECT_EQ(reward, 0.5f);
  }
  EXPECT_LFD_OK(lfd_env_destroy(outer));
  EXPECT_LFD_OK(lfd_env_destroy(inner));
}

INSTANTIATE_TEST_SUITE_P(OuterDims, Reentry, ::testing::Values(2u, 6u));

// A callback that calls lfd on its own env gets LFD_E_BUSY, not corruption.
struct SelfUser {
  lfd_env* self = nullptr;
  lfd_status nested = LFD_OK;
};
int32_t self_reset(uint64_t, float* obs_out, void* user) {
  auto* u = static_cast<SelfUser*>(user);
  obs_out[0] = 1.0f;
  obs_out[1] = 2.0f;
  float o[2];
  u->nested = lfd_env_reset(u->self, 1, o);
  return 0;
}

TEST(ReentrySelf, ACallbackCallingItsOwnEnvIsRefusedAsBusy) {
  SelfUser u;
  lfd_env_callbacks cb = wrapper_callbacks(2);
  cb.reset = self_reset;
  ASSERT_LFD_OK(lfd_env_create_callbacks(&cb, &u, &u.self));
  float obs[2] = {0, 0};
  ASSERT_LFD_OK(lfd_env_reset(u.self, 3, obs));
  EXPECT_EQ(u.nested, LFD_E_BUSY);
  EXPECT_EQ(obs[0], 1.0f);
  EXPECT_EQ(obs[1], 2.0f);
  EXPECT_LFD_OK(lfd_env_destroy(u.self));
}

// Finding 11: a nested call's failure inside a successful outer call leaves
// no message behind.
TEST(ReentryLastError, ASuccessfulOuterCallClearsANestedCallsMessage) {
  lfd_env* inner = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &inner));
  Wrapper w;
  w.inner = inner;
  w.outer_dim = 6;
  w.nested_failure = true;
  lfd_env_callbacks cb = wrapper_callbacks(6);
  lfd_env* outer = nullptr;
  ASSERT_LFD_OK(lfd_env_create_callbacks(&cb, &w, &outer));
  float obs[6];
  ASSERT_LFD_OK(lfd_env_reset(outer, 1, obs));
  EXPECT_STREQ(lfd_last_error(), "");
  EXPECT_LFD_OK(lfd_env_destroy(outer));
  EXPECT_LFD_OK(lfd_env_destroy(inner));
}

}  // namespace
