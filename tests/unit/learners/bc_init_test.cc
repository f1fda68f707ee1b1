// Tests of the initialization of online learners by behavior cloning
// (sdk/learners/bc_init.h, the bc_init_* keys of ppo and trpo).
#include "learners/learner_registry.h"
#include "learners/bc_init.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/checkpoint_io.h"
#include "data/policy_io.h"
#include "data/transitions.h"
#include "eval/evaluate.h"
#include "learners/ppo/ppo.h"
#include "learners/trpo/trpo.h"
#include "policy/policy.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

Dataset expert_demos(Env& env, uint32_t episodes, uint64_t seed) {
  Dataset ds(env.spec().obs_dim, env.spec().act_space);
  ds.fields() = env.spec().fields;
  RecordOptions o;
  o.episodes = episodes;
  o.seed = seed;
  record(env, nullptr, o, ds);
  return ds;
}

// Mean squared difference between a policy's deterministic action and the
// demonstrated one, over every demonstrated state.
double demo_action_error(const PolicySnapshot& snap, const Dataset& ds) {
  const Policy p(snap);
  const Transitions t = Transitions::from({ds});
  std::vector<float> act(t.act_dim);
  double sum = 0;
  for (Eigen::Index c = 0; c < t.obs.cols(); ++c) {
    p.act(t.obs.col(c).data(), act.data());
    for (uint32_t d = 0; d < t.act_dim; ++d) sum += std::pow(act[d] - t.act(d, c), 2);
  }
  return sum / static_cast<double>(t.obs.cols() * t.act_dim);
}

void run(Learner& l, Env& env, uint64_t steps) {
  l.set_env(&env);
  l.train(steps, nullptr, nullptr);
  l.set_env(nullptr);
}

// Small enough for seconds: one rollout of 64 steps and one PPO epoch after
// the cloning.
Config small_ppo(uint64_t bc_steps) {
  return {{"steps_per_rollout", "64"}, {"epochs", "1"}, {"minibatch_size", "64"},
          {"log_std_init", "-1"},      {"bc_init_steps", std::to_string(bc_steps)}};
}

TEST(BcInitTest, KeysAreReadWithDefaultsAndRanges) {
  Config none;
  ConfigReader r(none, "test");
  const BcInitOptions o = read_bc_init_options(r);
  EXPECT_EQ(o.steps, 0u);
  EXPECT_FLOAT_EQ(o.lr, 1e-3f);
  EXPECT_EQ(o.batch, 256u);
  std::string msg;
  EXPECT_EQ(code_of([] { PpoLearner l(Config{{"bc_init_lr", "0"}}); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("bc_init_lr"), std::string::npos) << msg;
  EXPECT_EQ(code_of([] { TrpoLearner l(Config{{"bc_init_batch", "0"}}); }, &msg), LFD_E_CONFIG);
  EXPECT_NE(msg.find("bc_init_batch"), std::string::npos) << msg;
}

TEST(BcInitTest, DataClipsBoxActionsAndNormalizes) {
  Dataset ds(1, ActionSpace::box(1, {-1}, {1}));
  Episode ep;
  ep.obs = {1, 3, 5};
  ep.act = {2.5f, -0.5f};
  ep.rew = {0, 0};
  ep.end_flags = LFD_END_TRUNCATED;
  ds.add_episode(ep);
  const Transitions t = Transitions::from({ds});
  RunningNormalizer norm(1);
  norm.update(t.obs.data(), 2);  // mean 2, variance 1
  const BcInitData d = bc_init_data(t, ds.action_space(), &norm);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_FLOAT_EQ(d.act(0, 0), 1.0f);  // clipped to the bound
  EXPECT_FLOAT_EQ(d.act(0, 1), -0.5f);
  EXPECT_NEAR(d.obs(0, 0), -1.0f, 1e-6);
  EXPECT_NEAR(d.obs(0, 1), 1.0f, 1e-6);
  EXPECT_FALSE(d.discrete);
}

TEST(BcInitTest, PpoClonesTheExpertOnPointReach) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = expert_demos(*env, 20, 1);

  PpoLearner cloned(small_ppo(400)), plain(small_ppo(0));
  cloned.add_demonstrations(demos);
  plain.add_demonstrations(demos);  // kept, but not used without bc_init_steps
  run(cloned, *env, 64);
  run(plain, *env, 64);
  EXPECT_EQ(cloned.steps_done(), 64u);  // cloning spends no env step

  const BcInitStats& st = cloned.bc_init_stats();
  ASSERT_TRUE(st.done);
  EXPECT_FALSE(plain.bc_init_stats().done);
  EXPECT_EQ(st.steps, 400u);
  EXPECT_EQ(st.transitions, demos.total_steps());
  EXPECT_LT(st.loss_after, 0.1 * st.loss_before) << st.loss_before << " -> " << st.loss_after;

  const PolicySnapshot snap = cloned.export_policy();
  const double err_cloned = demo_action_error(snap, demos);
  const double err_plain = demo_action_error(plain.export_policy(), demos);
  EXPECT_LT(err_cloned, 0.2 * err_plain) << err_cloned << " vs " << err_plain;
  EXPECT_LT(err_cloned, 0.05);

  const EvalResult good = evaluate(Policy(snap), *env, 30, 1000);
  const EvalResult bad = evaluate(Policy(plain.export_policy()), *env, 30, 1000);
  EXPECT_GE(good.success_rate, 0.7);
  EXPECT_GE(good.success_rate, bad.success_rate + 0.4) << bad.success_rate;

  // Traceable: the resolved config and the metadata name the cloning.
  EXPECT_NE(snap.metadata.at("config").find("bc_init_steps=400"), std::string::npos)
      << snap.metadata.at("config");
  EXPECT_EQ(snap.metadata.count("bc_init_loss"), 1u);
  EXPECT_FALSE(snap.metadata.at("dataset_digest").empty());
  EXPECT_EQ(plain.export_policy().metadata.count("bc_init_loss"), 0u);
}

// The likelihood form (irpo's cloning): the Gaussian NLL trains the log-std
// towards the demonstrations' spread, the held-out split keeps the best
// parameters, and the MSE form leaves the log-std alone.
TEST(BcInitTest, LikelihoodTrainsTheLogStdAndKeepsTheBestValidationParameters) {
  auto env = make_env("builtin:point_reach", Config());
  Dataset demos(env->spec().obs_dim, env->spec().act_space);
  demos.fields() = env->spec().fields;
  RecordOptions ro;
  ro.episodes = 20;
  ro.noise = 0.3f;
  record(*env, nullptr, ro, demos);
  const Transitions t = Transitions::from({demos});
  const BcInitData d = bc_init_data(t, env->spec().act_space, nullptr);
  rl::ActorCriticSpec spec;
  spec.obs_dim = env->spec().obs_dim;
  spec.act_space = env->spec().act_space;
  spec.hidden = {32};
  Rng init(4);
  const rl::ActorCritic start(spec, init);

  BcInitOptions nll;
  nll.steps = 600;
  nll.batch = 64;
  nll.loss = BcInitOptions::Loss::kNll;
  nll.entropy_coef = 1e-3;
  nll.val_fraction = 0.1;
  rl::ActorCritic a = start;
  const BcInitStats sa = bc_init_train(nll, d, 9, &a, "test");
  EXPECT_LT(sa.loss_after, sa.loss_before - 0.5) << sa.loss_before << " -> " << sa.loss_after;
  ASSERT_TRUE(std::isfinite(sa.best_val_loss));
  EXPECT_LT(sa.best_val_loss, sa.loss_before);
  // The noise is 0.3 of half the range (1): the log-std moved from 0 towards log 0.3.
  EXPECT_LT(a.log_std().maxCoeff(), -0.3f) << a.log_std().transpose();
  // Deterministic.
  rl::ActorCritic a2 = start;
  bc_init_train(nll, d, 9, &a2, "test");
  EXPECT_EQ(a2.pi().params(), a.pi().params());

  // Without a split there is no held-out loss.
  BcInitOptions last = nll;
  last.val_fraction = 0;
  rl::ActorCritic b = start;
  const BcInitStats sb = bc_init_train(last, d, 9, &b, "test");
  EXPECT_TRUE(std::isnan(sb.best_val_loss));

  BcInitOptions mse;
  mse.steps = 200;
  mse.batch = 64;
  rl::ActorCritic c = start;
  bc_init_train(mse, d, 9, &c, "test");
  EXPECT_EQ(c.log_std(), start.log_std());
  EXPECT_NE(c.pi().params(), start.pi().params());
}

TEST(BcInitTest, NormalizerStartsFromTheDemonstrations) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = expert_demos(*env, 5, 2);
  PpoLearner cloned(small_ppo(10)), plain(small_ppo(0));
  cloned.add_demonstrations(demos);
  run(cloned, *env, 64);
  run(plain, *env, 64);
  EXPECT_EQ(cloned.obs_stats().count(),
            plain.obs_stats().count() + static_cast<double>(demos.total_steps()));

  // Without normalization the statistics stay empty.
  Config raw = small_ppo(10);
  raw["normalize_obs"] = "false";
  PpoLearner l(raw);
  l.add_demonstrations(demos);
  run(l, *env, 64);
  EXPECT_TRUE(l.bc_init_stats().done);
  EXPECT_EQ(l.obs_stats().count(), 0.0);
  EXPECT_TRUE(l.export_policy().obs_shift.empty());
}

TEST(BcInitTest, MissingOrMismatchedDemonstrationsAreRefused) {
  auto env = make_env("builtin:point_reach", Config());
  PpoLearner l(small_ppo(10));
  std::string msg;
  l.set_env(env.get());
  EXPECT_EQ(code_of([&] { l.train(64, nullptr, nullptr); }, &msg), LFD_E_STATE);
  EXPECT_NE(msg.find("bc_init_steps"), std::string::npos) << msg;
  EXPECT_FALSE(l.trained());
  // Nothing was prepared: demonstrations can still be given.
  l.add_demonstrations(expert_demos(*env, 2, 3));
  EXPECT_NO_THROW(l.train(64, nullptr, nullptr));
  EXPECT_TRUE(l.bc_init_stats().done);

  // Demonstrations of another task, given before the env (as `lfd train` does).
  auto pendulum = make_env("builtin:pendulum", Config());
  PpoLearner other(small_ppo(10));
  other.add_demonstrations(expert_demos(*pendulum, 1, 4));
  other.set_env(env.get());
  EXPECT_EQ(code_of([&] { other.train(64, nullptr, nullptr); }, &msg), LFD_E_DIMENSION);
  EXPECT_NE(msg.find("box(1)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("box(2)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("point_reach"), std::string::npos) << msg;
}

TEST(BcInitTest, DiscreteActionsAreClonedWithCrossEntropy) {
  auto env = make_env("builtin:mountain_car?actions=discrete", Config());
  const Dataset demos = expert_demos(*env, 3, 5);
  PpoLearner l(Config{{"steps_per_rollout", "64"}, {"epochs", "1"}, {"bc_init_steps", "300"},
                      {"bc_init_lr", "0.003"}});
  l.add_demonstrations(demos);
  run(l, *env, 64);
  const BcInitStats& st = l.bc_init_stats();
  EXPECT_LT(st.loss_after, 0.5 * st.loss_before) << st.loss_before << " -> " << st.loss_after;
  // The argmax agrees with the expert on most demonstrated states.
  const Policy p(l.export_policy());
  const Transitions t = Transitions::from({demos});
  int agree = 0;
  for (Eigen::Index c = 0; c < t.obs.cols(); ++c) {
    float a;
    p.act(t.obs.col(c).data(), &a);
    agree += a == t.act(0, c);
  }
  EXPECT_GT(agree, 0.85 * static_cast<double>(t.obs.cols()));
}

std::vector<uint8_t> checkpoint_bytes(const Learner& l) {
  return serialize_checkpoint(l.save_state());
}

TEST(BcInitTest, CheckpointsBeforeAndAfterCloningResumeBitIdentically) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = expert_demos(*env, 4, 6);
  const Config cfg = {{"steps_per_rollout", "32"}, {"epochs", "2"}, {"minibatch_size", "16"},
                      {"hidden", "16"},            {"bc_init_steps", "50"}};
  PpoLearner whole(cfg);
  whole.add_demonstrations(demos);
  run(whole, *env, 4 * 32);

  // Saved before the first iteration: the demonstrations travel along.
  PpoLearner fresh(cfg);
  fresh.add_demonstrations(demos);
  const LearnerState before = fresh.save_state();
  EXPECT_EQ(before.datasets.size(), 1u);
  const std::vector<uint8_t> b0 = checkpoint_bytes(fresh);
  std::unique_ptr<Learner> r0 = restore_learner(parse_checkpoint(b0.data(), b0.size()));
  run(*r0, *env, 4 * 32);
  EXPECT_EQ(checkpoint_bytes(*r0), checkpoint_bytes(whole));
  EXPECT_EQ(serialize_policy(r0->export_policy()), serialize_policy(whole.export_policy()));

  // Saved after cloning and two rollouts: the model holds the cloning.
  PpoLearner first(cfg);
  first.add_demonstrations(demos);
  run(first, *env, 2 * 32);
  EXPECT_TRUE(first.save_state().datasets.empty());
  const std::vector<uint8_t> b1 = checkpoint_bytes(first);
  std::unique_ptr<Learner> r1 = restore_learner(parse_checkpoint(b1.data(), b1.size()));
  run(*r1, *env, 2 * 32);
  EXPECT_EQ(checkpoint_bytes(*r1), checkpoint_bytes(whole));
  EXPECT_EQ(serialize_policy(r1->export_policy()), serialize_policy(whole.export_policy()));
  EXPECT_EQ(r1->export_policy().metadata.at("bc_init_loss"),
            whole.export_policy().metadata.at("bc_init_loss"));

  // Off by default: no entry of it in a checkpoint, demonstrations or not.
  PpoLearner off(Config{{"steps_per_rollout", "32"}, {"hidden", "16"}});
  off.add_demonstrations(demos);
  EXPECT_TRUE(off.save_state().datasets.empty());
  run(off, *env, 32);
  EXPECT_EQ(off.save_state().u64s.count("bc_init"), 0u);
}

TEST(BcInitTest, TrpoClonesToo) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = expert_demos(*env, 20, 1);
  TrpoLearner l(Config{{"steps_per_rollout", "64"}, {"log_std_init", "-1"},
                       {"bc_init_steps", "400"}});
  l.set_env(env.get());
  EXPECT_EQ(code_of([&] { l.train(64, nullptr, nullptr); }), LFD_E_STATE);
  l.add_demonstrations(demos);
  l.train(64, nullptr, nullptr);
  EXPECT_LT(l.bc_init_stats().loss_after, 0.1 * l.bc_init_stats().loss_before);
  const EvalResult r = evaluate(Policy(l.export_policy()), *env, 30, 1000);
  EXPECT_GE(r.success_rate, 0.7);

  const std::vector<uint8_t> b = serialize_checkpoint(l.save_state());
  std::unique_ptr<Learner> back = restore_learner(parse_checkpoint(b.data(), b.size()));
  EXPECT_EQ(serialize_policy(back->export_policy()), serialize_policy(l.export_policy()));
}

}  // namespace
}  // namespace lfd
