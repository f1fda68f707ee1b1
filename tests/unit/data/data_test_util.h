// Shared helpers of the sdk/data unit tests.
#ifndef LFD_TESTS_UNIT_DATA_DATA_TEST_UTIL_H_
#define LFD_TESTS_UNIT_DATA_DATA_TEST_UTIL_H_

#include <dirent.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/dataset.h"
#include "data/policy_snapshot.h"

namespace lfd {
namespace test {

// The names in a directory, without "." and "..".
inline std::vector<std::string> list_dir(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") out.push_back(n);
  }
  closedir(d);
  return out;
}

// Runs f, expects an lfd::Error with `code` whose message contains `part`.
template <typename F>
void expect_error(lfd_status code, const std::string& part, F&& f) {
  try {
    f();
    ADD_FAILURE() << "expected an error with code " << code << " containing '" << part << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
        << "message '" << e.what() << "' lacks '" << part << "'";
  }
}

inline bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

// A fresh empty directory under TMPDIR, removed by the destructor.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/lfd_data_test_XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (mkdtemp(buf.data()) == nullptr) std::abort();
    path_ = buf.data();
  }
  ~TempDir() {
    const std::string cmd = "chmod -R u+w '" + path_ + "' 2>/dev/null; rm -rf '" + path_ + "'";
    if (std::system(cmd.c_str()) != 0) {
    }
  }
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// Deterministic dataset: `episodes` episodes over obs_dim 3, box(2) with
// bounds, levels alternating 0/1, values that are not round numbers.
inline Dataset make_dataset(int episodes, uint32_t steps = 4, bool discrete = false) {
  Dataset ds(
      3, discrete ? ActionSpace::discrete(5) : ActionSpace::box(2, {-1.0f, -2.0f}, {1.0f, 2.0f}));
  ds.fields().push_back({"pos", 0, 2});
  ds.fields().push_back({"goal", 2, 1});
  ds.metadata()["task"] = "unit";
  ds.metadata()["seed"] = "42";
  for (int e = 0; e < episodes; ++e) {
    Episode ep;
    ep.quality_level = e % 2;
    for (uint32_t t = 0; t <= steps; ++t)
      for (int i = 0; i < 3; ++i) ep.obs.push_back(0.1f * static_cast<float>(e + t) - 0.37f * i);
    for (uint32_t t = 0; t < steps; ++t) {
      if (discrete) {
        ep.act.push_back(static_cast<float>((e + t) % 5));
      } else {
        ep.act.push_back(0.3f * static_cast<float>(t) - 0.77f);
        ep.act.push_back(1.0f / 3.0f + static_cast<float>(e));
      }
      ep.rew.push_back(0.01f * static_cast<float>(e * 7 + t) - 0.5f);
    }
    ep.end_flags = e % 3 == 0 ? (LFD_END_TERMINATED | LFD_END_SUCCESS) : LFD_END_TRUNCATED;
    ep.source = "unit test episode " + std::to_string(e);
    ds.add_episode(std::move(ep));
  }
  return ds;
}

inline LayerData make_layer(uint32_t in, uint32_t out, Activation act, bool ln, float seed) {
  LayerData l;
  l.in = in;
  l.out = out;
  l.activation = act;
  l.layer_norm = ln;
  for (uint32_t i = 0; i < in * out; ++i)
    l.weight.push_back(seed * 0.1f * (static_cast<float>(i % 7) - 3.1f));
  for (uint32_t o = 0; o < out; ++o) l.bias.push_back(0.01f * static_cast<float>(o) - seed);
  if (ln) {
    for (uint32_t o = 0; o < out; ++o) l.ln_gain.push_back(1.0f + 0.1f * static_cast<float>(o));
    for (uint32_t o = 0; o < out; ++o) l.ln_bias.push_back(-0.05f * static_cast<float>(o));
  }
  return l;
}

// A valid Gaussian, tanh-squashed policy over obs 3 and box(2) with bounds.
inline PolicySnapshot make_policy() {
  PolicySnapshot p;
  p.algorithm = "bc";
  p.obs_dim = 3;
  p.act_space = ActionSpace::box(2, {-1.0f, -1.0f}, {1.0f, 1.0f});
  p.fields = {{"pos", 0, 2}, {"goal", 2, 1}};
  p.obs_shift = {0.1f, 0.2f, 0.3f};
  p.obs_scale = {2.0f, 2.0f, 0.5f};
  p.obs_clip = 5.0f;
  NetworkData pi;
  pi.name = "pi";
  pi.layers.push_back(make_layer(3, 4, Activation::kTanh, true, 0.7f));
  pi.layers.push_back(make_layer(4, 2, Activation::kIdentity, false, 0.3f));
  p.networks.push_back(pi);
  NetworkData v;
  v.name = "value";
  v.layers.push_back(make_layer(3, 1, Activation::kRelu, false, 0.2f));
  p.networks.push_back(v);
  p.head = HeadKind::kGaussian;
  p.squash = Squash::kTanh;
  p.log_std = {-0.5f, -1.0f};
  p.act_kind = LFD_ACT_MEAN;
  p.metadata["config"] = "hidden=4";
  p.metadata["sdk_version"] = "1.0.0";
  return p;
}

inline void expect_same_network(const NetworkData& a, const NetworkData& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.layers.size(), b.layers.size());
  for (size_t k = 0; k < a.layers.size(); ++k) {
    const LayerData& x = a.layers[k];
    const LayerData& y = b.layers[k];
    EXPECT_EQ(x.in, y.in);
    EXPECT_EQ(x.out, y.out);
    EXPECT_EQ(x.activation, y.activation);
    EXPECT_EQ(x.layer_norm, y.layer_norm);
    EXPECT_TRUE(same_bits(x.weight, y.weight));
    EXPECT_TRUE(same_bits(x.bias, y.bias));
    EXPECT_TRUE(same_bits(x.ln_gain, y.ln_gain));
    EXPECT_TRUE(same_bits(x.ln_bias, y.ln_bias));
  }
}

inline void expect_same_dataset(const Dataset& a, const Dataset& b) {
  EXPECT_EQ(a.obs_dim(), b.obs_dim());
  EXPECT_TRUE(a.action_space().compatible(b.action_space()));
  EXPECT_TRUE(same_bits(a.action_space().low, b.action_space().low));
  EXPECT_TRUE(same_bits(a.action_space().high, b.action_space().high));
  EXPECT_EQ(a.fields(), b.fields());
  EXPECT_TRUE(same_bits(a.obs_low(), b.obs_low()));
  EXPECT_TRUE(same_bits(a.obs_high(), b.obs_high()));
  EXPECT_EQ(a.env(), b.env());
  EXPECT_EQ(a.metadata(), b.metadata());
  ASSERT_EQ(a.episodes().size(), b.episodes().size());
  for (size_t i = 0; i < a.episodes().size(); ++i) {
    const Episode& x = a.episodes()[i];
    const Episode& y = b.episodes()[i];
    EXPECT_EQ(x.quality_level, y.quality_level);
    EXPECT_EQ(x.end_flags, y.end_flags);
    EXPECT_EQ(x.source, y.source);
    EXPECT_TRUE(same_bits(x.obs, y.obs)) << "episode " << i;
    EXPECT_TRUE(same_bits(x.act, y.act)) << "episode " << i;
    EXPECT_TRUE(same_bits(x.rew, y.rew)) << "episode " << i;
  }
}

}  // namespace test
}  // namespace lfd

#endif  // LFD_TESTS_UNIT_DATA_DATA_TEST_UTIL_H_
