// Helpers shared by the C API tests.
#ifndef LFD_TESTS_CAPI_CAPI_TEST_UTIL_H_
#define LFD_TESTS_CAPI_CAPI_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

#include "lfd/lfd.h"

#define ASSERT_LFD_OK(expr) ASSERT_EQ((expr), LFD_OK) << lfd_last_error()
#define EXPECT_LFD_OK(expr) EXPECT_EQ((expr), LFD_OK) << lfd_last_error()
// Checks the status and that the message names `needle`.
#define EXPECT_LFD_ERR(expr, code, needle)                                          \
  do {                                                                               \
    lfd_status s_ = (expr);                                                          \
    EXPECT_EQ(s_, code) << lfd_status_name(s_) << ": " << lfd_last_error();          \
    EXPECT_NE(std::string(lfd_last_error()).find(needle), std::string::npos)         \
        << "message: " << lfd_last_error();                                          \
  } while (0)

namespace lfd_test {

// A temporary directory removed at scope exit.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/lfd_test_XXXXXX";
    const char* d = mkdtemp(tmpl);
    path_ = d ? d : "/tmp";
  }
  ~TempDir() {
    std::string cmd = "rm -rf '" + path_ + "'";
    if (std::system(cmd.c_str()) != 0) {
    }
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Host callbacks of a box env with `name`, `reset` and `step`, actions in
// [-1, 1] when `bounded` (act_dim <= 4 then), every other member zero: the
// tests add what they need (a destroy, an expert, state calls).
inline lfd_env_callbacks box_env_callbacks(
    uint32_t obs_dim, uint32_t act_dim, uint32_t horizon, bool bounded, const char* name,
    int32_t (*reset)(uint64_t, float*, void*),
    int32_t (*step)(const float*, float*, float*, uint32_t*, void*)) {
  static const float kLow[4] = {-1, -1, -1, -1}, kHigh[4] = {1, 1, 1, 1};
  lfd_env_callbacks cb;
  std::memset(&cb, 0, sizeof cb);
  cb.struct_size = sizeof cb;
  cb.obs_dim = obs_dim;
  cb.act_dim = act_dim;
  cb.action_kind = LFD_SPACE_BOX;
  cb.horizon = horizon;
  if (bounded) {
    EXPECT_LE(act_dim, 4u);
    cb.action_low = kLow;
    cb.action_high = kHigh;
  }
  cb.name = name;
  cb.reset = reset;
  cb.step = step;
  return cb;
}

// A dataset with a few expert episodes of builtin:point_reach.
inline lfd_dataset* point_reach_demos(uint32_t episodes, float noise = 0.0f, int32_t level = 0) {
  lfd_env* env = nullptr;
  if (lfd_env_create("builtin:point_reach", nullptr, &env) != LFD_OK) return nullptr;
  lfd_dataset* ds = nullptr;
  lfd_dataset_create(6, 2, &ds);
  lfd_record_options opt = LFD_RECORD_OPTIONS_INIT;
  opt.episodes = episodes;
  opt.noise = noise;
  opt.quality_level = level;
  lfd_record(env, nullptr, &opt, ds, nullptr, nullptr);
  lfd_env_destroy(env);
  return ds;
}

inline lfd_policy* train_bc(const lfd_dataset* ds, uint64_t steps, const char* config = "") {
  lfd_config* cfg = nullptr;
  lfd_config_create(&cfg);
  lfd_config_parse(cfg, config);
  lfd_learner* l = nullptr;
  if (lfd_learner_create("bc", cfg, &l) != LFD_OK) return nullptr;
  lfd_learner_add_demonstrations(l, ds);
  lfd_learner_train(l, steps, nullptr, nullptr);
  lfd_policy* p = nullptr;
  lfd_learner_export_policy(l, &p);
  lfd_learner_destroy(l);
  lfd_config_destroy(cfg);
  return p;
}

inline std::vector<unsigned char> read_all(const std::string& path) {
  std::vector<unsigned char> out;
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return out;
  unsigned char buf[65536];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.insert(out.end(), buf, buf + n);
  std::fclose(f);
  return out;
}

}  // namespace lfd_test

#endif  // LFD_TESTS_CAPI_CAPI_TEST_UTIL_H_
