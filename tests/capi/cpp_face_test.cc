// include/lfd/lfd.hpp: RAII handles, errors as exceptions carrying the
// status and message, strings and lists through the 1.2 protocols, and
// progress callbacks whose exceptions reach the caller.
#include "lfd/lfd.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>

#include "capi/capi_test_util.h"

namespace {

using lfd::cpp::Config;
using lfd::cpp::Dataset;
using lfd::cpp::Env;
using lfd::cpp::Error;
using lfd::cpp::Learner;
using lfd::cpp::Policy;

Dataset demos(Env& env, uint32_t episodes) {
  Dataset ds = Dataset::for_env(env);
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = episodes;
  o.noise = 0.1f;
  lfd::cpp::record(env, nullptr, o, ds);
  return ds;
}

TEST(CppFace, FailuresThrowTheStatusAndMessage) {
  try {
    Env::create("builtin:no_such_task");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), LFD_E_NOT_FOUND);
    EXPECT_STREQ(e.status_name(), "LFD_E_NOT_FOUND");
    EXPECT_NE(std::string(e.what()).find("no_such_task"), std::string::npos) << e.what();
  }
  try {
    lfd::cpp::check(LFD_E_FORMAT, "reading x");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), LFD_E_FORMAT);
    EXPECT_EQ(std::string(e.what()).rfind("reading x: ", 0), 0u) << e.what();
  }
  EXPECT_NO_THROW(lfd::cpp::check(LFD_OK));
}

TEST(CppFace, HandlesDestroyThemselvesAndMove) {
  lfd_config* raw = nullptr;
  {
    Config c = Config::create({{"steps", "5"}, {"hidden", "8"}});
    raw = c.get();
    EXPECT_EQ(c.value("steps").value_or(""), "5");
    EXPECT_FALSE(c.value("missing").has_value());
    EXPECT_EQ(c.keys(), (std::vector<std::string>{"hidden", "steps"}));
    Config moved = std::move(c);
    EXPECT_FALSE(c);
    EXPECT_EQ(moved.get(), raw);
  }
  // Destroyed at scope exit: the C handle is no longer valid.
  char buf[8];
  EXPECT_EQ(lfd_config_value(raw, "steps", buf, sizeof buf, nullptr), LFD_E_INVALID_HANDLE);

  Config kept = Config::create();
  lfd_config* released = kept.release();
  EXPECT_FALSE(kept);
  EXPECT_EQ(lfd_config_set(released, "a", "1"), LFD_OK) << "release gives up ownership";
  lfd_config_destroy(released);
}

TEST(CppFace, TrainEvaluateAndReadEverythingBack) {
  Env env = Env::create("builtin:point_reach");
  Dataset ds = demos(env, 6);
  ds.set_metadata("task", "reach");
  EXPECT_EQ(ds.info().episodes, 6u);
  EXPECT_EQ(ds.levels().size(), 1u);
  EXPECT_GT(ds.episode(0).steps, 0u);
  EXPECT_THROW(ds.episode(6), Error);
  EXPECT_EQ(ds.metadata("task").value_or(""), "reach");
  EXPECT_FALSE(ds.metadata("nope").has_value());
  EXPECT_EQ(ds.fields().size(), env.fields().size());

  Config cfg = Config::create({{"steps", "300"}});
  Learner l = Learner::create("bc", &cfg);
  l.add_demonstrations(ds);
  int reports = 0;
  l.train(0, [&](const lfd_progress&) {
    ++reports;
    return true;
  });
  EXPECT_GT(reports, 0);
  Policy p = l.export_policy();
  EXPECT_EQ(p.info().obs_dim, env.info().obs_dim);
  EXPECT_FALSE(p.metadata_keys().empty());
  EXPECT_EQ(p.metadata("algorithm").value_or("bc"), "bc");

  const std::vector<uint8_t> bytes = p.serialize();
  Policy back = Policy::load_memory(bytes.data(), bytes.size());
  float obs[6] = {0.2f, 0.1f, 0, 0, -0.3f, 0.4f}, a[2], b[2];
  p.act(obs, a);
  back.act(obs, b);
  EXPECT_EQ(0, std::memcmp(a, b, sizeof a));

  const lfd_eval_result r = lfd::cpp::evaluate(p, env, 3, 5);
  EXPECT_EQ(r.episodes, 3u);

  const std::vector<std::string> algos = lfd::cpp::algorithms();
  EXPECT_NE(std::find(algos.begin(), algos.end(), "bc"), algos.end());
  const std::vector<std::string> specs = lfd::cpp::env_specs();
  EXPECT_NE(std::find(specs.begin(), specs.end(), "builtin:point_reach"), specs.end());
  EXPECT_NE(lfd::cpp::describe_env("builtin:mountain_car").find("actions="), std::string::npos);
}

TEST(CppFace, ACallbackExceptionStopsTheCallAndReachesTheCaller) {
  Env env = Env::create("builtin:point_reach");
  Dataset ds = demos(env, 4);
  Config cfg = Config::create({{"steps", "100000"}});
  Learner l = Learner::create("bc", &cfg);
  l.add_demonstrations(ds);
  EXPECT_THROW(l.train(0, [](const lfd_progress&) -> bool { throw std::domain_error("host"); }),
               std::domain_error);
  // The learner is intact and stopped early.
  const lfd_train_report r = l.iterate();
  EXPECT_LT(r.steps, 100000u);
  // Returning false stops with LFD_E_CANCELLED.
  try {
    l.train(0, [](const lfd_progress&) { return false; });
    FAIL() << "not cancelled";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), LFD_E_CANCELLED);
  }
}

}  // namespace
