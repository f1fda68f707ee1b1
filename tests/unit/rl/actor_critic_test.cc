#include "rl/actor_critic.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "nn/gaussian.h"
#include "policy/policy.h"

namespace lfd::rl {
namespace {

ActorCriticSpec box_spec() {
  ActorCriticSpec s;
  s.obs_dim = 3;
  s.act_space = ActionSpace::box(2, {-1, -1}, {1, 1});
  s.hidden = {8};
  s.log_std_init = -0.5f;
  return s;
}

TEST(ActorCriticTest, GaussianSamplesHaveConsistentLogProbAndValues) {
  Rng rng(1);
  ActorCritic ac(box_spec(), rng);
  EXPECT_FALSE(ac.discrete());
  EXPECT_EQ(ac.log_std().size(), 2);
  nn::Matrix x = nn::Matrix::Random(3, 5);
  nn::Matrix a;
  nn::RowVector lp, v, v2;
  Rng r(2);
  ac.sample(x, r, &a, &lp, &v);
  ASSERT_EQ(a.rows(), 2);
  ASSERT_EQ(a.cols(), 5);
  nn::Matrix out;
  ac.pi().infer_batch(x, out);
  nn::GaussianParams p{out, ac.log_std().replicate(1, 5)};
  const nn::RowVector want = nn::gaussian_log_prob(p, a, false);
  for (int j = 0; j < 5; ++j) EXPECT_FLOAT_EQ(lp[j], want[j]);
  ac.value(x, &v2);
  EXPECT_EQ(v, v2);
}

TEST(ActorCriticTest, CategoricalSamplesAreValidIndices) {
  ActorCriticSpec s;
  s.obs_dim = 2;
  s.act_space = ActionSpace::discrete(3);
  s.hidden = {4};
  Rng rng(3);
  ActorCritic ac(s, rng);
  EXPECT_TRUE(ac.discrete());
  EXPECT_EQ(ac.log_std().size(), 0);
  nn::Matrix x = nn::Matrix::Random(2, 50), a;
  nn::RowVector lp, v;
  ac.sample(x, rng, &a, &lp, &v);
  ASSERT_EQ(a.rows(), 1);
  for (int j = 0; j < 50; ++j) {
    EXPECT_TRUE(a(0, j) == 0 || a(0, j) == 1 || a(0, j) == 2);
    EXPECT_LT(lp[j], 0.0f);
  }
}

TEST(ActorCriticTest, ParamsRoundTripAndStoredNetworksRebuild) {
  Rng rng(4);
  ActorCritic ac(box_spec(), rng);
  nn::Vector p;
  ac.get_params(&p);
  EXPECT_EQ(static_cast<size_t>(p.size()), ac.num_params());
  p.array() += 0.125f;
  ac.set_params(p);
  nn::Vector q;
  ac.get_params(&q);
  EXPECT_EQ(p, q);
  EXPECT_FLOAT_EQ(ac.log_std()[0], -0.375f);
  const std::vector<float> ls(ac.log_std().data(), ac.log_std().data() + 2);
  ActorCritic b(3, box_spec().act_space, ac.pi().to_data("pi"), ac.vf().to_data("vf"), ls);
  nn::Vector r;
  b.get_params(&r);
  EXPECT_EQ(p, r);
  EXPECT_THROW(ActorCritic(4, box_spec().act_space, ac.pi().to_data("pi"), ac.vf().to_data("vf"),
                           ls),
               Error);
  EXPECT_THROW(ac.set_params(nn::Vector::Zero(3)), Error);
}

TEST(ActorCriticTest, SnapshotActsWithTheMeanOnRawObservations) {
  Rng rng(5);
  ActorCritic ac(box_spec(), rng);
  RunningNormalizer norm(3);
  std::vector<float> rows = {1, 2, 3, 4, 6, 8, -1, 0, 2};
  norm.update(rows.data(), 3);
  Policy policy(ac.snapshot("ppo", &norm));
  const float obs[3] = {0.5f, 7.0f, -2.0f};
  float xn[3], out[2], act[2];
  norm.apply(obs, xn);
  std::vector<float> scratch(ac.pi().scratch_size());
  ac.pi().infer(xn, out, scratch.data());
  policy.act(obs, act);
  for (int i = 0; i < 2; ++i) EXPECT_FLOAT_EQ(act[i], std::min(1.0f, std::max(-1.0f, out[i])));

  ActorCriticSpec s;
  s.obs_dim = 2;
  s.act_space = ActionSpace::discrete(4);
  s.hidden = {4};
  ActorCritic cat(s, rng);
  Policy pc(cat.snapshot("ppo", nullptr));
  const float o2[2] = {0.3f, -0.7f};
  float logits[4], a;
  std::vector<float> sc(cat.pi().scratch_size());
  cat.pi().infer(o2, logits, sc.data());
  pc.act(o2, &a);
  int best = 0;
  for (int i = 1; i < 4; ++i)
    if (logits[i] > logits[best]) best = i;
  EXPECT_EQ(a, static_cast<float>(best));
}

TEST(ActorCriticTest, RejectsEmptySpaces) {
  Rng rng(6);
  ActorCriticSpec s = box_spec();
  s.obs_dim = 0;
  EXPECT_THROW(ActorCritic(s, rng), Error);
  s.obs_dim = 2;
  s.act_space = ActionSpace::discrete(1);
  EXPECT_THROW(ActorCritic(s, rng), Error);
}

}  // namespace
}  // namespace lfd::rl
