#include "learners/learner_registry.h"
#include "learners/vins/vins.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "core/config.h"
#include "core/error.h"
#include "data/policy_io.h"
#include "data/transitions.h"
#include "env/env.h"
#include "nn/losses.h"
#include "policy/policy.h"
#include "unit/status_of.h"
#include "unit/learners/corridor_demos.h"

namespace lfd {
namespace {

using lfd::testing::code_of;
using lfd::testing::corridor_demos;
using lfd::testing::kGoalX;
using lfd::testing::kGoalY;

// Small networks so that the whole binary stays fast (the defaults are the
// paper's sizes).
Config small_config(Config extra = {}) {
  Config c = {{"bc_hidden", "64,64"},
              {"bc_steps", "1500"},
              {"bc_batch_size", "64"},
              {"bc_validation_fraction", "0"},
              {"value_hidden", "64"},
              {"model_hidden", "64,64"},
              {"steps", "2000"},
              {"batch_size", "64"},
              {"tau", "0.02"},
              {"lr", "1e-3"},
              {"k", "32"},
              {"alpha", "1"}};
  for (const auto& kv : extra) c[kv.first] = kv.second;
  return c;
}

// Runs one episode of `p` from state s; true on success.
bool succeeds_from(const Policy& p, Env& env, const double* s) {
  std::vector<float> obs(env.spec().obs_dim), act(2);
  env.reset(0, obs.data());
  env.set_state(s, obs.data());
  for (;;) {
    p.act(obs.data(), act.data());
    const StepResult r = env.step(act.data(), obs.data());
    if (r.end_flags) return (r.end_flags & LFD_END_SUCCESS) != 0;
  }
}

// The snapshot's BC policy alone (the "pi" network with its normalizer).
PolicySnapshot bc_only(PolicySnapshot s) {
  s.act_kind = LFD_ACT_MEAN;
  s.procedure.clear();
  s.procedure_params.clear();
  return s;
}

TEST(VinsTest, TdAndNegativeSamplingTargetsOnAHandMadeExample) {
  // V_bar(x) = x0 + 2 x1 + 0.5 (no hidden layer).
  nn::MlpSpec spec;
  spec.input_dim = 2;
  spec.output_dim = 1;
  Rng rng(1);
  nn::Mlp v(spec, rng);
  ASSERT_EQ(v.num_params(), 3u);
  v.params() << 1.0f, 2.0f, 0.5f;  // W (1x2), b
  nn::Matrix s(2, 2), st(2, 2);
  s << 1, 0, 1, 0;    // columns (1, 1) and (0, 0)
  st << 4, 0, 5, -2;  // columns (4, 5) and (0, -2)
  nn::Vector y;
  vins_ns_targets(v, s, st, 2.0f, &y);
  // V_bar(1, 1) - 2 ||(3, 4)|| = 3.5 - 10; V_bar(0, 0) - 2 ||(0, -2)|| = 0.5 - 4.
  EXPECT_FLOAT_EQ(y[0], -6.5f);
  EXPECT_FLOAT_EQ(y[1], -3.5f);
  // TD: r + V_bar(s'), and r alone where the episode terminated.
  const float rew[2] = {-1.0f, -1.0f};
  const uint8_t term[2] = {0, 1};
  vins_td_targets(v, s, rew, term, &y);
  EXPECT_FLOAT_EQ(y[0], 2.5f);
  EXPECT_FLOAT_EQ(y[1], -1.0f);
}

TEST(VinsTest, ModelLossIsTheUnsquaredL2Norm) {
  nn::Matrix p(2, 2), t = nn::Matrix::Zero(2, 2);
  p << 3, 0.5, 4, 0;
  // Distances 5 and 0.5: mean 2.75; the MSE would be (12.5 + 0.125) / 2.
  EXPECT_FLOAT_EQ(nn::l2_norm_loss(p, t, nullptr, nullptr), 2.75f);
  EXPECT_NE(nn::l2_norm_loss(p, t, nullptr, nullptr), nn::mse_loss(p, t, nullptr, nullptr));
  nn::Matrix g;
  nn::l2_norm_loss(p, t, nullptr, &g);
  // d/dp ||p|| / 2 = p / (2 ||p||), checked against central differences.
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const float h = 1e-3f, x = p(i);
    p(i) = x + h;
    const double up = nn::l2_norm_loss(p, t, nullptr, nullptr);
    p(i) = x - h;
    const double down = nn::l2_norm_loss(p, t, nullptr, nullptr);
    p(i) = x;
    EXPECT_NEAR(g(i), (up - down) / (2 * h), 1e-3);
  }
  EXPECT_FLOAT_EQ(g(0, 0), 3.0f / 5.0f / 2.0f);
}

// Mean V over every demonstrated state, and over the same states moved 0.6
// across the corridor (never demonstrated).
void value_on_and_off(const VinsLearner& l, const Dataset& ds, double* on_mean, double* off_mean) {
  nn::Matrix on(6, 0);
  for (const auto& ep : ds.episodes()) {
    const Eigen::Index n = static_cast<Eigen::Index>(ep.obs.size() / 6);
    on.conservativeResize(6, on.cols() + n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (int j = 0; j < 6; ++j) on(j, on.cols() - n + i) = ep.obs[i * 6 + j];
  }
  nn::Matrix off = on;
  for (Eigen::Index i = 0; i < off.cols(); ++i) off(1, i) += i % 2 ? 0.6f : -0.6f;
  *on_mean = l.value_of(on).mean();
  *off_mean = l.value_of(off).mean();
}

// Few demonstrations (6) of a corridor towards a fixed goal; BC imitates them
// but has never seen a moving start. Perturbed starts: a random push (speed
// 0.5..1 in a random direction) at a corridor start, and starts just above the
// corridor. Two seeds, as BC's failures depend on its initialization.
TEST(VinsTest, ValueIsConservativeOffTheDemosAndVinsRecoversWhereBcDoesNot) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset ds = corridor_demos(*env, 6, 11);
  int vins_ok = 0, bc_ok = 0, episodes = 0;
  for (const char* seeds : {"seed=0;bc_seed=0", "seed=1;bc_seed=3"}) {
    Config extra = {{"steps", "6000"}, {"alpha", "0.3"}};
    parse_config_text(seeds, extra);
    VinsLearner l(small_config(extra));
    l.add_demonstrations(ds);
    l.train(0, nullptr, nullptr);
    ASSERT_TRUE(l.finished());
    double v_on, v_off;
    value_on_and_off(l, ds, &v_on, &v_off);
    std::printf("%s: mean V on demo states %.2f, off (y +-0.6) %.2f\n", seeds, v_on, v_off);
    EXPECT_LT(v_off, v_on - 5.0);

    const PolicySnapshot snap = l.export_policy();
    const Policy vins(snap), bc(bc_only(snap));
    Rng r(77);
    int v = 0, b = 0, n = 0;
    for (int e = 0; e < 30; ++e, ++n) {
      const double ang = r.uniform(0, 6.283185307), sp = r.uniform(0.5, 1.0);
      const double s[7] = {r.uniform(-0.9, -0.6),
                           r.uniform(-0.3, 0.3),
                           sp * std::cos(ang),
                           sp * std::sin(ang),
                           kGoalX,
                           kGoalY,
                           0};
      v += succeeds_from(vins, *env, s);
      b += succeeds_from(bc, *env, s);
    }
    for (int e = 0; e < 8; ++e, ++n) {
      const double s[7] = {-0.8 + 0.05 * (e % 4), 0.42 + 0.04 * (e / 4), 0, 0, kGoalX, kGoalY, 0};
      v += succeeds_from(vins, *env, s);
      b += succeeds_from(bc, *env, s);
    }
    std::printf("%s: perturbed starts solved: vins %d/%d, bc %d/%d\n", seeds, v, n, b, n);
    vins_ok += v;
    bc_ok += b;
    episodes += n;
  }
  EXPECT_GE(vins_ok, bc_ok + 10);
  EXPECT_GE(vins_ok, episodes * 3 / 4);
}

TEST(VinsTest, ExportedSnapshotActsAsTheLearnerAndReproducibly) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset ds = corridor_demos(*env, 4, 5);
  VinsLearner l(
      small_config({{"bc_steps", "100"}, {"steps", "100"}, {"k", "16"}, {"alpha", "0.3"}}));
  l.add_demonstrations(ds);
  l.train(0, nullptr, nullptr);
  const PolicySnapshot snap = l.export_policy();
  EXPECT_EQ(snap.act_kind, static_cast<uint32_t>(LFD_ACT_PROCEDURE));
  EXPECT_EQ(snap.procedure, "vins_shoot");
  ASSERT_NE(snap.find_network("value"), nullptr);
  ASSERT_NE(snap.find_network("model"), nullptr);
  const Policy mem(snap), again(snap), bc(bc_only(snap));
  const std::vector<uint8_t> bytes = serialize_policy(snap);
  const Policy loaded(parse_policy(bytes.data(), bytes.size()));
  const Policy other_seed([&] {
    PolicySnapshot s = snap;
    s.procedure_params["seed"] = 12345;
    return s;
  }());
  Rng rng(9);
  int differs_from_bc = 0, differs_by_seed = 0;
  for (int i = 0; i < 20; ++i) {
    float obs[6];
    for (float& x : obs) x = static_cast<float>(rng.uniform(-1, 1));
    float a[2], b[2], c[2], d[2], base[2], direct[2], o[2], la[2];
    mem.act(obs, a);
    mem.act(obs, b);
    again.act(obs, c);
    loaded.act(obs, d);
    bc.act(obs, base);
    // The in-memory learner's acting networks and parameters, and its act().
    vins_shoot(l.shoot_params(), l.acting_value(), l.acting_model(), snap.act_space, obs, 6, base,
               direct);
    l.act(obs, la, false);
    other_seed.act(obs, o);
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ(a[j], b[j]);
      EXPECT_EQ(a[j], c[j]);
      EXPECT_EQ(a[j], d[j]);
      EXPECT_EQ(a[j], direct[j]);
      EXPECT_EQ(a[j], la[j]);
      EXPECT_LE(std::fabs(a[j] - base[j]), 0.3f + 1e-6f);  // alpha = 0.3 box around BC
    }
    differs_from_bc += a[0] != base[0];
    differs_by_seed += a[0] != o[0];
  }
  EXPECT_GT(differs_from_bc, 10);
  EXPECT_GT(differs_by_seed, 10);
  // Option zero: candidates around 0, not around the BC action.
  PolicySnapshot zero = snap;
  zero.procedure_params["option"] = 1;
  const Policy pz(zero);
  float obs[6] = {0.1f, 0.2f, 0, 0, 0.5f, 0}, a[2];
  pz.act(obs, a);
  EXPECT_LE(std::fabs(a[0]), 0.3f + 1e-6f);
  EXPECT_LE(std::fabs(a[1]), 0.3f + 1e-6f);
}

TEST(VinsTest, CheckpointResumeIsBitIdentical) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset ds = corridor_demos(*env, 4, 6);
  const Config cfg = small_config({{"bc_steps", "120"}, {"steps", "150"}});
  VinsLearner full(cfg);
  full.add_demonstrations(ds);
  full.train(0, nullptr, nullptr);
  const std::vector<uint8_t> want = serialize_policy(full.export_policy());
  // Interrupted during BC (step 50) and during VINS (BC done + 70).
  for (uint64_t first : {50u, 190u}) {
    VinsLearner part(cfg);
    part.add_demonstrations(ds);
    part.train(first, nullptr, nullptr);
    ASSERT_EQ(part.steps_done(), first);
    const LearnerState st = part.save_state();
    std::unique_ptr<Learner> resumed = restore_learner(st);
    EXPECT_EQ(resumed->steps_done(), first);
    resumed->train(0, nullptr, nullptr);
    EXPECT_TRUE(resumed->finished());
    EXPECT_EQ(serialize_policy(resumed->export_policy()), want) << "resumed at " << first;
  }
}

TEST(VinsTest, BadConfigIsRefused) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset ds = corridor_demos(*env, 2, 3);
  auto adding = [&](Config c) {
    return code_of([&] {
      VinsLearner l(small_config(c));
      l.add_demonstrations(ds);
    });
  };
  EXPECT_EQ(adding({}), LFD_OK);
  EXPECT_EQ(adding({{"value_fields", "position,goal"}, {"model_fields", "position"}}),
            LFD_E_CONFIG);
  EXPECT_EQ(adding({{"value_fields", "position"}, {"perturb_fields", "velocity"}}), LFD_E_CONFIG);
  EXPECT_EQ(adding({{"model_fields", "position,gripper"}}), LFD_E_CONFIG);
  EXPECT_EQ(adding({{"value_fields", "position"}, {"model_fields", "position,velocity"}}), LFD_OK);
  EXPECT_EQ(adding({{"no_such_key", "1"}}), LFD_E_CONFIG);
  EXPECT_EQ(adding({{"bc_no_such_key", "1"}}), LFD_E_CONFIG);
  EXPECT_EQ(adding({{"option", "sometimes"}}), LFD_E_CONFIG);
  try {
    VinsLearner l(small_config({{"value_fields", "goal"}, {"model_fields", "position"}}));
    l.add_demonstrations(ds);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("goal"), std::string::npos) << e.what();
  }
}

// VINS+RL's entry points: transitions appended to the buffer are trained on
// (here: a copy of the demos with their reward changed moves the value), a
// wrong shape is refused, and act() with an Rng draws around 0 or BC.
TEST(VinsTest, AppendedTransitionsAreTrainedOnAndActTakesAnRng) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset ds = corridor_demos(*env, 3, 5);
  VinsLearner l(small_config({{"bc_steps", "50"}, {"steps", "50"}, {"alpha", "0.2"}}));
  l.add_demonstrations(ds);
  EXPECT_EQ(code_of([&] { l.append_transitions(Transitions()); }), LFD_E_STATE);
  l.train(0, nullptr, nullptr);
  const size_t n0 = l.buffer_size();
  Transitions t = Transitions::from({ds});
  EXPECT_EQ(n0, t.size());
  Transitions bad = t;
  bad.obs_dim += 1;
  EXPECT_EQ(code_of([&] { l.append_transitions(bad); }), LFD_E_DIMENSION);
  EXPECT_EQ(l.buffer_size(), n0);
  // Only the appended copies remain relevant after many updates if the
  // demos' own transitions are few; compare against training on demos only.
  VinsLearner same(small_config({{"bc_steps", "50"}, {"steps", "50"}, {"alpha", "0.2"}}));
  same.add_demonstrations(ds);
  same.train(0, nullptr, nullptr);
  for (int c = 0; c < 4; ++c) {
    Transitions far = t;
    far.rew.setConstant(-10.0f);  // ten times the cost per step
    l.append_transitions(far);
  }
  EXPECT_EQ(l.buffer_size(), 5 * n0);
  l.train_value_model(300, false);
  same.train_value_model(300, false);
  Eigen::MatrixXf states = t.obs.leftCols(20);
  EXPECT_LT(l.value_of(states).mean(), same.value_of(states).mean() - 5.0)
      << "appended transitions with a larger cost should lower the value";
  // act(): candidates around 0 stay in the alpha box; an Rng makes draws differ.
  float obs[6] = {0.1f, 0.2f, 0, 0, 0.5f, 0}, a1[2], a2[2];
  Rng rng(3);
  int differ = 0;
  for (int i = 0; i < 10; ++i) {
    l.act(obs, a1, true, &rng);
    l.act(obs, a2, true, &rng);
    EXPECT_LE(std::fabs(a1[0]), 0.2f + 1e-6f);
    EXPECT_LE(std::fabs(a1[1]), 0.2f + 1e-6f);
    differ += a1[0] != a2[0];
  }
  EXPECT_GT(differ, 5);
}

// normalize=false: the acting networks are the trained ones.
TEST(VinsTest, WithoutNormalizationTheExportedNetworksAreTheTrainedOnes) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset ds = corridor_demos(*env, 2, 3);
  VinsLearner l(small_config({{"bc_steps", "20"}, {"steps", "20"}, {"normalize", "false"}}));
  l.add_demonstrations(ds);
  l.train(0, nullptr, nullptr);
  EXPECT_EQ(l.acting_value().params(), l.value().params());
  EXPECT_EQ(l.acting_model().params(), l.model().params());
}

}  // namespace
}  // namespace lfd
