#include "rl/ppo_update.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "nn/categorical.h"
#include "nn/gaussian.h"

namespace lfd::rl {
namespace {

ActorCritic make_ac(const ActionSpace& as, uint64_t seed) {
  ActorCriticSpec s;
  s.obs_dim = 2;
  s.act_space = as;
  s.hidden = {16};
  Rng rng(seed);
  return ActorCritic(s, rng);
}

// A one-step buffer of B samples drawn from ac; advantages from adv(action).
template <typename F>
RolloutBuffer make_buffer(const ActorCritic& ac, uint32_t b, F adv, float ret) {
  RolloutBuffer buf;
  buf.steps = 1;
  buf.envs = b;
  Rng rng(42);
  buf.obs = nn::Matrix(2, b);
  for (uint32_t j = 0; j < b; ++j)
    for (int i = 0; i < 2; ++i) buf.obs(i, j) = static_cast<float>(rng.uniform(-1, 1));
  nn::RowVector lp, v;
  ac.sample(buf.obs, rng, &buf.act, &lp, &v);
  buf.log_prob.assign(lp.data(), lp.data() + b);
  buf.value.assign(v.data(), v.data() + b);
  buf.advantage.resize(b);
  buf.ret.assign(b, ret);
  for (uint32_t j = 0; j < b; ++j) buf.advantage[j] = adv(buf.act(0, j));
  return buf;
}

float mean_action(const ActorCritic& ac, const nn::Matrix& x) {
  nn::Matrix out;
  ac.pi().infer_batch(x, out);
  return out.row(0).mean();
}

TEST(PpoTest, GaussianPolicyMovesTowardsPositiveAdvantage) {
  ActorCritic ac = make_ac(ActionSpace::box(1, {-1}, {1}), 1);
  RolloutBuffer buf = make_buffer(ac, 256, [](float a) { return a; }, 3.0f);
  PpoOptions o;
  o.epochs = 4;
  PpoUpdater upd(o, ac.num_params());
  const float before = mean_action(ac, buf.obs);
  nn::RowVector v0;
  ac.value(buf.obs, &v0);
  Rng rng(1);
  const PpoStats s = upd.update(ac, buf, 3e-3f, rng);
  EXPECT_GT(mean_action(ac, buf.obs), before + 0.05f);
  nn::RowVector v1;
  ac.value(buf.obs, &v1);
  EXPECT_LT((v1.array() - 3.0f).abs().mean(), (v0.array() - 3.0f).abs().mean());
  EXPECT_EQ(s.epochs_done, 4u);
  EXPECT_EQ(s.minibatches, 16u);
  EXPECT_FALSE(s.early_stop);
  EXPECT_GT(s.approx_kl, 0.0);
  EXPECT_GE(s.clip_fraction, 0.0);
  EXPECT_EQ(s.kl_ref, 0.0);
}

TEST(PpoTest, CategoricalPolicyPrefersTheRewardedChoice) {
  ActorCritic ac = make_ac(ActionSpace::discrete(3), 2);
  RolloutBuffer buf = make_buffer(ac, 300, [](float a) { return a == 2.0f ? 1.0f : -0.5f; }, 0);
  auto p2 = [&] {
    nn::Matrix out, prob;
    ac.pi().infer_batch(buf.obs, out);
    nn::softmax(out, &prob);
    return prob.row(2).mean();
  };
  const float before = p2();
  PpoOptions o;
  o.ent_coef = 0.01f;
  PpoUpdater upd(o, ac.num_params());
  Rng rng(1);
  const PpoStats s = upd.update(ac, buf, 3e-3f, rng);
  EXPECT_GT(p2(), before + 0.1f);
  EXPECT_GT(s.entropy, 0.0);
}

TEST(PpoTest, TargetKlStopsTheEpochsEarly) {
  ActorCritic ac = make_ac(ActionSpace::box(1, {-1}, {1}), 3);
  RolloutBuffer buf = make_buffer(ac, 256, [](float a) { return a; }, 0);
  PpoOptions o;
  o.target_kl = 1e-5f;
  PpoUpdater upd(o, ac.num_params());
  Rng rng(1);
  const PpoStats s = upd.update(ac, buf, 0.05f, rng);
  EXPECT_TRUE(s.early_stop);
  EXPECT_EQ(s.epochs_done, 1u);
  EXPECT_LT(s.minibatches, 4u);
}

TEST(PpoTest, KlPenaltyPullsThePolicyTowardsTheReference) {
  for (bool discrete : {false, true}) {
    const ActionSpace as = discrete ? ActionSpace::discrete(3) : ActionSpace::box(1, {-1}, {1});
    ActorCritic ac = make_ac(as, 4);
    ActorCritic ref = ac;
    const size_t b = ref.pi().layers().back().b;
    ref.pi().params()[static_cast<Eigen::Index>(b)] += 1.0f;  // shift mean / first logit
    RolloutBuffer buf = make_buffer(ac, 128, [](float) { return 0.0f; }, 0);
    auto kl = [&] {
      nn::Matrix po, qo;
      ref.pi().infer_batch(buf.obs, po);
      ac.pi().infer_batch(buf.obs, qo);
      if (discrete) return nn::categorical_kl(po, qo, nullptr, nullptr);
      nn::GaussianParams p{po, ref.log_std().replicate(1, po.cols())};
      nn::GaussianParams q{qo, ac.log_std().replicate(1, qo.cols())};
      return nn::gaussian_kl(p, q, nullptr, nullptr);
    };
    const float before = kl();
    EXPECT_GT(before, 0.05f);

    ActorCritic free = ac;
    PpoOptions o;
    PpoUpdater u0(o, ac.num_params());
    Rng r0(1);
    EXPECT_EQ(u0.update(free, buf, 1e-2f, r0).kl_ref, 0.0);
    {
      // Zero advantages and no penalty: the policy does not move.
      nn::Matrix a, b2;
      free.pi().infer_batch(buf.obs, a);
      ac.pi().infer_batch(buf.obs, b2);
      EXPECT_EQ(a, b2);
    }

    KlSchedule sched(KlSchedule::Mode::kFixed, 1.0f, 1.0f, 0.01f);
    PpoUpdater upd(o, ac.num_params());
    Rng rng(1);
    const PpoStats s = upd.update(ac, buf, 1e-2f, rng, sched.penalty(&ref, 0.3));
    EXPECT_GT(s.kl_ref, 0.0) << discrete;
    EXPECT_LT(kl(), 0.5f * before) << discrete;
  }
}

TEST(PpoTest, KlScheduleCoefficientsAndEma) {
  KlSchedule fixed(KlSchedule::Mode::kFixed, 0.5f, 0.0f, 0.1f);
  EXPECT_EQ(fixed.coef(0.9), 0.5f);
  KlSchedule lin(KlSchedule::Mode::kLinear, 1.0f, 0.0f, 0.1f);
  EXPECT_FLOAT_EQ(lin.coef(0.0), 1.0f);
  EXPECT_FLOAT_EQ(lin.coef(0.25), 0.75f);
  EXPECT_FLOAT_EQ(lin.coef(2.0), 0.0f);
  ActorCritic ref = make_ac(ActionSpace::box(1), 5);
  EXPECT_EQ(lin.penalty(&ref, 0.5).reference, &ref);

  KlSchedule ema(KlSchedule::Mode::kEma, 0.1f, 0.1f, 0.5f);
  EXPECT_EQ(ema.penalty(&ref, 0).reference, nullptr);
  ActorCritic pol = make_ac(ActionSpace::box(1), 6);
  ema.update_ema(pol);
  nn::Vector e0, p;
  ema.ema().get_params(&e0);
  pol.get_params(&p);
  EXPECT_EQ(e0, p);
  p.array() += 1.0f;
  pol.set_params(p);
  ema.update_ema(pol);
  nn::Vector e1;
  ema.ema().get_params(&e1);
  EXPECT_NEAR((e1 - e0).mean(), 0.5f, 1e-5f);
  EXPECT_EQ(ema.penalty(&ref, 0).reference, &ema.ema());

  EXPECT_EQ(KlSchedule::parse_mode("linear"), KlSchedule::Mode::kLinear);
  EXPECT_THROW(KlSchedule::parse_mode("cosine"), Error);
  EXPECT_THROW(KlSchedule(KlSchedule::Mode::kFixed, -1.0f, 0, 0.1f), Error);
  EXPECT_THROW(KlSchedule(KlSchedule::Mode::kEma, 1.0f, 0, 0.0f), Error);
}

TEST(PpoTest, LossGradientMatchesFiniteDifferences) {
  for (bool discrete : {false, true}) {
    const ActionSpace as = discrete ? ActionSpace::discrete(3) : ActionSpace::box(2);
    ActorCriticSpec spec;
    spec.obs_dim = 2;
    spec.act_space = as;
    spec.hidden = {6};
    spec.log_std_init = -0.3f;
    Rng init(8);
    ActorCritic ac(spec, init);
    {
      // Move away from the initialization so no term is degenerate.
      nn::Vector p;
      ac.get_params(&p);
      Rng r(9);
      for (Eigen::Index i = 0; i < p.size(); ++i) p[i] += static_cast<float>(0.3 * r.normal());
      ac.set_params(p);
    }
    ActorCritic ref = ac;
    {
      nn::Vector p;
      ref.get_params(&p);
      Rng r(10);
      for (Eigen::Index i = 0; i < p.size(); ++i) p[i] += static_cast<float>(0.2 * r.normal());
      ref.set_params(p);
    }
    RolloutBuffer buf = make_buffer(ac, 64, [](float a) { return a - 0.5f; }, 0.0f);
    Rng r(11);
    for (size_t j = 0; j < buf.size(); ++j) {
      buf.log_prob[j] += static_cast<float>(r.uniform(-0.4, 0.4));  // some ratios clipped
      buf.value[j] += static_cast<float>(r.uniform(-0.3, 0.3));     // some values clipped
      buf.ret[j] = static_cast<float>(r.normal());
    }
    PpoOptions o;
    o.ent_coef = 0.05f;
    o.clip_vf = 0.2f;
    PpoUpdater upd(o, ac.num_params());
    std::vector<uint32_t> idx(64);
    for (uint32_t j = 0; j < 64; ++j) idx[j] = j;
    KlPenalty kl{&ref, 0.7f};
    nn::Vector p0, g;
    ac.get_params(&p0);
    PpoStats st;
    upd.loss(ac, buf, idx.data(), idx.size(), kl, &g, &st);
    EXPECT_GT(st.clip_fraction, 0.0) << discrete;
    nn::Vector d(p0.size());
    for (Eigen::Index i = 0; i < d.size(); ++i) d[i] = static_cast<float>(r.normal());
    // Small: the clipped terms have kinks, and a larger step crosses some.
    const float h = 1e-4f;
    ac.set_params(p0 + h * d);
    const double lp = upd.loss(ac, buf, idx.data(), idx.size(), kl, nullptr, nullptr);
    ac.set_params(p0 - h * d);
    const double lm = upd.loss(ac, buf, idx.data(), idx.size(), kl, nullptr, nullptr);
    const double fd = (lp - lm) / (2.0 * h);
    const double an = static_cast<double>(g.dot(d));
    EXPECT_NEAR(fd, an, 2e-2 * std::fabs(an) + 2e-3) << (discrete ? "categorical" : "gaussian");
  }
}

// The KL(pi_ref || pi) term alone (IRPO's penalty): the difference of the
// losses with and without it against finite differences of the same.
TEST(PpoTest, KlPenaltyGradientAloneMatchesFiniteDifferences) {
  for (bool discrete : {false, true}) {
    const ActionSpace as = discrete ? ActionSpace::discrete(3) : ActionSpace::box(2);
    ActorCritic ac = make_ac(as, 21), ref = make_ac(as, 22);
    // Away from the near-uniform initial outputs, so the KL is not tiny.
    Rng shake(20);
    for (ActorCritic* x : {&ac, &ref}) {
      nn::Vector p;
      x->get_params(&p);
      for (Eigen::Index i = 0; i < p.size(); ++i) p[i] += static_cast<float>(0.5 * shake.normal());
      x->set_params(p);
    }
    RolloutBuffer buf = make_buffer(ac, 32, [](float) { return 0.0f; }, 0.0f);
    PpoUpdater upd(PpoOptions(), ac.num_params());
    std::vector<uint32_t> idx(32);
    for (uint32_t j = 0; j < 32; ++j) idx[j] = j;
    const KlPenalty on{&ref, 1.3f}, off{nullptr, 0.0f};
    auto kl_part = [&](nn::Vector* g) {
      nn::Vector g_on, g_off;
      PpoStats st;
      const double l_on = upd.loss(ac, buf, idx.data(), idx.size(), on, g ? &g_on : nullptr, &st);
      const double l_off = upd.loss(ac, buf, idx.data(), idx.size(), off, g ? &g_off : nullptr,
                                    nullptr);
      if (g) *g = g_on - g_off;
      EXPECT_NEAR(l_on - l_off, 1.3 * st.kl_ref, 1e-5);
      return l_on - l_off;
    };
    nn::Vector p0, g;
    ac.get_params(&p0);
    EXPECT_GT(kl_part(&g), 1e-3) << discrete;
    Rng r(23);
    nn::Vector d(p0.size());
    for (Eigen::Index i = 0; i < d.size(); ++i) d[i] = static_cast<float>(r.normal());
    const float h = 1e-3f;
    ac.set_params(p0 + h * d);
    const double lp = kl_part(nullptr);
    ac.set_params(p0 - h * d);
    const double lm = kl_part(nullptr);
    const double fd = (lp - lm) / (2.0 * h), an = static_cast<double>(g.dot(d));
    EXPECT_NEAR(fd, an, 1e-2 * std::fabs(an) + 1e-3) << (discrete ? "categorical" : "gaussian");
  }
}

// IRPO's value warm-up: the actor (network and log-std) stays bit for bit
// as it was, the value network learns the returns.
TEST(PpoTest, FrozenActorUpdatesOnlyTheCritic) {
  ActorCritic ac = make_ac(ActionSpace::box(1), 31);
  RolloutBuffer buf = make_buffer(ac, 128, [](float a) { return a; }, 2.0f);
  PpoOptions o;
  o.actor_frozen = true;
  o.epochs = 4;
  o.minibatch = 32;
  PpoUpdater upd(o, ac.num_params());
  const nn::Vector pi0 = ac.pi().params(), ls0 = ac.log_std();
  const nn::Vector vf0 = ac.vf().params();
  nn::RowVector v0, v1;
  ac.value(buf.obs, &v0);
  Rng rng(5);
  for (int i = 0; i < 5; ++i) {
    const PpoStats s = upd.update(ac, buf, 1e-2f, rng);
    EXPECT_EQ(s.policy_loss, 0.0);
  }
  EXPECT_EQ(ac.pi().params(), pi0);
  EXPECT_EQ(ac.log_std(), ls0);
  EXPECT_NE(ac.vf().params(), vf0);
  ac.value(buf.obs, &v1);
  EXPECT_LT((v1.array() - 2.0f).abs().mean(), 0.5f * (v0.array() - 2.0f).abs().mean());
  // The same updater unfrozen moves the actor.
  o.actor_frozen = false;
  PpoUpdater live(o, ac.num_params());
  live.update(ac, buf, 1e-2f, rng);
  EXPECT_NE(ac.pi().params(), pi0);
}

TEST(PpoTest, RejectsBadOptionsAndEmptyBuffers) {
  PpoOptions o;
  o.epochs = 0;
  EXPECT_THROW(PpoUpdater(o, 10), Error);
  o = PpoOptions();
  o.clip = 0.0f;
  EXPECT_THROW(PpoUpdater(o, 10), Error);
  ActorCritic ac = make_ac(ActionSpace::box(1), 7);
  PpoUpdater upd(PpoOptions(), ac.num_params());
  Rng rng(1);
  try {
    upd.update(ac, RolloutBuffer(), 1e-3f, rng);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_STATE);
  }
}

}  // namespace
}  // namespace lfd::rl
