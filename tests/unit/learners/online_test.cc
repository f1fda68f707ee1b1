// Tests of the pieces the online learners share (sdk/learners/online.h).
#include "learners/online.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

TEST(OnlineTest, SettingsReadTheSharedKeysAndCheckThreads) {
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

TEST(OnlineTest, ModelRoundTripsAndRefusesOtherHiddenLayers) {
  rl::ActorCriticSpec net;
  net.obs_dim = 3;
  net.act_space = ActionSpace::box(1, {-2}, {2});
  net.hidden = {8, 8};
  Rng rng(1);
  const rl::ActorCritic ac(net, rng);
  EnvShape shape;
  shape.obs_dim = 3;
  shape.state_dim = 2;
  shape.act_space = net.act_space;
  LearnerState st;
  save_model(ac, shape, &st);
  EnvShape back;
  const rl::ActorCritic ac2 = load_model(st, net, "test", &back);
  EXPECT_EQ(back.state_dim, 2u);
  EXPECT_EQ(back.obs_dim, 3u);
  nn::Vector p1, p2;
  ac.get_params(&p1);
  ac2.get_params(&p2);
  EXPECT_EQ(p1, p2);
  rl::ActorCriticSpec other = net;
  other.hidden = {16};
  std::string msg;
  EXPECT_EQ(code_of([&] { load_model(st, other, "test", &back); }, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("'hidden'"), std::string::npos) << msg;
  st.u64s.erase("space");
  EXPECT_EQ(code_of([&] { load_model(st, net, "test", &back); }, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("test checkpoint lacks 'space'"), std::string::npos) << msg;
}

TEST(OnlineTest, DoublesAndRngAreBitExact) {
  LearnerState st;
  save_double(std::numeric_limits<double>::quiet_NaN(), "nan", &st);
  save_double(0.1, "x", &st);
  EXPECT_TRUE(std::isnan(load_double(st, "nan", "t")));
  EXPECT_EQ(load_double(st, "x", "t"), 0.1);
  Rng a(5);
  a.uniform();
  save_rng(a, "rng", &st);
  Rng b(0);
  b.set_state(load_rng(st, "rng", "t"));
  EXPECT_EQ(a.uniform(), b.uniform());
  EXPECT_EQ(code_of([&] { load_rng(st, "x", "t"); }), LFD_E_FORMAT);  // wrong size
}

TEST(OnlineTest, EnvCopiesNeedANameThatMakesAnEnv) {
  auto env = make_env("builtin:pendulum", Config());
  const EnvShape shape = EnvShape::of(env->spec());
  OnlineEnvs envs;
  VecEnv& vec = envs.bind(env.get(), 3, 1, shape, "test");
  EXPECT_EQ(vec.size(), 3u);
  EXPECT_EQ(&envs.bind(env.get(), 3, 1, shape, "test"), &vec);  // same name: kept
  auto other = make_env("builtin:point_reach", Config());
  std::string msg;
  EXPECT_EQ(code_of([&] { check_env_fits(other.get(), true, shape, "test"); }, &msg),
            LFD_E_DIMENSION);
  EXPECT_NO_THROW(check_env_fits(other.get(), false, shape, "test"));
}

TEST(OnlineTest, EpisodeSummaryKeepsTheLastReturnWhenNoneEnded) {
  double last = 5;
  CurveRow row;
  summarize_episodes(rl::RolloutEpisodes(), &last, &row);
  EXPECT_EQ(last, 5);
  EXPECT_TRUE(std::isnan(row.train_return));
  rl::RolloutEpisodes eps;
  eps.returns = {1, 3};
  eps.lengths = {1, 1};
  eps.successes = 1;
  summarize_episodes(eps, &last, &row);
  EXPECT_EQ(last, 2);
  EXPECT_EQ(row.train_return, 2);
  EXPECT_EQ(row.train_success, 0.5);
}

}  // namespace
}  // namespace lfd
