// Tests of the locomotion tasks (adapters/mujoco/locomotion.cc): shapes and
// options, reset determinism, the v4 rewards and termination recomputed on a
// raw MuJoCo replica of each episode, the reward variants, random- and
// zero-policy return ranges, and bad actions refused through liblfd.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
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
#include "lfd/lfd.h"
#include "mj_env.h"
#include "mj_tasks.h"
#include "mujoco/mj_test_util.h"

namespace lfd_mujoco {
namespace {

using lfd_adapter::AdapterEnv;
using lfd_adapter::AdapterError;
using Opts = std::map<std::string, std::string>;

std::unique_ptr<AdapterEnv> make(const std::string& task, const Opts& opts = {}) {
  lfd_adapter::Options o;
  for (const auto& kv : opts) o.set(kv.first, kv.second);
  return lfd_adapter::create_task(locomotion_tasks(), "mujoco", task, o);
}

// Owns an lfd_env made from a task through liblfd's callback interface.
struct Handle : lfd_mujoco_test::EnvHandle {
  explicit Handle(const std::string& task, const Opts& opts = {}) : EnvHandle(make(task, opts)) {}
};

lfd_status config_error(const std::string& task, const Opts& opts) {
  try {
    make(task, opts);
  } catch (const AdapterError& e) {
    return e.status();
  }
  return LFD_OK;
}

struct TaskFacts {
  const char* task;
  const char* model;
  uint32_t obs_dim, act_dim;
  int frame_skip;
  double timestep;
  std::vector<std::string> fields;
  uint32_t extra_state;
};

const std::vector<TaskFacts>& all_tasks() {
  static const std::vector<TaskFacts> t = {
      {"hopper", "hopper.xml", 11, 3, 4, 0.002, {"qpos", "qvel"}, 2},
      {"walker2d", "walker2d.xml", 17, 6, 4, 0.002, {"qpos", "qvel"}, 2},
      {"halfcheetah", "half_cheetah.xml", 17, 6, 5, 0.01, {"qpos", "qvel"}, 2},
      {"ant", "ant.xml", 27, 8, 5, 0.01, {"qpos", "qvel"}, 2},
      {"inverted_double_pendulum",
       "inverted_double_pendulum.xml",
       11,
       1,
       5,
       0.01,
       {"cart_x", "sin_angles", "cos_angles", "qvel", "qfrc_constraint"},
       0},
  };
  return t;
}

// A raw MuJoCo copy of an episode: the same model, started from the env's
// reset state, stepped with the same controls. The test computes the v4
// reward terms from it with its own code.
class Replica {
 public:
  explicit Replica(const TaskFacts& f) : fs_(f.frame_skip) {
    m_ = load_embedded_model(f.model);
    d_ = mj_makeData(m_);
  }
  ~Replica() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  Replica(const Replica&) = delete;
  Replica& operator=(const Replica&) = delete;

  // state: time, qpos, qvel (MjEnv's layout; these models have no act/mocap).
  void start(const std::vector<double>& state) {
    mj_resetData(m_, d_);
    d_->time = state[0];
    for (int i = 0; i < m_->nq; ++i) d_->qpos[i] = state[1 + i];
    for (int i = 0; i < m_->nv; ++i) d_->qvel[i] = state[1 + m_->nq + i];
    mj_forward(m_, d_);
  }
  void step(const std::vector<float>& act) {
    for (int i = 0; i < m_->nu; ++i) d_->ctrl[i] = act[i];
    for (int k = 0; k < fs_; ++k) mj_step(m_, d_);
  }
  double dt() const { return m_->opt.timestep * fs_; }

  mjModel* m_;
  mjData* d_;
  int fs_;
};

std::vector<double> get_state(AdapterEnv& env) {
  std::vector<double> s(env.shape().state_dim);
  env.get_state(s.data());
  return s;
}

double clip(double v, double c) { return std::min(c, std::max(-c, v)); }
double sumsq(const std::vector<float>& a) {
  double s = 0;
  for (float x : a) s += static_cast<double>(x) * x;
  return s;
}

// The v4 definitions, written out independently of locomotion.cc.
struct Expected {
  double reward;
  bool healthy;
};

Expected v4_reward(const std::string& task, const Replica& r, double x_before, double x_after,
                   const std::vector<float>& act, bool terminate) {
  const double* q = r.d_->qpos;
  const double* v = r.d_->qvel;
  const double vel = (x_after - x_before) / r.dt();
  if (task == "hopper") {
    bool ok = q[1] > 0.7 && std::fabs(q[2]) < 0.2;
    for (int i = 2; i < r.m_->nq; ++i) ok = ok && std::fabs(q[i]) < 100;
    for (int i = 0; i < r.m_->nv; ++i) ok = ok && std::fabs(v[i]) < 100;
    return {vel + ((ok || terminate) ? 1.0 : 0.0) - 1e-3 * sumsq(act), ok};
  }
  if (task == "walker2d") {
    const bool ok = q[1] > 0.8 && q[1] < 2.0 && q[2] > -1.0 && q[2] < 1.0;
    return {vel + ((ok || terminate) ? 1.0 : 0.0) - 1e-3 * sumsq(act), ok};
  }
  if (task == "halfcheetah") return {vel - 0.1 * sumsq(act), true};
  // ant
  const bool ok = q[2] >= 0.2 && q[2] <= 1.0;
  return {vel + ((ok || terminate) ? 1.0 : 0.0) - 0.5 * sumsq(act), ok};
}

// The x the v4 forward reward uses: qpos[0], or ant's torso body frame.
double v4_x(const std::string& task, const Replica& r) {
  if (task == "ant") return r.d_->xpos[3 * mj_name2id(r.m_, mjOBJ_BODY, "torso")];
  return r.d_->qpos[0];
}

std::vector<float> scripted_action(uint32_t act_dim, int t) {
  std::vector<float> a(act_dim);
  for (uint32_t i = 0; i < act_dim; ++i)
    a[i] = static_cast<float>(0.9 * std::sin(0.35 * t + 1.3 * i));
  return a;
}

// ---------------------------------------------------------------------------

TEST(Locomotion, ListsTheFiveTasks) {
  std::vector<std::string> names;
  for (const auto& t : locomotion_tasks()) names.push_back(t.name);
  EXPECT_EQ(names, (std::vector<std::string>{"hopper", "walker2d", "halfcheetah", "ant",
                                             "inverted_double_pendulum"}));
}

TEST(Locomotion, ShapesMatchGymnasiumV4) {
  for (const TaskFacts& f : all_tasks()) {
    SCOPED_TRACE(f.task);
    auto env = make(f.task);
    const auto& s = env->shape();
    EXPECT_EQ(s.name, std::string("mujoco:") + f.task);
    EXPECT_EQ(s.obs_dim, f.obs_dim);
    EXPECT_EQ(s.act_dim, f.act_dim);
    EXPECT_EQ(s.horizon, 1000u);
    EXPECT_FALSE(s.has_expert);
    ASSERT_EQ(s.low.size(), f.act_dim);
    for (uint32_t i = 0; i < f.act_dim; ++i) {
      EXPECT_EQ(s.low[i], -1.0f);
      EXPECT_EQ(s.high[i], 1.0f);
    }
    Replica r(f);
    EXPECT_DOUBLE_EQ(r.m_->opt.timestep, f.timestep);
    EXPECT_EQ(s.state_dim, static_cast<uint32_t>(1 + r.m_->nq + r.m_->nv) + f.extra_state);
    ASSERT_EQ(s.fields.size(), f.fields.size());
    uint32_t offset = 0;
    for (size_t i = 0; i < f.fields.size(); ++i) {
      EXPECT_EQ(s.fields[i].name, f.fields[i]);
      EXPECT_EQ(s.fields[i].offset, offset);  // contiguous, in order
      offset += s.fields[i].size;
    }
    EXPECT_EQ(offset, f.obs_dim);
  }
}

TEST(Locomotion, WalkerFieldSizes) {
  const std::map<std::string, std::pair<uint32_t, uint32_t>> sizes = {
      {"hopper", {5, 6}}, {"walker2d", {8, 9}}, {"halfcheetah", {8, 9}}, {"ant", {13, 14}}};
  for (const auto& kv : sizes) {
    auto env = make(kv.first);
    EXPECT_EQ(env->shape().fields[0].size, kv.second.first) << kv.first;
    EXPECT_EQ(env->shape().fields[1].size, kv.second.second) << kv.first;
  }
}

// Model facts of the v4 models (masses from the v4 XML files loaded in
// MuJoCo 2.2.2; gears, integrators, joint limits from the v4 sources).
TEST(Locomotion, ModelsHaveTheV4Facts) {
  struct Facts {
    const char* model;
    int nbody, nq, nv;
    double total_mass;
    int integrator;
    std::vector<double> gears;
  };
  const Facts facts[] = {
      {"hopper.xml", 5, 6, 6, 15.820013406, mjINT_RK4, {200, 200, 200}},
      {"walker2d.xml", 8, 9, 9, 23.677136633, mjINT_RK4, {100, 100, 100, 100, 100, 100}},
      {"half_cheetah.xml", 8, 9, 9, 14.0, mjINT_EULER, {120, 90, 60, 120, 60, 30}},
      {"ant.xml", 14, 15, 14, 0.910880083, mjINT_RK4, {150, 150, 150, 150, 150, 150, 150, 150}},
      {"inverted_double_pendulum.xml", 4, 3, 3, 18.869452675, mjINT_RK4, {500}},
  };
  for (const Facts& f : facts) {
    SCOPED_TRACE(f.model);
    mjModel* m = load_embedded_model(f.model);
    EXPECT_EQ(m->nbody, f.nbody);
    EXPECT_EQ(m->nq, f.nq);
    EXPECT_EQ(m->nv, f.nv);
    double mass = 0;
    for (int i = 0; i < m->nbody; ++i) mass += m->body_mass[i];
    EXPECT_NEAR(mass, f.total_mass, 1e-8);
    EXPECT_EQ(m->opt.integrator, f.integrator);
    ASSERT_EQ(m->nu, static_cast<int>(f.gears.size()));
    for (int i = 0; i < m->nu; ++i) {
      EXPECT_EQ(m->actuator_gear[6 * i], f.gears[i]);
      EXPECT_EQ(m->actuator_ctrlrange[2 * i], -1.0);
      EXPECT_EQ(m->actuator_ctrlrange[2 * i + 1], 1.0);
      EXPECT_TRUE(m->actuator_ctrllimited[i]);
    }
    mj_deleteModel(m);
  }
  // Joint limits (radians) of the actuated joints of hopper and ant.
  const double deg = M_PI / 180;
  mjModel* h = load_embedded_model("hopper.xml");
  const double hopper_ranges[3][2] = {{-150, 0}, {-150, 0}, {-45, 45}};
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(h->jnt_range[2 * (3 + j)], hopper_ranges[j][0] * deg, 1e-12);
    EXPECT_NEAR(h->jnt_range[2 * (3 + j) + 1], hopper_ranges[j][1] * deg, 1e-12);
  }
  mj_deleteModel(h);
  mjModel* a = load_embedded_model("ant.xml");
  for (int leg = 0; leg < 4; ++leg) {
    const int hip = 1 + 2 * leg, ankle = 2 + 2 * leg;  // joint 0 is the free joint
    EXPECT_NEAR(a->jnt_range[2 * hip], -30 * deg, 1e-12);
    EXPECT_NEAR(std::fabs(a->jnt_range[2 * ankle]), leg == 0 || leg == 3 ? 30 * deg : 70 * deg,
                1e-12);
  }
  mj_deleteModel(a);
}

TEST(Locomotion, AntContactForcesExtendTheObservation) {
  auto env = make("ant", {{"contact_forces", "true"}});
  const auto& s = env->shape();
  EXPECT_EQ(s.obs_dim, 111u);
  ASSERT_EQ(s.fields.size(), 3u);
  EXPECT_EQ(s.fields[2].name, "cfrc_ext");
  EXPECT_EQ(s.fields[2].offset, 27u);
  EXPECT_EQ(s.fields[2].size, 84u);
}

TEST(Locomotion, PublicInfoThroughLiblfd) {
  Handle h("walker2d");
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(h.env, &info), LFD_OK) << lfd_last_error();
  EXPECT_STREQ(info.name, "mujoco:walker2d");
  EXPECT_EQ(info.obs_dim, 17u);
  EXPECT_EQ(info.act_dim, 6u);
  EXPECT_EQ(info.horizon, 1000u);
  EXPECT_EQ(info.num_fields, 2u);
  char name[LFD_NAME_MAX];
  uint32_t off = 0, size = 0;
  ASSERT_EQ(lfd_env_field(h.env, 1, name, &off, &size), LFD_OK);
  EXPECT_STREQ(name, "qvel");
  EXPECT_EQ(off, 8u);
  EXPECT_EQ(size, 9u);
}

TEST(Locomotion, OptionsAreDescribedAndChecked) {
  lfd_adapter::Options o;
  lfd_adapter::create_task(locomotion_tasks(), "mujoco", "ant", o);
  const std::string d = o.describe();
  for (const char* key : {"reward=dense", "unit=1", "horizon=1000", "terminate_when_unhealthy=true",
                          "reset_noise_scale=0.1", "ctrl_cost_weight=0.5", "healthy_reward=1",
                          "contact_forces=false", "contact_cost_weight=0.0005"})
    EXPECT_NE(d.find(key), std::string::npos) << key << " not in: " << d;
  lfd_adapter::Options p;
  lfd_adapter::create_task(locomotion_tasks(), "mujoco", "inverted_double_pendulum", p);
  EXPECT_NE(p.describe().find("height=1.068"), std::string::npos) << p.describe();

  EXPECT_EQ(config_error("hopper", {{"reward", "sparse_height"}}), LFD_E_CONFIG);
  EXPECT_EQ(config_error("inverted_double_pendulum", {{"reward", "sparse_progress"}}),
            LFD_E_CONFIG);
  EXPECT_EQ(config_error("hopper", {{"unit", "0"}}), LFD_E_CONFIG);
  EXPECT_EQ(config_error("hopper", {{"unit", "abc"}}), LFD_E_CONFIG);
  EXPECT_EQ(config_error("walker2d", {{"horizon", "0"}}), LFD_E_CONFIG);
  EXPECT_EQ(config_error("walker2d", {{"reset_noise_scale", "-1"}}), LFD_E_CONFIG);
  EXPECT_EQ(config_error("ant", {{"contact_forces", "maybe"}}), LFD_E_CONFIG);
  EXPECT_EQ(config_error("halfcheetah", {{"terminate_when_unhealthy", "true"}}), LFD_E_CONFIG);
  EXPECT_EQ(config_error("halfcheetah", {{"contact_forces", "true"}}), LFD_E_CONFIG);
  EXPECT_EQ(config_error("inverted_double_pendulum", {{"height", "2"}}), LFD_E_CONFIG);
  EXPECT_EQ(config_error("hopper", {{"ctrl_cost_weight", "0.01"}}), LFD_OK);
  EXPECT_EQ(make("hopper", {{"horizon", "50"}})->shape().horizon, 50u);
}

TEST(Locomotion, ResetIsDeterministicPerSeed) {
  for (const TaskFacts& f : all_tasks()) {
    SCOPED_TRACE(f.task);
    auto env = make(f.task);
    std::vector<float> a(f.obs_dim), b(f.obs_dim), c(f.obs_dim);
    env->reset(7, a.data());
    env->reset(8, c.data());
    env->reset(7, b.data());
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
  }
}

TEST(Locomotion, ResetNoiseScaleZeroGivesTheNominalState) {
  // hopper: qpos[1:] = (1.25, 0, 0, 0, 0), qvel = 0.
  auto hop = make("hopper", {{"reset_noise_scale", "0"}});
  std::vector<float> o(11);
  hop->reset(3, o.data());
  EXPECT_EQ(o, (std::vector<float>{1.25f, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
  // ant: z 0.75, unit quaternion, joints 0.
  auto ant = make("ant", {{"reset_noise_scale", "0"}});
  std::vector<float> a(27);
  ant->reset(3, a.data());
  EXPECT_EQ(a[0], 0.75f);
  EXPECT_EQ(a[1], 1.0f);
  for (int i = 2; i < 27; ++i) EXPECT_EQ(a[i], 0.0f) << i;
  // The pendulum: cart 0, sin 0, cos 1.
  auto idp = make("inverted_double_pendulum", {{"reset_noise_scale", "0"}});
  std::vector<float> p(11);
  idp->reset(3, p.data());
  EXPECT_EQ(p[0], 0.0f);
  EXPECT_EQ(p[3], 1.0f);
  EXPECT_EQ(p[4], 1.0f);
}

TEST(Locomotion, ResetNoiseHasTheV4Scale) {
  // hopper and walker2d: U(-5e-3, 5e-3) on qpos and qvel.
  for (const char* task : {"hopper", "walker2d"}) {
    auto env = make(task);
    double maxdev = 0;
    std::vector<float> o(env->shape().obs_dim);
    for (uint64_t seed = 0; seed < 20; ++seed) {
      env->reset(seed, o.data());
      const double nominal0 = 1.25;
      maxdev = std::max(maxdev, std::fabs(o[0] - nominal0));
      for (size_t i = 1; i < o.size(); ++i) maxdev = std::max(maxdev, std::fabs(double(o[i])));
    }
    EXPECT_LE(maxdev, 5e-3 + 1e-6) << task;
    EXPECT_GT(maxdev, 3e-3) << task;
  }
  // halfcheetah: qvel ~ N(0, 0.1): some |qvel| beyond the uniform bound 0.1.
  auto ch = make("halfcheetah");
  std::vector<float> o(17);
  double maxq = 0, maxv = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    ch->reset(seed, o.data());
    for (int i = 0; i < 8; ++i) maxq = std::max(maxq, std::fabs(double(o[i])));
    for (int i = 8; i < 17; ++i) maxv = std::max(maxv, std::fabs(double(o[i])));
  }
  EXPECT_LE(maxq, 0.1 + 1e-6);
  EXPECT_GT(maxv, 0.15);
  EXPECT_LT(maxv, 0.6);
}

// Steps every walker with scripted actions and checks reward, termination
// and observation against the replica and the v4 formulas.
void check_walker_against_replica(const TaskFacts& f, bool terminate, int steps) {
  SCOPED_TRACE(std::string(f.task) + (terminate ? "" : " no-terminate"));
  Opts opts;
  if (std::string(f.task) != "halfcheetah")
    opts["terminate_when_unhealthy"] = terminate ? "true" : "false";
  auto env = make(f.task, opts);
  Replica r(f);
  std::vector<float> obs(f.obs_dim);
  env->reset(11, obs.data());
  r.start(get_state(*env));
  int terminated_at = -1;
  for (int t = 0; t < steps; ++t) {
    const std::vector<float> a = scripted_action(f.act_dim, t);
    const double x0 = v4_x(f.task, r);
    r.step(a);
    const double x1 = v4_x(f.task, r);
    float reward = 0;
    uint32_t flags = 0;
    env->step(a.data(), obs.data(), &reward, &flags);
    ASSERT_EQ(flags & LFD_END_SIM_FAILURE, 0u);
    const Expected e = v4_reward(f.task, r, x0, x1, a, terminate);
    ASSERT_NEAR(reward, e.reward, 1e-4 * std::max(1.0, std::fabs(e.reward))) << "t=" << t;
    ASSERT_EQ(flags == LFD_END_TERMINATED, terminate && !e.healthy) << "t=" << t;
    // Observation: qpos without the leading position(s), then qvel
    // (clipped to +-10 for hopper and walker2d).
    const int skip = std::string(f.task) == "ant" ? 2 : 1;
    const double vclip = (std::string(f.task) == "hopper" || std::string(f.task) == "walker2d")
                             ? 10.0
                             : std::numeric_limits<double>::infinity();
    size_t k = 0;
    for (int i = skip; i < r.m_->nq; ++i) ASSERT_FLOAT_EQ(obs[k++], float(r.d_->qpos[i]));
    for (int i = 0; i < r.m_->nv; ++i) ASSERT_FLOAT_EQ(obs[k++], float(clip(r.d_->qvel[i], vclip)));
    if (flags != 0) {
      terminated_at = t;
      break;
    }
  }
  if (terminate && std::string(f.task) == "hopper") {
    EXPECT_GE(terminated_at, 0);
  }
}

TEST(Locomotion, DenseRewardAndTerminationMatchV4) {
  for (const TaskFacts& f : all_tasks()) {
    if (std::string(f.task) == "inverted_double_pendulum") continue;
    check_walker_against_replica(f, true, 120);
    if (std::string(f.task) != "halfcheetah") check_walker_against_replica(f, false, 60);
  }
}

// An unhealthy state set by hand terminates, and without termination the
// same step pays exactly the healthy bonus (1) less.
TEST(Locomotion, UnhealthyStatesTerminate) {
  struct Case {
    const char* task;
    int index;  // into the state: 1 + qpos index, or 1 + nq + qvel index
    double value;
  };
  // hopper: pitch 0.5 (> 0.2); rootx velocity 150 (> 100, the state range);
  // walker2d: z 2.5 (> 2), pitch -1.5 (< -1); ant: z 1.5 (> 1). All leave
  // the robot in the air, so the step is gentle.
  for (const Case& c :
       {Case{"hopper", 1 + 2, 0.5}, Case{"hopper", 1 + 6 + 0, 150.0}, Case{"walker2d", 1 + 1, 2.5},
        Case{"walker2d", 1 + 2, -1.5}, Case{"ant", 1 + 2, 1.5}}) {
    SCOPED_TRACE(std::string(c.task) + " state[" + std::to_string(c.index) + "]");
    float rewards[2] = {0, 0};
    for (int terminate = 0; terminate < 2; ++terminate) {
      auto env = make(c.task, {{"terminate_when_unhealthy", terminate ? "true" : "false"}});
      std::vector<float> obs(env->shape().obs_dim);
      env->reset(1, obs.data());
      std::vector<double> s = get_state(*env);
      s[c.index] = c.value;
      env->set_state(s.data(), obs.data());
      std::vector<float> a(env->shape().act_dim, 0.1f);
      uint32_t flags = 0;
      env->step(a.data(), obs.data(), &rewards[terminate], &flags);
      EXPECT_EQ(flags, terminate ? LFD_END_TERMINATED : 0u);
    }
    EXPECT_NEAR(rewards[1] - rewards[0], 1.0, 1e-3);
  }
}

TEST(Locomotion, AntContactForcesAndCostMatchV4) {
  const TaskFacts& f = all_tasks()[3];
  auto env = make("ant", {{"contact_forces", "true"}});
  Replica r(f);
  std::vector<float> obs(111);
  env->reset(5, obs.data());
  for (int i = 27; i < 111; ++i) EXPECT_EQ(obs[i], 0.0f);  // in the air at reset
  r.start(get_state(*env));
  bool any_contact = false;
  for (int t = 0; t < 40; ++t) {
    const std::vector<float> a = scripted_action(8, t);
    const double x0 = v4_x("ant", r);
    r.step(a);
    mj_rnePostConstraint(r.m_, r.d_);
    const double x1 = v4_x("ant", r);
    float reward = 0;
    uint32_t flags = 0;
    env->step(a.data(), obs.data(), &reward, &flags);
    double contact = 0;
    for (int i = 0; i < 84; ++i) {
      const double c = clip(r.d_->cfrc_ext[i], 1.0);
      contact += c * c;
      ASSERT_FLOAT_EQ(obs[27 + i], float(c)) << "t=" << t << " i=" << i;
      if (c != 0) any_contact = true;
    }
    const Expected e = v4_reward("ant", r, x0, x1, a, true);
    ASSERT_NEAR(reward, e.reward - 5e-4 * contact, 1e-4) << "t=" << t;
    if (flags) break;
  }
  EXPECT_TRUE(any_contact);
}

TEST(Locomotion, PendulumRewardAndTerminationMatchV4) {
  const TaskFacts& f = all_tasks()[4];
  for (const std::string variant : {"dense", "sparse_height"}) {
    SCOPED_TRACE(variant);
    auto env = make(f.task, {{"reward", variant}});
    Replica r(f);
    const int tip = mj_name2id(r.m_, mjOBJ_SITE, "tip");
    std::vector<float> obs(11);
    env->reset(2, obs.data());
    r.start(get_state(*env));
    bool terminated = false, saw_one = false, saw_zero = false;
    for (int t = 0; t < 200 && !terminated; ++t) {
      const std::vector<float> a = {0.3f};  // pushes the cart: the poles fall
      r.step(a);
      float reward = 0;
      uint32_t flags = 0;
      env->step(a.data(), obs.data(), &reward, &flags);
      const double x = r.d_->site_xpos[3 * tip], y = r.d_->site_xpos[3 * tip + 2];
      const double v1 = r.d_->qvel[1], v2 = r.d_->qvel[2];
      if (variant == "dense") {
        const double e =
            10 - (0.01 * x * x + (y - 2) * (y - 2)) - (1e-3 * v1 * v1 + 5e-3 * v2 * v2);
        ASSERT_NEAR(reward, e, 1e-4) << "t=" << t;
      } else {
        ASSERT_EQ(reward, y > 1.068 ? 1.0f : 0.0f) << "t=" << t << " y=" << y;
        (reward == 1.0f ? saw_one : saw_zero) = true;
      }
      terminated = flags == LFD_END_TERMINATED;
      ASSERT_EQ(terminated, y <= 1.0) << "t=" << t;
      ASSERT_FLOAT_EQ(obs[0], float(r.d_->qpos[0]));
      for (int i = 0; i < 2; ++i) {
        ASSERT_FLOAT_EQ(obs[1 + i], float(std::sin(r.d_->qpos[1 + i])));
        ASSERT_FLOAT_EQ(obs[3 + i], float(std::cos(r.d_->qpos[1 + i])));
      }
      for (int i = 0; i < 3; ++i) {
        ASSERT_FLOAT_EQ(obs[5 + i], float(clip(r.d_->qvel[i], 10)));
        ASSERT_FLOAT_EQ(obs[8 + i], float(clip(r.d_->qfrc_constraint[i], 10)));
      }
    }
    EXPECT_TRUE(terminated);
    if (variant == "sparse_height") {
      EXPECT_TRUE(saw_one);
      EXPECT_TRUE(saw_zero);
    }
  }
}

TEST(Locomotion, SparseProgressCountsUnitsByHand) {
  const TaskFacts& f = all_tasks()[2];  // halfcheetah: no termination
  const double unit = 0.05;
  auto env = make("halfcheetah", {{"reward", "sparse_progress"}, {"unit", "0.05"}});
  Replica r(f);
  std::vector<float> obs(17);
  env->reset(4, obs.data());
  r.start(get_state(*env));
  const double x_start = r.d_->qpos[0];
  long best = 0;
  double total = 0;
  for (int t = 0; t < 300; ++t) {
    const std::vector<float> a = scripted_action(6, t);
    r.step(a);
    float reward = 0;
    uint32_t flags = 0;
    env->step(a.data(), obs.data(), &reward, &flags);
    const long k = static_cast<long>(std::floor((r.d_->qpos[0] - x_start) / unit));
    float expected = 0;
    if (k > best) {
      expected = static_cast<float>(k - best);
      best = k;
    }
    ASSERT_EQ(reward, expected) << "t=" << t;
    total += reward;
  }
  EXPECT_EQ(total, static_cast<double>(best));
  EXPECT_GT(total, 0);
}

TEST(Locomotion, SparseProgressSurvivesSetState) {
  // Jump the torso 2.5 units ahead: the next step pays 2, the one after 0,
  // and the count is part of the saved state.
  auto env = make("hopper", {{"reward", "sparse_progress"}, {"unit", "0.5"}});
  std::vector<float> obs(11);
  env->reset(9, obs.data());
  std::vector<double> s = get_state(*env);
  const std::vector<double> start = s;
  s[1] += 1.25;
  env->set_state(s.data(), obs.data());
  const std::vector<float> zero(3, 0.0f);
  float reward = 0;
  uint32_t flags = 0;
  env->step(zero.data(), obs.data(), &reward, &flags);
  EXPECT_EQ(reward, 2.0f);
  const std::vector<double> after = get_state(*env);
  env->step(zero.data(), obs.data(), &reward, &flags);
  EXPECT_EQ(reward, 0.0f);
  // Restoring the start state restores the count (0 reached): the jump pays
  // again.
  env->set_state(start.data(), obs.data());
  s = start;
  s[1] += 1.25;
  std::vector<double> jumped = s;
  jumped.back() = 0;  // reached = 0
  env->set_state(jumped.data(), obs.data());
  env->step(zero.data(), obs.data(), &reward, &flags);
  EXPECT_EQ(reward, 2.0f);
  // And restoring the state after the payout does not pay twice.
  env->set_state(after.data(), obs.data());
  env->step(zero.data(), obs.data(), &reward, &flags);
  EXPECT_EQ(reward, 0.0f);
}

// Returns of `episodes` episodes through liblfd (horizon truncation
// included) with uniform random actions (random = true) or zero actions.
std::vector<double> returns(const std::string& task, bool random, int episodes,
                            uint32_t* max_len = nullptr) {
  Handle h(task);
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  lfd_env_info(h.env, &info);
  std::vector<float> obs(info.obs_dim), act(info.act_dim, 0.0f);
  lfd_adapter::Rng rng(1234);
  std::vector<double> out;
  uint32_t longest = 0;
  for (int ep = 0; ep < episodes; ++ep) {
    EXPECT_EQ(lfd_env_reset(h.env, 100 + ep, obs.data()), LFD_OK) << lfd_last_error();
    double ret = 0;
    uint32_t flags = 0, len = 0;
    while (flags == 0) {
      if (random)
        for (float& a : act) a = static_cast<float>(rng.uniform(-1.0, 1.0));
      float r = 0;
      EXPECT_EQ(lfd_env_step(h.env, act.data(), obs.data(), &r, &flags), LFD_OK)
          << lfd_last_error();
      EXPECT_EQ(flags & LFD_END_SIM_FAILURE, 0u);
      ret += r;
      ++len;
    }
    EXPECT_LE(len, 1000u);
    if (len == 1000u) {
      EXPECT_NE(flags & LFD_END_TRUNCATED, 0u);
    }
    longest = std::max(longest, len);
    out.push_back(ret);
  }
  if (max_len != nullptr) *max_len = longest;
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Ranges around what this implementation gives (measured over 10-50
// episodes, see docs/envs/mujoco_locomotion.md): random-policy means of
// hopper ~16, walker2d ~1, halfcheetah ~-287, ant ~-79, the pendulum ~59,
// in line with published random returns (D4RL's reference random scores
// on the older v2 tasks: walker2d 1.6, halfcheetah -280). The bounds are
// wide enough for a handful of seeded episodes.
TEST(Locomotion, RandomAndZeroPolicyReturnsInExpectedRanges) {
  struct Range {
    const char* task;
    int episodes;
    double rand_lo, rand_hi, zero_lo, zero_hi;
    uint32_t zero_len;  // 1000: the zero policy survives to the horizon
  };
  const Range ranges[] = {
      {"hopper", 5, 5, 60, 100, 180, 0},
      {"walker2d", 5, -10, 20, 70, 130, 0},
      {"halfcheetah", 2, -450, -150, -5, 5, 1000},
      {"ant", 2, -360, 50, 950, 1010, 1000},
      {"inverted_double_pendulum", 5, 30, 110, 60, 140, 0},
  };
  for (const Range& r : ranges) {
    SCOPED_TRACE(r.task);
    const double rm = mean(returns(r.task, true, r.episodes));
    uint32_t zero_len = 0;
    const double zm = mean(returns(r.task, false, 1, &zero_len));
    EXPECT_GE(rm, r.rand_lo);
    EXPECT_LE(rm, r.rand_hi);
    EXPECT_GE(zm, r.zero_lo);
    EXPECT_LE(zm, r.zero_hi);
    if (r.zero_len != 0) {
      EXPECT_EQ(zero_len, r.zero_len);
    } else {
      EXPECT_LT(zero_len, 1000u);  // falls and terminates
    }
  }
}

TEST(Locomotion, BadActionsAreRefusedThroughLiblfd) {
  Handle h("hopper"), fresh("hopper"), a("hopper"), b("hopper");
  lfd_mujoco_test::expect_liblfd_action_rules(h.env, fresh.env, a.env, b.env, 11,
                                              {0.1f, -0.2f, 0.3f}, {5, -5, 5}, {1, -1, 1});
}

TEST(Locomotion, GetSetStateReplaysExactly) {
  for (const TaskFacts& f : all_tasks()) {
    SCOPED_TRACE(f.task);
    auto env = make(f.task);
    std::vector<float> obs(f.obs_dim), o1(f.obs_dim), o2(f.obs_dim);
    env->reset(21, obs.data());
    const std::vector<float> a = scripted_action(f.act_dim, 3);
    float r = 0, r1 = 0, r2 = 0;
    uint32_t flags = 0;
    env->step(a.data(), obs.data(), &r, &flags);
    const std::vector<double> s = get_state(*env);
    env->step(a.data(), o1.data(), &r1, &flags);
    env->set_state(s.data(), obs.data());
    env->step(a.data(), o2.data(), &r2, &flags);
    for (uint32_t i = 0; i < f.obs_dim; ++i) EXPECT_NEAR(o1[i], o2[i], 1e-4) << i;
    EXPECT_NEAR(r1, r2, 1e-3);
  }
}

// Through the adapter loader, once liblfd_mujoco exports its entry.
TEST(Locomotion, CreatedBySpecThroughLfdEnvCreate) {
  lfd_env* env = nullptr;
  const lfd_status rc =
      lfd_env_create("mujoco:hopper?reward=sparse_progress&unit=0.5", nullptr, &env);
  ASSERT_EQ(rc, LFD_OK) << lfd_last_error();
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_EQ(lfd_env_info(env, &info), LFD_OK);
  EXPECT_EQ(std::string(info.name).rfind("mujoco:hopper", 0), 0u) << info.name;
  EXPECT_EQ(info.obs_dim, 11u);
  EXPECT_EQ(info.act_dim, 3u);
  std::vector<float> obs(11), act(3, 0.0f);
  ASSERT_EQ(lfd_env_reset(env, 1, obs.data()), LFD_OK);
  float r = -1;
  uint32_t flags = 0;
  ASSERT_EQ(lfd_env_step(env, act.data(), obs.data(), &r, &flags), LFD_OK);
  EXPECT_EQ(r, 0.0f);  // sparse: no unit passed in one step
  lfd_env_destroy(env);
  EXPECT_EQ(lfd_env_create("mujoco:hopper?reward=bogus", nullptr, &env), LFD_E_CONFIG);
}

}  // namespace
}  // namespace lfd_mujoco
