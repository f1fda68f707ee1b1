// Shared pieces of the MuJoCo adapter tests: a small cart-pole model, a
// mapping over it, temp-file helpers, an lfd_env wrapper for task objects,
// and the action rules every adapter env must show through liblfd.
#ifndef LFD_TESTS_MUJOCO_MJ_TEST_UTIL_H_
#define LFD_TESTS_MUJOCO_MJ_TEST_UTIL_H_

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "adapter_env.h"
#include "lfd/lfd.h"

namespace lfd_mujoco_test {

// A cart on a rail with a pole; a fixed target sphere; one limited motor.
constexpr const char* kCartXml = R"(<mujoco model="cart">
  <option timestep="0.01"/>
  <worldbody>
    <body name="cart" pos="0 0 0.5">
      <joint name="slider" type="slide" axis="1 0 0" range="-5 5" limited="true" damping="0.1"/>
      <geom name="cart_geom" type="box" size="0.2 0.1 0.1" mass="1" contype="0" conaffinity="0"/>
      <site name="cart_site" pos="0 0 0"/>
      <body name="pole" pos="0 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0" damping="0.01"/>
        <geom name="pole_geom" type="capsule" fromto="0 0 0 0 0 0.6" size="0.04" mass="0.1"
              contype="0" conaffinity="0"/>
        <site name="tip" pos="0 0 0.6"/>
      </body>
    </body>
    <body name="target" pos="1 0 1.1">
      <geom type="sphere" size="0.05" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="push" joint="slider" gear="10" ctrllimited="true" ctrlrange="-1 1"/>
    <motor name="twist" joint="hinge" gear="1"/>
  </actuator>
  <sensor>
    <jointpos name="hinge_pos" joint="hinge"/>
  </sensor>
</mujoco>
)";

// Every kind of line of the grammar.
constexpr const char* kCartMapping = R"(# cart-pole mapping used by the tests
obs cart qpos slider
obs cart qvel slider      # adjacent lines of one field concatenate
obs pole qpos hinge
obs pole_vel qvel hinge
obs tip pos site:tip xz
obs rel relpos site:tip body:target
obs sens sensor hinge_pos
action push
reward 1 alive
reward -0.1 ctrl_sq
reward 2 velocity body:cart x
reward -1 distance site:tip body:target
reward 5 when distance site:tip body:target below 0.1
terminate pos site:tip z below 0.7
success distance site:tip body:target below 0.05
horizon 200
frame_skip 2
)";

// Writes text to a fresh temp file and returns its path (".xml").
inline std::string write_temp(const std::string& text, const char* suffix = ".xml") {
  std::string path = std::string(::testing::TempDir()) + "lfd_mj_XXXXXX" + suffix;
  std::string buf = path;
  const int fd = mkstemps(&buf[0], static_cast<int>(std::string(suffix).size()));
  if (fd < 0) return "";
  close(fd);
  std::ofstream(buf) << text;
  return buf;
}

// Loads an MJCF text (unguarded, as a host would); NULL on error.
inline mjModel* load_text(const std::string& xml, char* err = nullptr, int err_size = 0) {
  const std::string path = write_temp(xml);
  char local[1000];
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err ? err : local,
                          err ? err_size : static_cast<int>(sizeof(local)));
  std::remove(path.c_str());
  return m;
}

// An adapter env wrapped as an lfd_env (public API), destroyed at scope exit.
struct EnvHandle {
  explicit EnvHandle(std::unique_ptr<lfd_adapter::AdapterEnv> e) {
    lfd_adapter::make_env_handle(std::move(e), &env);
  }
  ~EnvHandle() { lfd_env_destroy(env); }
  EnvHandle(const EnvHandle&) = delete;
  EnvHandle& operator=(const EnvHandle&) = delete;
  lfd_env* env = nullptr;
};

// What liblfd guarantees every adapter env: step before reset is LFD_E_STATE;
// NaN, Inf and NULL actions are refused before they reach the task and
// change nothing (afterwards `env` steps exactly like the untouched `fresh`
// with the same seed); out-of-range actions are clipped (`big` steps like
// `unit`, its clipped value, on two more fresh envs a and b).
inline void expect_liblfd_action_rules(lfd_env* env, lfd_env* fresh, lfd_env* a, lfd_env* b,
                                       uint32_t obs_dim, const std::vector<float>& act,
                                       const std::vector<float>& big,
                                       const std::vector<float>& unit) {
  std::vector<float> obs(obs_dim), obs2(obs_dim);
  float r = 0, r2 = 0;
  uint32_t flags = 0;
  EXPECT_EQ(lfd_env_step(env, act.data(), obs.data(), &r, &flags), LFD_E_STATE);
  ASSERT_EQ(lfd_env_reset(env, 3, obs.data()), LFD_OK);
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    std::vector<float> bad_act = act;
    bad_act[act.size() / 2] = bad;
    EXPECT_EQ(lfd_env_step(env, bad_act.data(), obs.data(), &r, &flags), LFD_E_NUMERIC);
  }
  EXPECT_EQ(lfd_env_step(env, nullptr, obs.data(), &r, &flags), LFD_E_INVALID_ARGUMENT);
  ASSERT_EQ(lfd_env_step(env, act.data(), obs.data(), &r, &flags), LFD_OK) << lfd_last_error();
  ASSERT_EQ(lfd_env_reset(fresh, 3, obs2.data()), LFD_OK);
  ASSERT_EQ(lfd_env_step(fresh, act.data(), obs2.data(), &r2, &flags), LFD_OK);
  EXPECT_EQ(obs, obs2);
  EXPECT_EQ(r, r2);
  ASSERT_EQ(lfd_env_reset(a, 5, obs.data()), LFD_OK);
  ASSERT_EQ(lfd_env_reset(b, 5, obs2.data()), LFD_OK);
  ASSERT_EQ(lfd_env_step(a, big.data(), obs.data(), &r, &flags), LFD_OK);
  ASSERT_EQ(lfd_env_step(b, unit.data(), obs2.data(), &r2, &flags), LFD_OK);
  EXPECT_EQ(obs, obs2);
  EXPECT_EQ(r, r2);
}

}  // namespace lfd_mujoco_test

#endif  // LFD_TESTS_MUJOCO_MJ_TEST_UTIL_H_
