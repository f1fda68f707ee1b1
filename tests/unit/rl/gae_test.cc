#include "rl/gae.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/error.h"

namespace lfd::rl {
namespace {

TEST(GaeTest, MatchesHandComputedExampleWithTerminationAndTruncation) {
  // T = 3 steps x N = 2 envs, step-major. gamma = lambda = 0.5.
  // Env 0 terminates at t = 1; env 1 is truncated at t = 0 with final value 4.
  const std::vector<float> rew = {1, 1, 2, 1, 3, 1};
  const std::vector<float> val = {0.5f, 1, 1, 1, 1.5f, 1};
  const std::vector<uint32_t> flags = {0, LFD_END_TRUNCATED, LFD_END_TERMINATED, 0, 0, 0};
  const std::vector<float> fin = {0, 4, 99, 0, 0, 0};  // 99: never read (terminated)
  const std::vector<float> last = {2, 0};
  GaeInput in{3, 2, rew.data(), val.data(), flags.data(), fin.data(), last.data()};
  std::vector<float> adv(6), ret(6);
  compute_gae(in, 0.5f, 0.5f, adv.data(), ret.data());
  // Env 0: t2: 3 + .5*2 - 1.5 = 2.5; t1 (terminal): 2 - 1 = 1; t0: 1 + .5*1 - .5 + .25*1 = 1.25.
  // Env 1: t2: 1 + 0 - 1 = 0; t1: 1 + .5 - 1 + .25*0 = .5; t0 (truncated): 1 + .5*4 - 1 = 2.
  const std::vector<float> want_adv = {1.25f, 2, 1, 0.5f, 2.5f, 0};
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_FLOAT_EQ(adv[k], want_adv[k]) << "entry " << k;
    EXPECT_FLOAT_EQ(ret[k], want_adv[k] + val[k]) << "entry " << k;
  }
}

TEST(GaeTest, LambdaOneGammaOneGivesMonteCarloReturns) {
  const std::vector<float> rew = {1, 2, 3, 4};
  const std::vector<float> val = {7, -3, 0.5f, 2};
  const std::vector<uint32_t> flags = {0, 0, 0, LFD_END_TERMINATED};
  const std::vector<float> fin(4, 0), last = {100};
  GaeInput in{4, 1, rew.data(), val.data(), flags.data(), fin.data(), last.data()};
  std::vector<float> adv(4), ret(4);
  compute_gae(in, 1.0f, 1.0f, adv.data(), ret.data());
  EXPECT_FLOAT_EQ(ret[0], 10);
  EXPECT_FLOAT_EQ(ret[1], 9);
  EXPECT_FLOAT_EQ(ret[2], 7);
  EXPECT_FLOAT_EQ(ret[3], 4);
}

TEST(GaeTest, LambdaZeroIsOneStepTdError) {
  const std::vector<float> rew = {1, 1};
  const std::vector<float> val = {0.25f, 0.5f};
  const std::vector<uint32_t> flags = {0, 0};
  const std::vector<float> fin(2, 0), last = {2};
  GaeInput in{2, 1, rew.data(), val.data(), flags.data(), fin.data(), last.data()};
  std::vector<float> adv(2), ret(2);
  compute_gae(in, 0.9f, 0.0f, adv.data(), ret.data());
  EXPECT_FLOAT_EQ(adv[0], 1 + 0.9f * 0.5f - 0.25f);
  EXPECT_FLOAT_EQ(adv[1], 1 + 0.9f * 2 - 0.5f);
}

TEST(GaeTest, RejectsBadArguments) {
  std::vector<float> a(1), r(1);
  GaeInput in;
  in.steps = 1;
  in.envs = 1;
  try {
    compute_gae(in, 0.9f, 0.9f, a.data(), r.data());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_INVALID_ARGUMENT);
  }
  const std::vector<float> z(1, 0);
  const std::vector<uint32_t> f(1, 0);
  GaeInput ok{1, 1, z.data(), z.data(), f.data(), z.data(), z.data()};
  EXPECT_THROW(compute_gae(ok, 1.5f, 0.9f, a.data(), r.data()), Error);
  EXPECT_THROW(compute_gae(ok, 0.9f, -0.1f, a.data(), r.data()), Error);
}

}  // namespace
}  // namespace lfd::rl
