// Learner::train: pausing at a resume point when the progress callback
// answers LFD_PROGRESS_PAUSE (what `lfd train` does on Ctrl-C and for
// --checkpoint-every), the budget of a resumed learner, and the stage and
// names its reports carry.
#include "learners/learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/checkpoint_io.h"
#include "data/policy_io.h"
#include "env/env.h"
#include "learners/learner_registry.h"
#include "unit/learners/corridor_demos.h"
#include "unit/status_of.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

// Answers LFD_PROGRESS_PAUSE from its `after`-th report on (never when 0),
// recording what the reports said.
struct Pauser {
  int after = 0;
  int calls = 0;
  uint64_t last_done = 0;
  std::vector<std::string> stages, loss_names, value_names;
  static int32_t fn(const lfd_progress* p, void* self) {
    auto* me = static_cast<Pauser*>(self);
    ++me->calls;
    me->last_done = p->done;
    EXPECT_EQ(p->struct_size, sizeof(lfd_progress));
    me->stages.push_back(p->stage != nullptr ? p->stage : "");
    me->loss_names.push_back(p->loss_name != nullptr ? p->loss_name : "");
    me->value_names.push_back(p->value_name != nullptr ? p->value_name : "");
    EXPECT_EQ(p->loss_name == nullptr, std::isnan(p->loss)) << "a name comes with its number";
    EXPECT_EQ(p->value_name == nullptr, std::isnan(p->value));
    return me->after > 0 && me->calls >= me->after ? LFD_PROGRESS_PAUSE : 0;
  }
};

Config config_of(const std::string& text) {
  Config c;
  parse_config_text(text, c);
  return c;
}

struct Case {
  const char* algorithm;
  const char* config;
  bool online;
};

std::unique_ptr<Learner> learner_for(const Case& c, const Dataset& demos) {
  std::unique_ptr<Learner> l = make_learner(c.algorithm, config_of(c.config));
  if (!c.online) l->add_demonstrations(demos);
  return l;
}

// Every report asked to pause: the call ends at the first resume point
// with LFD_E_CANCELLED; saved there, restored and trained on with the
// default budget, the learner ends bit for bit where an unpaused one does.
// `pauses` pauses (and restores) in a row.
void pause_and_resume_matches(const Case& c, int pauses) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = testing::corridor_demos(*env, 12, 21);
  std::unique_ptr<Learner> whole = learner_for(c, demos);
  whole->set_env(env.get());
  whole->train(0, nullptr, nullptr);
  const std::vector<uint8_t> expected = serialize_policy(whole->export_policy());

  std::unique_ptr<Learner> l = learner_for(c, demos);
  uint64_t before = 0;
  for (int k = 0; k < pauses; ++k) {
    SCOPED_TRACE(k);
    Pauser pauser;
    pauser.after = 1;
    l->set_env(env.get());
    std::string message;
    EXPECT_EQ(code_of([&] { l->train(0, &Pauser::fn, &pauser, 0.0); }, &message),
              LFD_E_CANCELLED);
    EXPECT_NE(message.find("paused at a resume point"), std::string::npos) << message;
    ASSERT_GT(l->steps_done(), before) << "the iteration ended before pausing";
    EXPECT_FALSE(l->finished());
    EXPECT_EQ(pauser.last_done, l->steps_done() - before) << "the last report tells where";
    before = l->steps_done();
    const std::vector<uint8_t> bytes = serialize_checkpoint(l->save_state());
    l = restore_learner(parse_checkpoint(bytes.data(), bytes.size()));
  }
  l->set_env(env.get());
  Pauser watcher;
  l->train(0, &Pauser::fn, &watcher, 0.0);
  EXPECT_TRUE(l->finished());
  EXPECT_EQ(serialize_policy(l->export_policy()), expected);
  // Budget 0 after a restore is what is left of the default: the reports say so.
  EXPECT_EQ(watcher.last_done, l->steps_done() - before);
}

TEST(LearnerTest, BcPausedAtAResumePointResumesBitIdentically) {
  pause_and_resume_matches({"bc", "seed=4;hidden=16;batch_size=32;steps=300;patience=1000000",
                            false},
                           3);
}

TEST(LearnerTest, PpoPausedAtAResumePointResumesBitIdentically) {
  pause_and_resume_matches({"ppo", "seed=5;hidden=16;steps=2048;steps_per_rollout=256;num_envs=2",
                            true},
                           2);
}

TEST(LearnerTest, VinsPausedInEitherStageResumesBitIdentically) {
  // The first pause falls in the BC stage (8 steps: one or two epochs),
  // the later ones in the value stage (chunks of 1000 steps).
  pause_and_resume_matches({"vins",
                            "seed=6;bc_steps=8;bc_hidden=16;bc_batch_size=64;steps=3500;"
                            "value_hidden=16;model_hidden=16;k=8;batch_size=32",
                            false},
                           4);
}

TEST(LearnerTest, AnyOtherAnswerStopsAtOnce) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = testing::corridor_demos(*env, 12, 21);
  std::unique_ptr<Learner> l = make_learner("bc", config_of("hidden=16;batch_size=32;steps=300"));
  l->add_demonstrations(demos);
  std::string message;
  EXPECT_EQ(code_of([&] {
              l->train(0, [](const lfd_progress*, void*) -> int32_t { return 1; }, nullptr, 0.0);
            }, &message),
            LFD_E_CANCELLED);
  EXPECT_NE(message.find("cancelled by the progress callback"), std::string::npos) << message;
  EXPECT_EQ(l->steps_done(), 1u) << "stopped after the first gradient step's report";
}

TEST(LearnerTest, ReportsNameTheStageAndTheirNumbers) {
  auto env = make_env("builtin:point_reach", Config());
  const Dataset demos = testing::corridor_demos(*env, 12, 21);
  const auto has = [](const std::vector<std::string>& v, const std::string& x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  std::unique_ptr<Learner> vins = make_learner(
      "vins", config_of("seed=6;bc_steps=40;bc_hidden=16;steps=1000;value_hidden=16;"
                        "model_hidden=16;k=8;batch_size=32"));
  vins->add_demonstrations(demos);
  Pauser v;
  vins->train(0, &Pauser::fn, &v, 0.0);
  EXPECT_EQ(v.stages.front(), "bc");
  EXPECT_TRUE(has(v.loss_names, "loss"));
  EXPECT_TRUE(has(v.value_names, "best validation loss"));
  EXPECT_EQ(v.stages.back(), "value and model");
  EXPECT_EQ(v.value_names.back(), "model loss");

  std::unique_ptr<Learner> ppo =
      make_learner("ppo", config_of("seed=5;hidden=16;steps=512;steps_per_rollout=256"));
  ppo->set_env(env.get());
  Pauser p;
  ppo->train(0, &Pauser::fn, &p, 0.0);
  EXPECT_EQ(p.stages.back(), "") << "ppo has a single stage";
  EXPECT_EQ(p.value_names.back(), "training return") << "not a validation loss";
  EXPECT_EQ(p.loss_names.back(), "policy + value loss");

  std::unique_ptr<Learner> irpo = make_learner(
      "irpo", config_of("seed=5;hidden=16;steps=1024;steps_per_rollout=256;iterations=2"));
  irpo->add_demonstrations(demos);
  irpo->set_env(env.get());
  Pauser i;
  irpo->train(0, &Pauser::fn, &i, 0.0);
  EXPECT_TRUE(has(i.stages, "bc 1/2"));
  EXPECT_TRUE(has(i.stages, "rl 2/2"));
  EXPECT_TRUE(has(i.stages, "boost 2/2"));
}

}  // namespace
}  // namespace lfd
