#include "learners/learner_registry.h"
#include "learners/vins_rl/vins_rl.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "data/checkpoint_io.h"
#include "env/env.h"
#include "policy/policy.h"
#include "unit/status_of.h"
#include "unit/learners/corridor_demos.h"

namespace lfd {
namespace {

using lfd::testing::code_of;
using lfd::testing::corridor_demos;
using lfd::testing::kGoalX;
using lfd::testing::kGoalY;

std::string message_of(const std::function<void()>& f) {
  std::string msg;
  code_of(f, &msg);
  return msg;
}

// point_reach with the goal fixed at (kGoalX, kGoalY) and the start uniform
// over the square (at least 0.35 from the goal), at rest: the demonstrations
// below cover only a corridor of these starts.
class FixedGoalReach : public Env {
 public:
  explicit FixedGoalReach(const std::string& spec) : FixedGoalReach(make_env(spec, Config())) {}

 protected:
  void do_reset(uint64_t seed, float* obs) override {
    inner_->reset(seed, obs);
    Rng r(seed);
    double x = 0, y = 0;
    do {
      x = r.uniform(-0.95, 0.95);
      y = r.uniform(-0.95, 0.95);
    } while (std::hypot(x - kGoalX, y - kGoalY) < 0.35);
    const double s[7] = {x, y, 0, 0, kGoalX, kGoalY, 0};
    inner_->set_state(s, obs);
  }
  StepResult do_step(const float* act, float* obs) override { return inner_->step(act, obs); }
  void do_expert_act(const float* obs, float* act) override { inner_->expert_act(obs, act); }
  void do_get_state(double* s) override { inner_->get_state(s); }
  void do_set_state(const double* s, float* obs) override {
    inner_->set_state(s, obs);
    restore_steps_in_episode(inner_->steps_in_episode());
  }

 private:
  explicit FixedGoalReach(std::unique_ptr<Env> inner)
      : Env([&] {
          EnvSpec s = inner->spec();
          s.name = "test:fixed_goal_reach";
          return s;
        }()),
        inner_(std::move(inner)) {}
  std::unique_ptr<Env> inner_;
};

// Small networks and stages so that the binary stays fast.
Config tiny_config(Config extra = {}) {
  Config c = {{"vins_bc_hidden", "16"},
              {"vins_bc_steps", "50"},
              {"vins_bc_batch_size", "32"},
              {"vins_bc_validation_fraction", "0"},
              {"vins_value_hidden", "16"},
              {"vins_model_hidden", "16,16"},
              {"vins_steps", "50"},
              {"vins_batch_size", "32"},
              {"vins_k", "8"},
              {"steps", "300"},
              {"stage_steps", "100"},
              {"inner_updates", "20"},
              {"seed", "3"}};
  for (const auto& kv : extra) c[kv.first] = kv.second;
  return c;
}

// Trains until `stages` stages are done (the offline phase first).
void train_stages(VinsRlLearner& l, uint64_t stages) {
  ProgressReporter progress(nullptr, nullptr, "test", 0);
  while (l.stages() < stages && !l.finished()) l.iterate(0, progress);
}

TEST(VinsRlTest, BufferGrowsByStageStepsAndHoldsTheDemos) {
  FixedGoalReach env("builtin:point_reach");
  const Dataset ds = corridor_demos(env, 3, 1);
  VinsRlLearner l(tiny_config());
  l.add_demonstrations(ds);
  l.set_env(&env);
  EXPECT_TRUE(l.online());
  train_stages(l, 0);
  ProgressReporter progress(nullptr, nullptr, "test", 0);
  size_t demo_steps = ds.total_steps();
  while (!l.vins().finished()) l.iterate(0, progress);
  EXPECT_EQ(l.env_steps(), 0u);
  EXPECT_EQ(l.steps_done(), l.vins().steps_done());
  for (uint64_t s = 1; s <= 3; ++s) {
    const TrainReport r = l.iterate(0, progress);
    EXPECT_EQ(l.stages(), s);
    EXPECT_EQ(l.env_steps(), 100 * s);
    EXPECT_EQ(l.collected().size(), 100 * s);
    EXPECT_EQ(l.vins().buffer_size(), demo_steps + 100 * s);
    EXPECT_EQ(r.steps, l.steps_done());
    EXPECT_TRUE(std::isfinite(r.loss));
    EXPECT_EQ(r.loss, l.last_td_loss());
    EXPECT_EQ(r.validation_loss, l.last_model_loss());
  }
  EXPECT_TRUE(l.finished());
  EXPECT_EQ(l.steps_done(), 50u + 50u + 300u);
  EXPECT_EQ(l.default_budget(), l.steps_done());
  // terminal = reached the goal (reward 0 on the sparse task), never a cut.
  const Transitions& c = l.collected();
  for (size_t i = 0; i < c.size(); ++i)
    EXPECT_EQ(c.terminal[i] != 0, c.rew[i] == 0.0f) << i;
  const PolicySnapshot snap = l.export_policy();
  EXPECT_EQ(snap.algorithm, "vins_rl");
  EXPECT_EQ(snap.procedure, "vins_shoot");
  EXPECT_EQ(snap.procedure_params.at("option"), 1.0);
  EXPECT_EQ(snap.metadata.at("env_steps"), "300");
  EXPECT_NE(snap.metadata.at("config").find("stage_steps"), std::string::npos);
  // option=bc acts around the BC action.
  VinsRlLearner b(tiny_config({{"option", "bc"}, {"steps", "100"}}));
  b.add_demonstrations(ds);
  b.set_env(&env);
  b.train(0, nullptr, nullptr);
  EXPECT_EQ(b.export_policy().procedure_params.at("option"), 0.0);
}

TEST(VinsRlTest, ResumeAtAStageBoundaryIsBitExact) {
  FixedGoalReach env("builtin:point_reach");
  const Dataset ds = corridor_demos(env, 3, 2);
  VinsRlLearner a(tiny_config());
  a.add_demonstrations(ds);
  a.set_env(&env);
  a.train(0, nullptr, nullptr);
  ASSERT_TRUE(a.finished());

  VinsRlLearner b(tiny_config());
  b.add_demonstrations(ds);
  b.set_env(&env);
  train_stages(b, 1);
  ASSERT_EQ(b.stages(), 1u);
  const std::vector<uint8_t> bytes = serialize_checkpoint(b.save_state());
  const LearnerState st = parse_checkpoint(bytes.data(), bytes.size());
  std::unique_ptr<Learner> restored = restore_learner(st);
  VinsRlLearner& c = dynamic_cast<VinsRlLearner&>(*restored);
  FixedGoalReach env2("builtin:point_reach");
  c.set_env(&env2);
  EXPECT_EQ(c.stages(), 1u);
  EXPECT_EQ(c.vins().buffer_size(), b.vins().buffer_size());
  c.train(0, nullptr, nullptr);
  ASSERT_TRUE(c.finished());

  EXPECT_EQ(c.steps_done(), a.steps_done());
  EXPECT_EQ(c.collected().obs, a.collected().obs);
  EXPECT_EQ(c.collected().act, a.collected().act);
  EXPECT_EQ(c.collected().rew, a.collected().rew);
  EXPECT_EQ(c.collected().episode, a.collected().episode);
  const PolicySnapshot pa = a.export_policy(), pc = c.export_policy();
  for (const char* name : {"value", "model", "pi"}) {
    ASSERT_NE(pa.find_network(name), nullptr) << name;
    const auto& la = pa.find_network(name)->layers;
    const auto& lc = pc.find_network(name)->layers;
    ASSERT_EQ(la.size(), lc.size());
    for (size_t i = 0; i < la.size(); ++i) {
      EXPECT_EQ(la[i].weight, lc[i].weight) << name << " layer " << i;
      EXPECT_EQ(la[i].bias, lc[i].bias) << name << " layer " << i;
    }
  }
  // And the whole state, but for nothing.
  EXPECT_EQ(serialize_checkpoint(a.save_state()), serialize_checkpoint(c.save_state()));
}

TEST(VinsRlTest, NeedsAnEnvAndValidKeys) {
  FixedGoalReach env("builtin:point_reach");
  const Dataset ds = corridor_demos(env, 2, 3);
  VinsRlLearner l(tiny_config());
  l.add_demonstrations(ds);
  ProgressReporter progress(nullptr, nullptr, "test", 0);
  EXPECT_EQ(code_of([&] { l.iterate(0, progress); }), LFD_E_STATE);
  EXPECT_NE(message_of([&] { l.iterate(0, progress); }).find("set_env"), std::string::npos);
  EXPECT_EQ(code_of([&] { l.train(0, nullptr, nullptr); }), LFD_E_STATE);
  VinsRlLearner none(tiny_config());
  none.set_env(&env);
  EXPECT_EQ(code_of([&] { none.iterate(0, progress); }), LFD_E_STATE);
  EXPECT_EQ(code_of([&] { none.export_policy(); }), LFD_E_STATE);

  for (const Config& bad : std::vector<Config>{{{"bogus", "1"}},
                                              {{"vins_bogus", "1"}},
                                              {{"option", "sometimes"}},
                                              {{"vins_option", "bc"}},
                                              {{"stage_steps", "0"}},
                                              {{"steps", "-1"}},
                                              {{"vins_mu", "-1"}}})
    EXPECT_EQ(code_of([&] { VinsRlLearner x(bad); }), LFD_E_CONFIG) << bad.begin()->first;
  // An env of other dimensions.
  auto pend = make_env("builtin:pendulum", Config());
  EXPECT_EQ(code_of([&] { l.set_env(pend.get()); }), LFD_E_DIMENSION);
}

TEST(VinsRlTest, IsRegisteredAndRestoresFromItsCheckpoint) {
  FixedGoalReach env("builtin:point_reach");
  const Dataset ds = corridor_demos(env, 2, 5);
  std::unique_ptr<Learner> l = make_learner("vins_rl", tiny_config({{"steps", "200"}}));
  EXPECT_TRUE(l->online());
  l->add_demonstrations(ds);
  l->set_env(&env);
  l->train(0, nullptr, nullptr);
  ASSERT_TRUE(l->finished());
  std::unique_ptr<Learner> r = restore_learner(l->save_state());
  EXPECT_EQ(r->algorithm(), "vins_rl");
  EXPECT_EQ(r->steps_done(), l->steps_done());
  EXPECT_TRUE(r->finished());
  EXPECT_EQ(serialize_checkpoint(r->save_state()), serialize_checkpoint(l->save_state()));
}

// The learning curve: a row for the VINS policy before interaction (steps 0),
// then one per stage, with evaluations on a copy of the training env.
TEST(VinsRlTest, RecordsALearningCurveOverEnvSteps) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset ds = corridor_demos(*env, 3, 4);
  const std::string path = ::testing::TempDir() + "vins_rl_test_curve.csv";
  std::remove(path.c_str());
  VinsRlLearner l(tiny_config(
      {{"curve_file", path}, {"eval_every", "200"}, {"eval_episodes", "2"}}));
  l.add_demonstrations(ds);
  l.set_env(env.get());
  l.train(0, nullptr, nullptr);
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    rows.emplace_back();
    std::string cell;
    for (char c : line + ",") {
      if (c == ',') {
        rows.back().push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
  }
  ASSERT_EQ(rows.size(), 5u);  // header, steps 0, 100, 200, 300
  ASSERT_GE(rows[0].size(), 11u);
  EXPECT_EQ(rows[0][0], "steps");
  EXPECT_EQ(rows[0][6], "eval_success");
  EXPECT_EQ(rows[0][8], "td_loss");
  const char* steps[] = {"0", "100", "200", "300"};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rows[i + 1][0], steps[i]);
  // Evaluated every eval_every (200) env steps (the recorder's first
  // evaluation is at eval_every, so the row at 0 has only the losses).
  EXPECT_FALSE(rows[1][8].empty());
  EXPECT_TRUE(rows[2][6].empty());
  EXPECT_FALSE(rows[3][6].empty());
  EXPECT_EQ(rows[4][10], std::to_string(ds.total_steps() + 300));  // buffer_size
  std::remove(path.c_str());
}

// Runs one episode of `p` from rest at (x, y); true on success.
bool succeeds_from(const Policy& p, Env& env, double x, double y) {
  std::vector<float> obs(env.spec().obs_dim), act(2);
  env.reset(0, obs.data());
  const double s[7] = {x, y, 0, 0, kGoalX, kGoalY, 0};
  env.set_state(s, obs.data());
  for (;;) {
    p.act(obs.data(), act.data());
    const StepResult r = env.step(act.data(), obs.data());
    if (r.end_flags) return (r.end_flags & LFD_END_SUCCESS) != 0;
  }
}

// Starts right of the goal, where no demonstration went.
int gap_successes(const Policy& p, Env& env, int* n) {
  int ok = 0;
  *n = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j, ++*n) ok += succeeds_from(p, env, 0.8 + 0.04 * i, -0.6 + 0.4 * j);
  return ok;
}

// Demonstrations only from the corridor left of the goal; the RL stages
// start anywhere. The offline phase is kept short (1000 VINS steps), so the
// induced policy (option zero, Algorithm 3) fails from starts right of the
// goal before any interaction; four stages of 1000 env steps fix that (with
// seeds 0..4 the final policy solved 20 of the 20 gap starts, before 0..1).
// Value on the position, model on position and velocity (the paper's
// reduced states).
TEST(VinsRlTest, InteractionFixesTheGapInTheDemonstrations) {
  const char* task = "builtin:point_reach?radius=0.1";
  FixedGoalReach env(task);
  const Dataset ds = corridor_demos(env, 6, 11);
  const Config cfg = {{"vins_bc_hidden", "64,64"},
                      {"vins_bc_steps", "1000"},
                      {"vins_bc_batch_size", "64"},
                      {"vins_bc_validation_fraction", "0"},
                      {"vins_value_fields", "position"},
                      {"vins_model_fields", "position,velocity"},
                      {"vins_value_hidden", "64"},
                      {"vins_model_hidden", "64,64"},
                      {"vins_steps", "1000"},
                      {"vins_batch_size", "64"},
                      {"vins_tau", "0.02"},
                      {"vins_lr", "1e-3"},
                      {"vins_k", "16"},
                      {"vins_alpha", "1"},
                      {"steps", "4000"},
                      {"stage_steps", "1000"},
                      {"inner_updates", "500"}};
  VinsRlLearner l(cfg);
  l.add_demonstrations(ds);
  l.set_env(&env);
  ProgressReporter progress(nullptr, nullptr, "test", 0);
  while (!l.vins().finished()) l.iterate(0, progress);
  FixedGoalReach eval_env(task);
  int n = 0;
  const int before = gap_successes(Policy(l.export_policy()), eval_env, &n);
  l.train(0, nullptr, nullptr);
  ASSERT_TRUE(l.finished());
  ASSERT_EQ(l.stages(), 4u);
  const int after = gap_successes(Policy(l.export_policy()), eval_env, &n);
  std::printf("gap starts solved: before the RL stages %d/%d, after %d/%d (last stage's "
              "training success %.2f)\n", before, n, after, n, l.last_success());
  EXPECT_GE(after, before + n / 4);
  EXPECT_GE(after, n / 2);
}

}  // namespace
}  // namespace lfd
