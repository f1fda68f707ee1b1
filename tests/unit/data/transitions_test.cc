#include "data/transitions.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

namespace lfd {
namespace {

Transitions block(uint32_t od, uint32_t ad, int n, float v, std::vector<uint32_t> episodes) {
  Transitions t;
  t.obs_dim = od;
  t.act_dim = ad;
  t.obs = Eigen::MatrixXf::Constant(od, n, v);
  t.next_obs = Eigen::MatrixXf::Constant(od, n, v + 1);
  t.act = Eigen::MatrixXf::Constant(ad, n, -v);
  t.rew = Eigen::VectorXf::Constant(n, -1.0f);
  t.terminal.assign(n, 0);
  t.episode = std::move(episodes);
  return t;
}

TEST(TransitionsTest, AppendTakesDimensionsContinuesEpisodesAndRefusesMismatches) {
  Transitions all;
  all.append(block(3, 2, 2, 1.0f, {0, 1}));
  EXPECT_EQ(all.obs_dim, 3u);
  EXPECT_EQ(all.size(), 2u);
  all.append(block(3, 2, 3, 5.0f, {0, 0, 1}));
  ASSERT_EQ(all.size(), 5u);
  EXPECT_EQ(all.episode, (std::vector<uint32_t>{0, 1, 2, 2, 3}));
  EXPECT_EQ(all.level, (std::vector<int32_t>{0, 0, 0, 0, 0}));
  EXPECT_EQ(all.obs(2, 4), 5.0f);
  EXPECT_EQ(all.next_obs(0, 1), 2.0f);
  EXPECT_EQ(all.act(1, 3), -5.0f);
  EXPECT_EQ(all.num_episodes(), 4u);

  EXPECT_EQ(lfd::testing::code_of([&] { all.append(block(4, 2, 1, 0.0f, {0})); }),
            LFD_E_DIMENSION);
  Transitions bad = block(3, 2, 2, 0.0f, {0, 0});
  bad.terminal.resize(1);
  EXPECT_EQ(lfd::testing::code_of([&] { all.append(bad); }), LFD_E_DIMENSION);
  EXPECT_EQ(all.size(), 5u);
}

}  // namespace
}  // namespace lfd
