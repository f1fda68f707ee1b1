// Tests of the "ppo" learner (sdk/learners/ppo/).
#include "learners/learner_registry.h"
#include "learners/ppo/ppo.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <memory>
#include <string>

#include "core/error.h"
#include "data/checkpoint_io.h"
#include "data/policy_io.h"
#include "eval/evaluate.h"
#include "policy/policy.h"

namespace lfd {
namespace {

// A host-style env (its name is not a spec; no state access): every step
// shows c in {0, 1, 2} and pays 1 for action c. Random play earns 1/3 per step.
class Bandit : public Env {
 public:
  Bandit() : Env(make_spec()) {}
  static EnvSpec make_spec() {
    EnvSpec s;
    s.name = "host_bandit";
    s.obs_dim = 1;
    s.act_space = ActionSpace::discrete(3);
    s.horizon = 10;
    return s;
  }

 protected:
  void do_reset(uint64_t seed, float* obs) override {
    rng_.seed_with(seed);
    draw(obs);
  }
  StepResult do_step(const float* act, float* obs) override {
    const float r = act[0] == static_cast<float>(c_) ? 1.0f : 0.0f;
    draw(obs);
    return StepResult{r, 0};
  }

 private:
  void draw(float* obs) {
    c_ = static_cast<int>(rng_.uniform_int(3));
    obs[0] = static_cast<float>(c_ - 1);
  }
  Rng rng_;
  int c_ = 0;
};

using lfd::testing::code_of;

void run(Learner& l, Env& env, uint64_t steps) {
  l.set_env(&env);
  l.train(steps, nullptr, nullptr);
  l.set_env(nullptr);
}

TEST(PpoLearnerTest, ConfigErrorsAreNamed) {
  std::string msg;
  EXPECT_EQ(code_of([] { PpoLearner l(Config{{"clip_range", "0.2"}}); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("clip_range"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { PpoLearner l(Config{{"lr", "-1"}}); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("lr"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { PpoLearner l(Config{{"num_envs", "2"}, {"num_threads", "3"}}); }, &msg),
            LFD_E_CONFIG);
  EXPECT_NE(msg.find("num_threads"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { PpoLearner l(Config{{"lr_schedule", "cosine"}}); }), LFD_E_CONFIG);

  // A host env that cannot copy itself (no clone) cannot give num_envs > 1.
  Bandit host;
  PpoLearner l(Config{{"num_envs", "2"}, {"steps_per_rollout", "8"}});
  l.set_env(&host);
  EXPECT_EQ(code_of([&] { l.train(16, nullptr, nullptr); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("needs a clone callback"), std::string::npos) << msg;
}

TEST(PpoLearnerTest, NeedsAnEnvAndTrainingBeforeExport) {
  auto l = make_learner("ppo", Config());
  EXPECT_TRUE(l->online());
  EXPECT_FALSE(l->trained());
  EXPECT_EQ(l->default_budget(), 1000000u);
  EXPECT_EQ(code_of([&] { l->train(10, nullptr, nullptr); }), LFD_E_STATE);
  EXPECT_EQ(code_of([&] { l->export_policy(); }), LFD_E_STATE);
}

TEST(PpoLearnerTest, GaussianPpoSolvesPointReach) {
  auto env = make_env("builtin:point_reach?reward=dense", Config());
  // Random play, for comparison.
  Rng rng(1);
  double random_return = 0;
  const int episodes = 20;
  for (int e = 0; e < episodes; ++e) {
    float obs[6], act[2];
    env->reset(1000 + e, obs);
    for (;;) {
      act[0] = static_cast<float>(rng.uniform(-1, 1));
      act[1] = static_cast<float>(rng.uniform(-1, 1));
      const StepResult r = env->step(act, obs);
      random_return += r.reward;
      if (r.end_flags) break;
    }
  }
  random_return /= episodes;

  PpoLearner l(Config{{"num_envs", "4"}, {"steps_per_rollout", "128"},
                {"steps", "20000"}, {"lr", "0.001"}});
  run(l, *env, 20000);
  EXPECT_TRUE(l.finished());
  EXPECT_EQ(l.steps_done(), 20480u);  // whole rollouts of 4 x 128
  Policy p(l.export_policy());
  EXPECT_EQ(p.snapshot().obs_shift.size(), 6u);
  const EvalResult r = evaluate(p, *env, episodes, 1000);
  // Measured (docs/learners/ppo.md): random about -61, this run about -13.
  EXPECT_GT(r.mean_return, 0.5 * random_return) << "random " << random_return;
  EXPECT_GT(r.mean_return, -30.0);
  EXPECT_GE(r.success_rate, 0.6);
}

TEST(PpoLearnerTest, GaussianPpoSolvesPendulum) {
  // About 1 s of CPU. Seeds 0..5 all reach -160..-200 with success 1.0 here
  // (docs/learners/ppo.md); uniformly random torques get about -1200.
  auto env = make_env("builtin:pendulum", Config());
  PpoLearner l(Config{{"num_envs", "4"}, {"steps_per_rollout", "1024"},
                      {"minibatch_size", "256"}, {"lr", "0.002"}, {"gamma", "0.95"},
                      {"steps", "80000"}});
  run(l, *env, 80000);
  Policy p(l.export_policy());
  const EvalResult r = evaluate(p, *env, 20, 1000);
  EXPECT_GT(r.mean_return, -400.0);
  EXPECT_GE(r.success_rate, 0.8);
}

TEST(PpoLearnerTest, CategoricalPpoBeatsRandomOnAHostEnv) {
  Bandit env;
  PpoLearner l(Config{{"steps_per_rollout", "256"}, {"steps", "6144"}, {"lr", "0.003"},
                {"hidden", "16"}, {"ent_coef", "0.01"}});
  run(l, env, 6144);
  Policy p(l.export_policy());
  EXPECT_EQ(p.snapshot().head, HeadKind::kCategorical);
  const EvalResult r = evaluate(p, env, 10, 7);
  EXPECT_GT(r.mean_return, 8.0);  // random: 10 / 3
}

std::vector<uint8_t> checkpoint_bytes(const Learner& l) {
  return serialize_checkpoint(l.save_state());
}

void expect_resume_is_bit_identical(const Config& cfg, const std::string& spec, bool host) {
  auto make = [&]() -> std::unique_ptr<Env> {
    if (host) return std::make_unique<Bandit>();
    return make_env(spec, Config());
  };
  auto e1 = make();
  PpoLearner whole(cfg);
  const uint64_t per = whole.steps_per_iteration();
  run(whole, *e1, 4 * per);

  auto e2 = make();
  PpoLearner first(cfg);
  run(first, *e2, 2 * per);
  const std::vector<uint8_t> bytes = checkpoint_bytes(first);
  std::unique_ptr<Learner> resumed = restore_learner(parse_checkpoint(bytes.data(), bytes.size()));
  EXPECT_EQ(resumed->steps_done(), 2 * per);
  auto e3 = make();  // a new env object, as a host would give after loading
  run(*resumed, *e3, 2 * per);

  EXPECT_EQ(resumed->steps_done(), whole.steps_done());
  EXPECT_EQ(checkpoint_bytes(*resumed), checkpoint_bytes(whole));
  EXPECT_EQ(serialize_policy(resumed->export_policy()), serialize_policy(whole.export_policy()));
}

TEST(PpoLearnerTest, CheckpointResumeIsBitIdenticalWithEnvState) {
  expect_resume_is_bit_identical({{"num_envs", "3"}, {"num_threads", "2"},
                                  {"steps_per_rollout", "48"}, {"epochs", "2"},
                                  {"minibatch_size", "32"}, {"steps", "1000"},
                                  {"target_kl", "0.05"}, {"clip_vf", "0.5"}},
                                 "builtin:pendulum", false);
}

TEST(PpoLearnerTest, CheckpointResumeIsBitIdenticalWithoutEnvState) {
  expect_resume_is_bit_identical({{"steps_per_rollout", "32"}, {"epochs", "2"},
                                  {"minibatch_size", "16"}, {"hidden", "8"}},
                                 "", true);
}

TEST(PpoLearnerTest, SameSeedSameThreadsGiveTheSamePolicyAndSeedsDiffer) {
  auto env = make_env("builtin:mountain_car?actions=continuous", Config());
  const Config cfg = {{"num_envs", "2"}, {"steps_per_rollout", "64"}, {"epochs", "2"}};
  PpoLearner a(cfg), b(cfg);
  Config other = cfg;
  other["seed"] = "1";
  PpoLearner c(other);
  run(a, *env, 256);
  run(b, *env, 256);
  run(c, *env, 256);
  EXPECT_EQ(serialize_policy(a.export_policy()), serialize_policy(b.export_policy()));
  EXPECT_NE(serialize_policy(a.export_policy()), serialize_policy(c.export_policy()));
}

TEST(PpoLearnerTest, RejectsAnEnvOfAnotherShapeAfterTraining) {
  auto env = make_env("builtin:pendulum", Config());
  PpoLearner l(Config{{"steps_per_rollout", "16"}});
  run(l, *env, 16);
  auto other = make_env("builtin:point_reach", Config());
  EXPECT_EQ(code_of([&] { l.set_env(other.get()); }), LFD_E_DIMENSION);
}

}  // namespace
}  // namespace lfd
