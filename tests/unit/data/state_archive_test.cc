// Tests of the state archive (sdk/data/state_archive.h): one description
// saves and loads every kind of entry, and loading refuses what does not fit.
#include "data/state_archive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "unit/status_of.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

// A component with one entry of every kind, described once.
struct Thing {
  uint64_t steps = 0;
  uint32_t n = 0;
  bool flag = false;
  double loss = 0;
  std::vector<float> fv;
  nn::Vector ev;
  std::vector<double> dv;
  std::vector<uint32_t> uv;
  std::string text;
  nn::Matrix m;
  nn::Mlp net;
  nn::Adam adam;
  Rng rng;
  RunningNormalizer norm;
  uint64_t a = 0, b = 0;
  double c = 0;
  struct Inner {
    uint64_t x = 0;
    void describe(StateArchive& ar) { ar.item("x", x); }
  } inner;

  void describe(StateArchive& ar) {
    ar.item("steps", steps);
    ar.item("n", n);
    ar.item("flag", flag);
    ar.item("loss", loss);
    ar.item("fv", fv, 3);
    ar.item("ev", ev, 2);
    ar.item("dv", dv);
    ar.item("uv", uv);
    ar.item("text", text);
    ar.item("m", m, 2, 3);
    ar.network("net", net);
    ar.adam("adam", adam);
    ar.rng("rng", rng);
    ar.normalizer("norm", norm, 2);
    ar.pack("packed", a, b, c);
    ar.nested("inner.", [&](StateArchive& s) { inner.describe(s); });
  }
};

nn::Mlp small_net(uint64_t seed, uint32_t hidden = 4) {
  nn::MlpSpec spec;
  spec.input_dim = 2;
  spec.hidden = {hidden};
  spec.output_dim = 1;
  Rng r(seed);
  return nn::Mlp(spec, r);
}

Thing filled() {
  Thing t;
  t.steps = 12;
  t.n = 7;
  t.flag = true;
  t.loss = std::numeric_limits<double>::quiet_NaN();
  t.fv = {1, 2, 3};
  t.ev = nn::Vector::Constant(2, 0.5f);
  t.dv = {0.1, 0.2};
  t.uv = {4, 5, 6};
  t.text = "hello";
  t.m = nn::Matrix::Random(2, 3);
  t.net = small_net(1);
  t.adam = nn::Adam(t.net.num_params(), nn::Adam::Options());
  nn::Vector g = nn::Vector::Ones(static_cast<Eigen::Index>(t.net.num_params()));
  t.adam.step(t.net.params(), g);
  t.rng = Rng(9);
  t.rng.normal();  // a spare value in the state
  t.norm = RunningNormalizer(2);
  const float rows[4] = {1, 2, 3, 5};
  t.norm.update(rows, 2);
  t.a = 1;
  t.b = 2;
  t.c = -0.25;
  t.inner.x = 99;
  return t;
}

// A fresh Thing shaped as a learner would build it before loading.
Thing shaped() {
  Thing t;
  t.net = small_net(2);
  t.adam = nn::Adam(t.net.num_params(), nn::Adam::Options());
  return t;
}

LearnerState save(Thing& t) {
  LearnerState st;
  StateArchive ar = StateArchive::saving(&st);
  t.describe(ar);
  return st;
}

void load(Thing& t, const LearnerState& st) {
  StateArchive ar = StateArchive::loading(st, "test");
  t.describe(ar);
  ar.finish();
}

TEST(StateArchiveTest, OneDescriptionSavesAndLoadsEveryKindBitExactly) {
  Thing a = filled();
  const LearnerState st = save(a);
  EXPECT_EQ(st.u64s.at("inner.x"), std::vector<uint64_t>{99});
  EXPECT_EQ(st.u64s.at("packed").size(), 3u);
  ASSERT_EQ(st.networks.size(), 1u);
  EXPECT_EQ(st.networks[0].name, "net");

  Thing b = shaped();
  load(b, st);
  EXPECT_EQ(b.steps, 12u);
  EXPECT_EQ(b.n, 7u);
  EXPECT_TRUE(b.flag);
  EXPECT_TRUE(std::isnan(b.loss));
  EXPECT_EQ(b.fv, a.fv);
  EXPECT_EQ(b.ev, a.ev);
  EXPECT_EQ(b.dv, a.dv);
  EXPECT_EQ(b.uv, a.uv);
  EXPECT_EQ(b.text, "hello");
  EXPECT_EQ(b.m, a.m);
  EXPECT_EQ(b.net.params(), a.net.params());
  EXPECT_EQ(b.adam.m(), a.adam.m());
  EXPECT_EQ(b.adam.v(), a.adam.v());
  EXPECT_EQ(b.adam.t(), 1u);
  EXPECT_EQ(b.norm.state(), a.norm.state());
  EXPECT_EQ(b.a, 1u);
  EXPECT_EQ(b.b, 2u);
  EXPECT_EQ(b.c, -0.25);
  EXPECT_EQ(b.inner.x, 99u);
  // Saving what was loaded gives the same state.
  EXPECT_EQ(save(b).u64s, st.u64s);
  EXPECT_EQ(save(b).floats, st.floats);
  EXPECT_EQ(save(b).doubles, st.doubles);
  EXPECT_EQ(b.rng.normal(), a.rng.normal());  // the spare value came back
}

// Loading `st` into a shaped Thing: the status and the message.
lfd_status load_code(const LearnerState& st, std::string* msg) {
  return code_of(
      [&] {
        Thing t = shaped();
        load(t, st);
      },
      msg);
}

TEST(StateArchiveTest, LoadingRefusesMissingMisSizedAndUndescribedEntries) {
  Thing a = filled();
  const LearnerState good = save(a);
  std::string msg;

  LearnerState st = good;
  st.u64s.erase("steps");
  EXPECT_EQ(load_code(st, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("test checkpoint: lacks the integer entry 'steps'"), std::string::npos) << msg;

  st = good;
  st.floats["fv"].push_back(4);
  EXPECT_EQ(load_code(st, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("'fv' has 4 values, expected 3"), std::string::npos) << msg;

  st = good;
  st.u64s["flag"] = {2};
  EXPECT_EQ(load_code(st, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("flag"), std::string::npos) << msg;

  st = good;
  st.u64s["n"] = {uint64_t{1} << 40};
  EXPECT_EQ(load_code(st, &msg), LFD_E_FORMAT);

  st = good;
  st.strings["stray"] = "x";
  EXPECT_EQ(load_code(st, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("'stray'"), std::string::npos) << msg;

  st = good;
  st.networks.push_back(st.networks[0]);
  st.networks.back().name = "other";
  EXPECT_EQ(load_code(st, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("'other'"), std::string::npos) << msg;

  st = good;
  st.u64s.erase("inner.x");
  EXPECT_EQ(load_code(st, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("'inner.x'"), std::string::npos) << msg;

  st = good;
  st.doubles["norm"] = {1.0};  // not a normalizer state
  EXPECT_EQ(load_code(st, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("norm"), std::string::npos) << msg;

  st = good;
  st.floats["adam_v"][0] = -1.0f;  // Adam's second moment cannot be negative
  EXPECT_EQ(load_code(st, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("adam"), std::string::npos) << msg;
}

TEST(StateArchiveTest, NetworksMustHaveTheArchitectureTheLearnerBuilds) {
  Thing a = filled();
  const LearnerState st = save(a);
  Thing wider;
  wider.net = small_net(3, 8);
  wider.adam = nn::Adam(a.net.num_params(), nn::Adam::Options());
  std::string msg;
  EXPECT_EQ(code_of([&] { load(wider, st); }, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("network 'net' is 2-4-1, the learner's config builds 2-8-1"),
            std::string::npos)
      << msg;
  // An empty network takes the stored one.
  Thing empty = shaped();
  empty.net = nn::Mlp();
  load(empty, st);
  EXPECT_EQ(empty.net.params(), a.net.params());
}

TEST(StateArchiveTest, NestedArchivesShareTheRootsDemonstrations) {
  LearnerState st;
  Dataset ds(1, ActionSpace::box(1));
  Episode ep;
  ep.obs = {0, 1};
  ep.act = {0.5f};
  ep.rew = {1};
  ds.add_episode(ep);
  std::vector<Dataset> demos = {ds};
  {
    StateArchive ar = StateArchive::saving(&st);
    ar.datasets(demos);
    ar.nested("inner.", [&](StateArchive& s) { s.datasets(demos); });
  }
  EXPECT_EQ(st.datasets.size(), 1u);  // written once
  std::vector<Dataset> outer, inner;
  StateArchive ar = StateArchive::loading(st, "test");
  ar.datasets(outer);
  ar.nested("inner.", [&](StateArchive& s) { s.datasets(inner); });
  ar.finish();
  EXPECT_EQ(inner.size(), 1u);
  EXPECT_EQ(outer.size(), 1u);

  // Demonstrations nobody described are refused.
  StateArchive none = StateArchive::loading(st, "test");
  std::string msg;
  EXPECT_EQ(code_of([&] { none.finish(); }, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("demonstrations"), std::string::npos) << msg;
}

}  // namespace
}  // namespace lfd
