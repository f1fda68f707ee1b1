// Tests of the shared online-learner keys (sdk/learners/online_settings.h).
#include "learners/online_settings.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "unit/status_of.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

TEST(OnlineSettingsTest, SettingsReadTheSharedKeysAndCheckThreads) {
  Config cfg = {{"num_envs", "2"}, {"num_threads", "3"}, {"hidden", "8"}, {"seed", "7"}};
  ConfigReader r(cfg, "test");
  const OnlineSettings s = read_online_settings(r, false);
  r.finish();
  EXPECT_EQ(s.net.hidden, std::vector<uint32_t>{8});
  EXPECT_FALSE(s.collector.normalize_reward);
  EXPECT_EQ(s.collector.seed, 7u);
  EXPECT_EQ(s.collector.gamma, s.gamma);
  EXPECT_EQ(code_of([&] { check_online_settings(s, "test"); }), LFD_E_CONFIG);
  EXPECT_EQ(s.bc_init.steps, 0u);  // off by default

  Config bc = {{"bc_init_steps", "5"}, {"bc_init_lr", "0.01"}, {"bc_init_batch", "32"}};
  ConfigReader rb(bc, "test");
  const OnlineSettings sb = read_online_settings(rb, false);
  rb.finish();
  EXPECT_EQ(sb.bc_init.steps, 5u);
  EXPECT_FLOAT_EQ(sb.bc_init.lr, 0.01f);
  EXPECT_EQ(sb.bc_init.batch, 32u);
}

}  // namespace
}  // namespace lfd
