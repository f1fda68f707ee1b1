// Tests of the learning-curve recorder (sdk/learners/curve.h).
#include "learners/curve.h"

#include <gtest/gtest.h>

#include "unit/archive_util.h"
#include "unit/status_of.h"

#include <sys/stat.h>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "nn/mlp.h"

namespace lfd {
namespace {

// A zero-output policy for builtin:point_reach (obs 6, act 2): never reaches
// the goal, so every evaluation episode runs to the horizon (50 steps, -1 each).
PolicySnapshot zero_snapshot() {
  const uint32_t obs_dim = 6, act_dim = 2;
  PolicySnapshot s;
  s.algorithm = "zero";
  s.obs_dim = obs_dim;
  s.act_space =
      ActionSpace::box(act_dim, std::vector<float>(act_dim, -1), std::vector<float>(act_dim, 1));
  Rng rng(0);
  nn::MlpSpec spec;
  spec.input_dim = obs_dim;
  spec.output_dim = act_dim;
  nn::Mlp net(spec, rng);
  net.params().setZero();
  s.networks.push_back(net.to_data("pi"));
  return s;
}

// A host-style env: its name is not an env spec, so it cannot be re-made.
class HostEnv : public Env {
 public:
  HostEnv() : Env(make_spec()) {}
  static EnvSpec make_spec() {
    EnvSpec s;
    s.name = "host_env";
    s.obs_dim = 6;
    s.act_space = ActionSpace::box(2, {-1, -1}, {1, 1});
    s.horizon = 5;
    return s;
  }

 protected:
  void do_reset(uint64_t, float* obs) override {
    for (int i = 0; i < 6; ++i) obs[i] = 0;
  }
  StepResult do_step(const float*, float* obs) override {
    for (int i = 0; i < 6; ++i) obs[i] = 0;
    return StepResult{1.0f, 0};
  }
};

std::string temp_path(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "lfd_curve_test/";
  ::mkdir(dir.c_str(), 0755);
  const std::string p = dir + name;
  std::remove(p.c_str());
  return p;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty() || sep == ',') out.push_back(cur);
  return out;
}

// Lines of the file, each split into cells.
std::vector<std::vector<std::string>> table(const std::string& path) {
  std::vector<std::vector<std::string>> t;
  for (const std::string& line : split(slurp(path), '\n')) t.push_back(split(line, ','));
  return t;
}

// The file without the wall_seconds column (the only one that depends on timing).
std::string without_wall(const std::string& path) {
  std::string out;
  for (auto row : table(path)) {
    row.erase(row.begin() + 1);
    for (size_t i = 0; i < row.size(); ++i) out += (i ? "," : "") + row[i];
    out += '\n';
  }
  return out;
}

using lfd::testing::code_of;
using lfd::testing::load_described;
using lfd::testing::save_described;

CurveRow make_row(uint64_t steps, double a, double b) {
  CurveRow r;
  r.steps = steps;
  r.train_return = -0.5 * static_cast<double>(steps);
  r.train_success = 0.25;
  r.values = {a, b};
  return r;
}

const std::vector<std::string> kHeader = {
    "steps",    "wall_seconds", "train_return", "train_success", "eval_return",
    "eval_std", "eval_success", "eval_length",  "policy_loss",   "approx_kl"};

TEST(CurveTest, ReadsItsFourConfigKeys) {
  Config cfg{
      {"curve_file", "a.csv"}, {"eval_every", "500"}, {"eval_episodes", "3"}, {"eval_seed", "7"}};
  ConfigReader r(cfg, "test");
  const CurveOptions o = read_curve_options(r);
  EXPECT_NO_THROW(r.finish());
  EXPECT_EQ(o.file, "a.csv");
  EXPECT_EQ(o.eval_every, 500u);
  EXPECT_EQ(o.eval_episodes, 3u);
  EXPECT_EQ(o.eval_seed, 7u);

  Config empty;
  ConfigReader d(empty, "test");
  const CurveOptions def = read_curve_options(d);
  EXPECT_EQ(def.file, "");
  EXPECT_EQ(def.eval_every, 10000u);
  EXPECT_EQ(def.eval_episodes, 10u);
  EXPECT_EQ(def.eval_seed, 1000000u);

  Config bad{{"eval_episodes", "0"}};
  ConfigReader b(bad, "test");
  EXPECT_EQ(code_of([&] { read_curve_options(b); }), LFD_E_CONFIG);
}

TEST(CurveTest, DisabledRecorderWritesNothing) {
  CurveRecorder rec(CurveOptions{}, {"policy_loss", "approx_kl"});
  EXPECT_FALSE(rec.enabled());
  auto env = make_env("builtin:point_reach", {});
  int calls = 0;
  rec.record(env.get(), make_row(10, 1, 2), [&] {
    ++calls;
    return zero_snapshot();
  });
  EXPECT_EQ(calls, 0);
}

TEST(CurveTest, WritesHeaderAndRowsWithFixedAndLearnerColumns) {
  CurveOptions o;
  o.file = temp_path("rows.csv");
  o.eval_every = 0;  // training columns only
  CurveRecorder rec(o, {"policy_loss", "approx_kl"});
  auto env = make_env("builtin:point_reach", {});
  rec.record(env.get(), make_row(100, 0.125, 1e-7), zero_snapshot);
  rec.record(env.get(), make_row(200, -3.5, 1.0 / 3), zero_snapshot);
  const auto t = table(o.file);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0], kHeader);
  EXPECT_EQ(t[1], (std::vector<std::string>{"100", "0", "-50", "0.25", "", "", "", "", "0.125",
                                            "1e-07"}));
  EXPECT_EQ(t[2][0], "200");
  EXPECT_EQ(t[2][2], "-100");
  EXPECT_EQ(t[2][8], "-3.5");
  EXPECT_EQ(t[2][9], "0.333333333");  // %.9g: nine significant digits

  // A mis-sized row is refused.
  CurveRow r = make_row(300, 1, 2);
  r.values.pop_back();
  EXPECT_EQ(code_of([&] { rec.record(env.get(), r, zero_snapshot); }), LFD_E_INVALID_ARGUMENT);
}

TEST(CurveTest, NanIsAnEmptyCell) {
  CurveOptions o;
  o.file = temp_path("nan.csv");
  o.eval_every = 0;
  CurveRecorder rec(o, {"policy_loss", "approx_kl"});
  auto env = make_env("builtin:point_reach", {});
  CurveRow r;
  r.steps = 5;  // train_return / train_success default to NaN
  r.values = {NAN, 2.0};
  rec.record(env.get(), r, zero_snapshot);
  const auto t = table(o.file);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1], (std::vector<std::string>{"5", "0", "", "", "", "", "", "", "", "2"}));
}

TEST(CurveTest, EvaluatesExactlyAtTheEvalEveryCrossings) {
  CurveOptions o;
  o.file = temp_path("eval.csv");
  o.eval_every = 100;
  o.eval_episodes = 3;
  CurveRecorder rec(o, {"policy_loss", "approx_kl"});
  auto env = make_env("builtin:point_reach", {});
  int calls = 0;
  auto policy = [&] {
    ++calls;
    return zero_snapshot();
  };
  const std::vector<uint64_t> steps = {30, 60, 90, 120, 150, 210, 240, 330, 360, 400};
  std::vector<int> calls_after;
  for (uint64_t s : steps) {
    rec.record(env.get(), make_row(s, 1, 2), policy);
    calls_after.push_back(calls);
  }
  // Crossings of 100, 200, 300, 400 happen at rows 120, 210, 330 and 400.
  EXPECT_EQ(calls_after, (std::vector<int>{0, 0, 0, 1, 1, 2, 2, 3, 3, 4}));
  const auto t = table(o.file);
  ASSERT_EQ(t.size(), steps.size() + 1);
  for (size_t i = 0; i < steps.size(); ++i) {
    const auto& row = t[i + 1];
    const bool evaluated = steps[i] == 120 || steps[i] == 210 || steps[i] == 330 || steps[i] == 400;
    if (evaluated) {
      // The zero policy runs every episode to the horizon: -1 per step for 50 steps.
      EXPECT_EQ(row[4], "-50") << steps[i];
      EXPECT_EQ(row[5], "0") << steps[i];
      EXPECT_EQ(row[6], "0") << steps[i];
      EXPECT_EQ(row[7], "50") << steps[i];
    } else {
      for (int c = 4; c < 8; ++c) EXPECT_EQ(row[c], "") << steps[i] << " column " << c;
    }
  }
}

TEST(CurveTest, AHostEnvThatCannotBeRemadeGivesEmptyEvalCells) {
  CurveOptions o;
  o.file = temp_path("host.csv");
  o.eval_every = 10;
  CurveRecorder rec(o, {"policy_loss", "approx_kl"});
  HostEnv host;
  int calls = 0;
  auto policy = [&] {
    ++calls;
    return zero_snapshot();
  };
  EXPECT_NO_THROW(rec.record(&host, make_row(10, 1, 2), policy));
  EXPECT_NO_THROW(rec.record(&host, make_row(20, 1, 2), policy));
  EXPECT_EQ(calls, 0);  // no env to evaluate in: the policy is not even built
  const auto t = table(o.file);
  ASSERT_EQ(t.size(), 3u);
  for (int r = 1; r <= 2; ++r) {
    EXPECT_EQ(t[r][2], r == 1 ? "-5" : "-10");
    for (int c = 4; c < 8; ++c) EXPECT_EQ(t[r][c], "");
  }
}

TEST(CurveTest, AnUnwritablePathIsAnIoErrorAndALaterCallCanRetry) {
  const std::string dir = temp_path("later");
  std::remove((dir + "/c.csv").c_str());  // from an earlier run
  ::rmdir(dir.c_str());
  CurveOptions o;
  o.file = dir + "/c.csv";
  o.eval_every = 50;
  CurveRecorder rec(o, {"policy_loss", "approx_kl"});
  auto env = make_env("builtin:point_reach", {});
  std::string msg;
  EXPECT_EQ(code_of([&] { rec.record(env.get(), make_row(60, 1, 2), zero_snapshot); }, &msg), LFD_E_IO);
  EXPECT_NE(msg.find(o.file), std::string::npos) << msg;
  EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;

  // Once the folder exists, the next row writes the header too, and the
  // missed evaluation is still due.
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  rec.record(env.get(), make_row(70, 1, 2), zero_snapshot);
  const auto t = table(o.file);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0], kHeader);
  EXPECT_EQ(t[1][0], "70");
  EXPECT_EQ(t[1][4], "-50");
}

TEST(CurveTest, ResumeRewritesTheFileKeepingRowsUpToTheLoadedStep) {
  auto env = make_env("builtin:point_reach", {});
  CurveOptions o;
  o.eval_every = 25;
  o.eval_episodes = 2;
  const std::vector<std::string> cols = {"policy_loss", "approx_kl"};

  // Uninterrupted run.
  const std::string full = temp_path("full.csv");
  o.file = full;
  {
    CurveRecorder rec(o, cols);
    for (uint64_t s = 10; s <= 80; s += 10) {
      rec.record(env.get(), make_row(s, s * 0.5, 1), zero_snapshot);
    }
  }

  // Interrupted run: checkpoint after the row at 30, the run goes on to 50
  // before it dies, then a new recorder resumes from the checkpoint.
  o.file = temp_path("resumed.csv");
  LearnerState state;
  {
    CurveRecorder rec(o, cols);
    for (uint64_t s = 10; s <= 50; s += 10) {
      rec.record(env.get(), make_row(s, s * 0.5, 1), zero_snapshot);
      if (s == 30) save_described(rec, &state, "curve.");
    }
  }
  ASSERT_EQ(table(o.file).size(), 6u);
  {
    CurveRecorder rec(o, cols);
    load_described(rec, state, "curve.");
    for (uint64_t s = 40; s <= 80; s += 10) {
      rec.record(env.get(), make_row(s, s * 0.5, 1), zero_snapshot);
    }
  }
  EXPECT_EQ(without_wall(o.file), without_wall(full));
  const auto t = table(o.file);
  ASSERT_EQ(t.size(), 9u);
  for (size_t i = 1; i < t.size(); ++i) EXPECT_EQ(t[i][0], std::to_string(i * 10));
  // Evaluations at the crossings of 25, 50, 75: rows 30, 50, 80.
  for (size_t i = 1; i < t.size(); ++i) {
    const bool evaluated = i == 3 || i == 5 || i == 8;
    EXPECT_EQ(t[i][4].empty(), !evaluated) << "row " << i;
  }
}

TEST(CurveTest, LoadRefusesMissingOrMisSizedEntries) {
  CurveOptions o;
  o.file = temp_path("load.csv");
  CurveRecorder rec(o, {});
  LearnerState good;
  save_described(rec, &good, "c.");
  EXPECT_NO_THROW(load_described(rec, good, "c."));

  std::string msg;
  EXPECT_EQ(code_of([&] { load_described(rec, good, "other."); }, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("other."), std::string::npos) << msg;
  for (auto& kv : good.u64s) {
    LearnerState bad = good;
    bad.u64s[kv.first].push_back(1);
    EXPECT_EQ(code_of([&] { load_described(rec, bad, "c."); }), LFD_E_FORMAT);
  }
  for (auto& kv : good.doubles) {
    LearnerState bad = good;
    bad.doubles[kv.first].clear();
    EXPECT_EQ(code_of([&] { load_described(rec, bad, "c."); }), LFD_E_FORMAT);
  }
}

TEST(CurveTest, WallTimeIsKeptAcrossSaveAndLoad) {
  CurveOptions o;
  o.file = temp_path("wall.csv");
  o.eval_every = 0;
  CurveRecorder rec(o, {});
  auto env = make_env("builtin:point_reach", {});
  // A paused clock does not move.
  CurveRow first;
  first.steps = 1;
  rec.record(env.get(), first, zero_snapshot);
  LearnerState st;
  save_described(rec, &st, "");
  ASSERT_EQ(st.doubles.size(), 1u);
  EXPECT_EQ(st.doubles.begin()->second.at(0), 0.0);
  // A loaded wall time continues.
  st.doubles.begin()->second[0] = 12.5;
  CurveRecorder other(o, {});
  load_described(other, st, "");
  CurveRow r;
  r.steps = 2;
  other.record(env.get(), r, zero_snapshot);
  const auto t = table(o.file);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1][1], "0");
  EXPECT_EQ(t[2][1], "12.5");
  other.resume_clock();
  other.pause_clock();
  LearnerState st2;
  save_described(other, &st2, "");
  EXPECT_GE(st2.doubles.begin()->second.at(0), 12.5);
}

}  // namespace
}  // namespace lfd
