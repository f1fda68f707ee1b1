// Tests of the manipulation goal tasks (adapters/mujoco/goal_tasks.cc):
// shapes and named fields, options, reset determinism and the Fetch-style
// goal sampling, the sparse / dense reward, success and end flags recomputed
// from the observation's goals, state get/set, random-policy and scripted-
// controller success rates, and bad actions refused through liblfd.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "adapter_entry.h"
#include "adapter_env.h"
#include "adapter_error.h"
#include "adapter_options.h"
#include "adapter_rng.h"
#include "goal_tasks.h"
#include "lfd/lfd.h"
#include "mujoco/mj_test_util.h"

namespace lfd_mujoco {
namespace {

using lfd_adapter::AdapterEnv;
using lfd_adapter::AdapterError;
using Opts = std::map<std::string, std::string>;

constexpr double kRestZ = 0.425;  // resting cube centre (table top 0.4 + 0.025)
constexpr double kStartX = 1.34, kStartY = 0.75;

std::unique_ptr<AdapterEnv> make(const std::string& task, const Opts& opts = {}) {
  lfd_adapter::Options o;
  for (const auto& kv : opts) o.set(kv.first, kv.second);
  return lfd_adapter::create_task(goal_tasks(), "mujoco", task, o);
}

lfd_status create_error(const std::string& task, const Opts& opts) {
  try {
    make(task, opts);
  } catch (const AdapterError& e) {
    return e.status();
  }
  return LFD_OK;
}

// Owns an lfd_env made from a task through liblfd's callback interface.
struct Handle : lfd_mujoco_test::EnvHandle {
  explicit Handle(const std::string& task, const Opts& opts = {}) : EnvHandle(make(task, opts)) {}
};

// Offset of a named field (fails the test if absent).
uint32_t field(const AdapterEnv& env, const std::string& name) {
  for (const auto& f : env.shape().fields)
    if (f.name == name) return f.offset;
  ADD_FAILURE() << "no field " << name;
  return 0;
}

double goal_distance(const AdapterEnv& env, const std::vector<float>& obs) {
  const uint32_t a = field(env, "achieved_goal"), d = field(env, "desired_goal");
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = static_cast<double>(obs[a + k]) - obs[d + k];
    s += e * e;
  }
  return std::sqrt(s);
}

const char* const kTasks[] = {"reach", "push", "pick_and_place"};

TEST(GoalTasks, ListsTheThreeTasks) {
  const auto tasks = goal_tasks();
  ASSERT_EQ(tasks.size(), 3u);
  for (size_t i = 0; i < tasks.size(); ++i) EXPECT_EQ(tasks[i].name, kTasks[i]);
}

TEST(GoalTasks, ShapesAndFieldsFollowFetch) {
  const std::vector<std::pair<std::string, uint32_t>> reach = {
      {"grip_pos", 3},    {"gripper_state", 2}, {"grip_velp", 3},
      {"gripper_vel", 2}, {"desired_goal", 3},  {"achieved_goal", 3}};
  const std::vector<std::pair<std::string, uint32_t>> object = {
      {"grip_pos", 3},    {"object_pos", 3},   {"object_rel_pos", 3}, {"gripper_state", 2},
      {"object_rot", 3},  {"object_velp", 3},  {"object_velr", 3},    {"grip_velp", 3},
      {"gripper_vel", 2}, {"desired_goal", 3}, {"achieved_goal", 3}};
  for (const char* task : kTasks) {
    SCOPED_TRACE(task);
    auto env = make(task);
    const auto& s = env->shape();
    const bool has_object = std::string(task) != "reach";
    const auto& want = has_object ? object : reach;
    EXPECT_EQ(s.name, std::string("mujoco:") + task);
    EXPECT_EQ(s.obs_dim, has_object ? 31u : 16u);
    EXPECT_EQ(s.act_dim, 4u);
    EXPECT_EQ(s.low, std::vector<float>(4, -1.0f));
    EXPECT_EQ(s.high, std::vector<float>(4, 1.0f));
    EXPECT_EQ(s.horizon, 50u);
    EXPECT_TRUE(s.has_expert);
    // time, qpos (3 slides + 2 fingers [+ 7 free]), qvel (5 [+ 6]), one
    // mocap (3 + 4), goal (3) and step counter (1).
    EXPECT_EQ(s.state_dim, has_object ? 1u + 12 + 11 + 7 + 4 : 1u + 5 + 5 + 7 + 4);
    ASSERT_EQ(s.fields.size(), want.size());
    uint32_t at = 0;
    for (size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(s.fields[i].name, want[i].first);
      EXPECT_EQ(s.fields[i].size, want[i].second);
      EXPECT_EQ(s.fields[i].offset, at);
      at += want[i].second;
    }
    EXPECT_EQ(at, s.obs_dim);
  }
}

TEST(GoalTasks, OptionsAreReadAndChecked) {
  EXPECT_EQ(make("push", {{"horizon", "7"}})->shape().horizon, 7u);
  EXPECT_EQ(create_error("push", {{"reward", "shaped"}}), LFD_E_CONFIG);
  EXPECT_EQ(create_error("push", {{"distance_threshold", "-1"}}), LFD_E_CONFIG);
  EXPECT_EQ(create_error("push", {{"horizon", "0"}}), LFD_E_CONFIG);
  EXPECT_EQ(create_error("reach", {{"obj_range", "0.1"}}), LFD_E_CONFIG);  // no object
  EXPECT_EQ(create_error("pick_and_place", {{"bogus", "1"}}), LFD_E_CONFIG);
  EXPECT_EQ(create_error("pick_and_place", {{"end_on_success", "true"},
                                            {"reward", "dense"},
                                            {"distance_threshold", "0.02"},
                                            {"target_range", "0.1"},
                                            {"obj_range", "0.12"}}),
            LFD_OK);
}

TEST(GoalTasks, ResetIsDeterministicPerSeed) {
  for (const char* task : kTasks) {
    SCOPED_TRACE(task);
    auto a = make(task), b = make(task);
    const uint32_t n = a->shape().obs_dim;
    std::vector<float> oa(n), ob(n), oc(n);
    a->reset(42, oa.data());
    // b first runs another episode: reset must not depend on history.
    b->reset(7, ob.data());
    std::vector<float> act = {0.3f, -0.2f, 0.5f, 1.0f};
    float r = 0;
    uint32_t flags = 0;
    for (int i = 0; i < 5; ++i) b->step(act.data(), ob.data(), &r, &flags);
    b->reset(42, ob.data());
    EXPECT_EQ(oa, ob);
    a->reset(43, oc.data());
    EXPECT_NE(oa, oc);
  }
}

// Fetch's sampling: goal around the gripper start (+-target_range), the
// object on the table at least 10 cm from the gripper (xy), push goals on
// the table, pick-and-place goals in the air (up to 0.45 m) half the time.
TEST(GoalTasks, GoalsAndObjectsAreSampledInFetchRanges) {
  const int n = 300;
  for (const char* task : kTasks) {
    SCOPED_TRACE(task);
    auto env = make(task);
    const bool has_object = std::string(task) != "reach";
    const double start_z = std::string(task) == "push" ? kRestZ + 0.1 : kRestZ + 0.2;
    std::vector<float> obs(env->shape().obs_dim);
    const uint32_t g = field(*env, "desired_goal"), p = field(*env, "grip_pos");
    int in_air = 0;
    for (int seed = 0; seed < n; ++seed) {
      env->reset(seed, obs.data());
      EXPECT_NEAR(obs[p + 0], kStartX, 2e-3);
      EXPECT_NEAR(obs[p + 1], kStartY, 2e-3);
      EXPECT_NEAR(obs[p + 2], start_z, 2e-3);
      EXPECT_LE(std::fabs(obs[g + 0] - kStartX), 0.15 + 1e-6);
      EXPECT_LE(std::fabs(obs[g + 1] - kStartY), 0.15 + 1e-6);
      if (!has_object) {
        EXPECT_LE(std::fabs(obs[g + 2] - start_z), 0.15 + 1e-6);
        continue;
      }
      const uint32_t o = field(*env, "object_pos");
      EXPECT_LE(std::fabs(obs[o + 0] - kStartX), 0.15 + 1e-6);
      EXPECT_LE(std::fabs(obs[o + 1] - kStartY), 0.15 + 1e-6);
      EXPECT_GE(std::hypot(obs[o + 0] - kStartX, obs[o + 1] - kStartY), 0.1 - 1e-6);
      EXPECT_NEAR(obs[o + 2], kRestZ, 1e-6);
      EXPECT_GE(obs[g + 2], kRestZ - 1e-6);
      EXPECT_LE(obs[g + 2], kRestZ + 0.45 + 1e-6);
      if (obs[g + 2] > kRestZ + 1e-6) ++in_air;
    }
    if (std::string(task) == "push") {
      EXPECT_EQ(in_air, 0);
    }
    if (std::string(task) == "pick_and_place") {
      EXPECT_GT(in_air, n * 0.4);
      EXPECT_LT(in_air, n * 0.6);
    }
  }
}

// Runs the expert (with a little seeded noise so that episodes both succeed
// and fail along the way) and checks every step's reward, flags and
// achieved goal against values recomputed from the observation.
void check_reward_and_flags(const std::string& task, const Opts& opts, bool dense,
                            bool end_on_success, double threshold) {
  auto env = make(task, opts);
  const uint32_t n = env->shape().obs_dim;
  const uint32_t horizon = env->shape().horizon;
  const bool has_object = task != "reach";
  std::vector<float> obs(n), act(4);
  lfd_adapter::Rng noise(5);
  int successes = 0, steps_in_success = 0, steps_out = 0;
  for (int seed = 0; seed < 6; ++seed) {
    env->reset(100 + seed, obs.data());
    for (uint32_t t = 1; t <= horizon; ++t) {
      env->expert_act(obs.data(), act.data());
      for (float& a : act) a += static_cast<float>(0.15 * noise.normal());
      for (float& a : act) a = std::fmax(-1.0f, std::fmin(1.0f, a));
      float r = 0;
      uint32_t flags = 0;
      env->step(act.data(), obs.data(), &r, &flags);
      const uint32_t ach = field(*env, "achieved_goal");
      const uint32_t src = field(*env, has_object ? "object_pos" : "grip_pos");
      for (int k = 0; k < 3; ++k) EXPECT_EQ(obs[ach + k], obs[src + k]);
      if (has_object) {
        const uint32_t rel = field(*env, "object_rel_pos"), g = field(*env, "grip_pos");
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(obs[rel + k], obs[src + k] - obs[g + k], 1e-5);
      }
      const double d = goal_distance(*env, obs);
      if (std::fabs(d - threshold) < 1e-4) {  // too close to call in float
        if (flags != 0) break;
        continue;
      }
      const bool success = d < threshold;
      (success ? steps_in_success : steps_out)++;
      if (dense) {
        EXPECT_NEAR(r, -d, 1e-5);
      } else {
        EXPECT_EQ(r, success ? 0.0f : -1.0f) << "d=" << d;
      }
      if (end_on_success && success) {
        EXPECT_EQ(flags, LFD_END_TERMINATED | LFD_END_SUCCESS);
        ++successes;
        break;
      }
      if (t < horizon) {
        ASSERT_EQ(flags, 0u) << "t=" << t;
      } else {
        EXPECT_EQ(flags, LFD_END_TRUNCATED | (success ? LFD_END_SUCCESS : 0u));
        successes += success;
      }
    }
  }
  // The trajectory visited both sides of the threshold, and mostly ended well.
  EXPECT_GT(steps_in_success, 0);
  EXPECT_GT(steps_out, 0);
  EXPECT_GE(successes, 3);
}

TEST(GoalTasks, SparseRewardAndFlagsRecomputedFromGoals) {
  for (const char* task : kTasks) {
    SCOPED_TRACE(task);
    check_reward_and_flags(task, {}, false, false, 0.05);
  }
}

TEST(GoalTasks, DenseRewardThresholdAndEndOnSuccess) {
  for (const char* task : kTasks) {
    SCOPED_TRACE(task);
    check_reward_and_flags(task, {{"reward", "dense"}}, true, false, 0.05);
    check_reward_and_flags(task, {{"distance_threshold", "0.03"}, {"end_on_success", "1"}}, false,
                           true, 0.03);
  }
}

TEST(GoalTasks, GetSetStateRestoresGoalAndStepCounter) {
  for (const char* task : kTasks) {
    SCOPED_TRACE(task);
    auto env = make(task, {{"horizon", "12"}});
    const uint32_t n = env->shape().obs_dim;
    std::vector<float> obs(n), o1(n), o2(n), os(n);
    std::vector<double> s(env->shape().state_dim);
    env->reset(9, obs.data());
    float r = 0, r1 = 0, r2 = 0;
    uint32_t flags = 0;
    for (int i = 0; i < 10; ++i) {
      env->expert_act(obs.data(), o1.data());
      env->step(o1.data(), obs.data(), &r, &flags);
    }
    env->get_state(s.data());
    const std::vector<float> at_state = obs;
    const std::vector<float> act = {0.5f, -0.5f, 0.2f, -1.0f};
    env->step(act.data(), o1.data(), &r1, &flags);
    EXPECT_EQ(flags & (LFD_END_TERMINATED | LFD_END_TRUNCATED), 0u);
    env->step(act.data(), o1.data(), &r1, &flags);
    EXPECT_NE(flags & LFD_END_TRUNCATED, 0u);  // step 12 of 12
    // A different episode in between: the state brings back its goal too.
    env->reset(10, os.data());
    env->set_state(s.data(), os.data());
    for (uint32_t i = 0; i < n; ++i) EXPECT_NEAR(os[i], at_state[i], 1e-6) << i;
    env->step(act.data(), o2.data(), &r2, &flags);
    EXPECT_EQ(flags & LFD_END_TRUNCATED, 0u);  // step 11: the counter came back
    env->step(act.data(), o2.data(), &r2, &flags);
    EXPECT_NE(flags & LFD_END_TRUNCATED, 0u);
    for (uint32_t i = 0; i < n; ++i) EXPECT_NEAR(o1[i], o2[i], 1e-4) << i;
    EXPECT_NEAR(r1, r2, 1e-3);
  }
}

double success_rate(const std::string& task, bool expert, int episodes) {
  auto env = make(task);
  std::vector<float> obs(env->shape().obs_dim), act(4);
  lfd_adapter::Rng rng(2024);
  int wins = 0;
  for (int e = 0; e < episodes; ++e) {
    env->reset(1000 + e, obs.data());
    uint32_t flags = 0;
    while (flags == 0) {
      if (expert) {
        env->expert_act(obs.data(), act.data());
      } else {
        for (float& a : act) a = static_cast<float>(rng.uniform(-1.0, 1.0));
      }
      float r = 0;
      env->step(act.data(), obs.data(), &r, &flags);
    }
    wins += (flags & LFD_END_SUCCESS) != 0;
  }
  return static_cast<double>(wins) / episodes;
}

// Random actions rarely succeed (measured over 1000 episodes: reach 0.8%,
// push 4.6% -- the object starting near the goal --, pick_and_place 2.4%).
TEST(GoalTasks, RandomPolicyRarelySucceeds) {
  EXPECT_LE(success_rate("reach", false, 25), 0.1);
  EXPECT_LE(success_rate("push", false, 25), 0.2);
  EXPECT_LE(success_rate("pick_and_place", false, 25), 0.15);
}

// The scripted controllers (100% over 500 seeds each, see
// docs/envs/mujoco_goal.md and bench/mujoco_goal_experts.cc).
TEST(GoalTasks, ScriptedControllersSolveTheTasks) {
  EXPECT_EQ(success_rate("reach", true, 20), 1.0);
  EXPECT_GE(success_rate("push", true, 20), 0.9);
  EXPECT_GE(success_rate("pick_and_place", true, 20), 0.9);
}

TEST(GoalTasks, ExpertIsAFunctionOfTheObservation) {
  auto a = make("pick_and_place"), b = make("pick_and_place");
  std::vector<float> obs(31), other(31), act1(4), act2(4);
  a->reset(3, obs.data());
  b->reset(4, other.data());
  a->expert_act(obs.data(), act1.data());
  b->expert_act(obs.data(), act2.data());  // b's own state plays no part
  EXPECT_EQ(act1, act2);
  for (float v : act1) {
    EXPECT_GE(v, -1.0f);
    EXPECT_LE(v, 1.0f);
  }
}

TEST(GoalTasks, BadActionsAreRefusedThroughLiblfd) {
  Handle h("push"), fresh("push"), a("push"), b("push");
  lfd_mujoco_test::expect_liblfd_action_rules(h.env, fresh.env, a.env, b.env, 31,
                                              {0.1f, -0.2f, 0.3f, 0.0f}, {5, -5, 3, -9},
                                              {1, -1, 1, -1});
  // A NaN reaching the task directly (not through liblfd) is refused too.
  auto env = make("reach");
  const std::vector<float> nan_act = {0.1f, std::numeric_limits<float>::quiet_NaN(), 0, 0};
  float r = 0;
  uint32_t flags = 0;
  std::vector<float> o(16);
  env->reset(1, o.data());
  EXPECT_THROW(env->step(nan_act.data(), o.data(), &r, &flags), AdapterError);
}

// Through the adapter loader, once liblfd_mujoco exports its entry.
TEST(GoalTasks, CreatedBySpecThroughLfdEnvCreate) {
  lfd_env* env = nullptr;
  const lfd_status rc = lfd_env_create("mujoco:push?horizon=20", nullptr, &env);
  ASSERT_EQ(rc, LFD_OK) << lfd_last_error();
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  EXPECT_EQ(std::string(info.name).rfind("mujoco:push", 0), 0u) << info.name;
  EXPECT_EQ(info.obs_dim, 31u);
  EXPECT_EQ(info.act_dim, 4u);
  EXPECT_EQ(info.horizon, 20u);
  EXPECT_EQ(info.has_expert, 1u);
  EXPECT_EQ(info.num_fields, 11u);
  char name[LFD_NAME_MAX];
  uint32_t off = 0, size = 0;
  ASSERT_EQ(lfd_env_field(env, 9, name, &off, &size), LFD_OK);
  EXPECT_EQ(std::string(name), "desired_goal");
  EXPECT_EQ(off, 25u);
  EXPECT_EQ(size, 3u);
  std::vector<float> obs(31), act(4);
  ASSERT_EQ(lfd_env_reset(env, 1, obs.data()), LFD_OK);
  ASSERT_EQ(lfd_env_expert_act(env, obs.data(), act.data()), LFD_OK);
  float r = 0;
  uint32_t flags = 0;
  ASSERT_EQ(lfd_env_step(env, act.data(), obs.data(), &r, &flags), LFD_OK);
  const float nan_act[4] = {0, 0, std::numeric_limits<float>::quiet_NaN(), 0};
  EXPECT_EQ(lfd_env_step(env, nan_act, obs.data(), &r, &flags), LFD_E_NUMERIC);
  lfd_env_destroy(env);
  EXPECT_EQ(lfd_env_create("mujoco:push?reward=bogus", nullptr, &env), LFD_E_CONFIG);
}

}  // namespace
}  // namespace lfd_mujoco
