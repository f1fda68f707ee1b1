// MuJoCo's renderer behind lfd_env_render (adapters/mujoco/mj_render.*,
// mj_egl.*), through liblfd: frames of every task are not blank and follow
// the motion, are the same for the same state, do not change what the env
// does, come from the named cameras, keep their content when the buffer
// grows; MJCF-file and attached envs render without touching the host's
// model. Frames are small (64x64 and less): software GL on CI.
// These tests need an OpenGL context (Mesa's EGL on a headless machine:
// libegl1 libegl-mesa0 libgl1-mesa-dri, scripts/bootstrap.sh); without one
// they fail with the adapter's message, they do not skip.
#define LFD_EXPERIMENTAL_API
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "lfd/lfd.h"
#include "lfd/lfd_mujoco.h"
#include "mujoco/mj_test_util.h"

// LeakSanitizer (GCC 12's) crashes at exit in this binary ("Tracer caught
// signal 11") reading a dynamic-TLS entry with a garbage range once Mesa's
// driver is loaded beside MuJoCo: its TLS scan is turned off here. That only
// makes it stricter (pointers kept in TLS alone would be reported, nothing is
// hidden), and glibc's own one-time table of dlopen'ed objects, which it then
// reports, is suppressed. No effect without the sanitizers.
extern "C" const char* __lsan_default_options() { return "use_tls=0"; }
extern "C" const char* __lsan_default_suppressions() { return "leak:add_to_global_resize\n"; }

namespace {

using Frame = std::vector<uint8_t>;

struct EnvOwner {
  explicit EnvOwner(const std::string& spec) {
    EXPECT_EQ(lfd_env_create(spec.c_str(), nullptr, &env), LFD_OK) << lfd_last_error();
    if (env != nullptr) {
      EXPECT_EQ(lfd_env_info(env, &info), LFD_OK);
    }
  }
  ~EnvOwner() { lfd_env_destroy(env); }
  lfd_env* env = nullptr;
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
};

Frame render(lfd_env* env, uint32_t w, uint32_t h, const char* camera = nullptr) {
  Frame f(size_t{w} * h * 3, 0);
  const lfd_status s = lfd_env_render(env, w, h, camera, f.data());
  EXPECT_EQ(s, LFD_OK) << lfd_status_name(s) << ": " << lfd_last_error();
  return f;
}

double variance(const Frame& f) {
  double sum = 0, sq = 0;
  for (uint8_t v : f) {
    sum += v;
    sq += static_cast<double>(v) * v;
  }
  const double mean = sum / f.size();
  return sq / f.size() - mean * mean;
}

size_t colours(const Frame& f) {
  std::set<uint32_t> c;
  for (size_t i = 0; i + 2 < f.size(); i += 3) c.insert(f[i] << 16 | f[i + 1] << 8 | f[i + 2]);
  return c.size();
}

// Mean absolute difference per byte.
double difference(const Frame& a, const Frame& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d += std::fabs(static_cast<double>(a[i]) - b[i]);
  return d / a.size();
}

void expect_not_blank(const Frame& f, const std::string& what) {
  EXPECT_GT(variance(f), 50.0) << what;
  EXPECT_GT(colours(f), 20u) << what;
}

// Steps with a fixed pattern of actions in [-1, 1] until n steps or an end.
void drive(lfd_env* env, const struct lfd_env_info& info, int n, Frame* each = nullptr,
           std::vector<float>* trace = nullptr) {
  std::vector<float> obs(info.obs_dim), act(info.act_dim);
  float reward = 0;
  uint32_t flags = 0;
  for (int t = 0; t < n && flags == 0; ++t) {
    for (uint32_t i = 0; i < info.act_dim; ++i)
      act[i] = std::sin(0.7f * static_cast<float>(t) + static_cast<float>(i));
    ASSERT_EQ(lfd_env_step(env, act.data(), obs.data(), &reward, &flags), LFD_OK)
        << lfd_last_error();
    if (each != nullptr) *each = render(env, 16, 16);
    if (trace != nullptr) {
      trace->insert(trace->end(), obs.begin(), obs.end());
      trace->push_back(reward);
    }
  }
}

std::vector<std::string> mujoco_tasks() {
  std::vector<std::string> specs;
  for (uint32_t i = 0;; ++i) {
    char buf[LFD_NAME_MAX];
    size_t n = 0;
    if (lfd_env_spec_at(i, buf, sizeof buf, &n) != LFD_OK) break;
    if (std::strncmp(buf, "mujoco:", 7) == 0) specs.push_back(buf);
  }
  return specs;
}

TEST(MjRender, HopperFramesAreNotBlankAndFollowTheMotion) {
  EnvOwner e("mujoco:hopper");
  std::vector<float> obs(e.info.obs_dim);
  ASSERT_EQ(lfd_env_reset(e.env, 3, obs.data()), LFD_OK);
  const Frame first = render(e.env, 64, 64);
  expect_not_blank(first, "hopper after reset");
  drive(e.env, e.info, 30);
  const Frame later = render(e.env, 64, 64);
  expect_not_blank(later, "hopper after 30 steps");
  EXPECT_GT(difference(first, later), 0.5) << "the hopper moved; its frame must change";
}

TEST(MjRender, EveryTaskRendersItsOwnView) {
  const std::vector<std::string> tasks = mujoco_tasks();
  ASSERT_GE(tasks.size(), 8u) << "the mujoco task suite did not load";
  for (const std::string& spec : tasks) {
    EnvOwner e(spec);
    std::vector<float> obs(e.info.obs_dim);
    ASSERT_EQ(lfd_env_reset(e.env, 1, obs.data()), LFD_OK) << spec;
    const Frame f0 = render(e.env, 48, 48);
    expect_not_blank(f0, spec);
    drive(e.env, e.info, 25);
    EXPECT_NE(f0, render(e.env, 48, 48)) << spec << ": frames after 25 steps equal the first";
  }
}

TEST(MjRender, SameStateSameFrameAndRenderingChangesNothing) {
  EnvOwner a("mujoco:walker2d"), b("mujoco:walker2d");
  std::vector<float> obs(a.info.obs_dim);
  ASSERT_EQ(lfd_env_reset(a.env, 11, obs.data()), LFD_OK);
  ASSERT_EQ(lfd_env_reset(b.env, 11, obs.data()), LFD_OK);
  EXPECT_EQ(render(a.env, 32, 32), render(a.env, 32, 32));
  // a renders after every step, b never: the same trajectory, bit for bit.
  Frame last;
  std::vector<float> trace_a, trace_b;
  drive(a.env, a.info, 40, &last, &trace_a);
  drive(b.env, b.info, 40, nullptr, &trace_b);
  ASSERT_FALSE(trace_a.empty());
  EXPECT_EQ(0, std::memcmp(trace_a.data(), trace_b.data(), trace_a.size() * sizeof(float)));
  EXPECT_EQ(trace_a.size(), trace_b.size());
  // And the two envs, in the same state, draw the same picture.
  EXPECT_EQ(render(a.env, 16, 16), render(b.env, 16, 16));
  EXPECT_EQ(last, render(a.env, 16, 16));
}

TEST(MjRender, CamerasByNameAndTheFreeCamera) {
  EnvOwner e("mujoco:hopper");
  std::vector<float> obs(e.info.obs_dim);
  ASSERT_EQ(lfd_env_reset(e.env, 0, obs.data()), LFD_OK);
  const Frame by_default = render(e.env, 32, 32);
  EXPECT_EQ(by_default, render(e.env, 32, 32, "track"));
  const Frame free_view = render(e.env, 32, 32, "free");
  expect_not_blank(free_view, "free camera");
  EXPECT_NE(by_default, free_view);
  Frame out(32 * 32 * 3, 0xAB);
  EXPECT_EQ(lfd_env_render(e.env, 32, 32, "nope", out.data()), LFD_E_NOT_FOUND);
  const std::string msg = lfd_last_error();
  EXPECT_NE(msg.find("no camera 'nope'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'free', 'track'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mujoco:hopper"), std::string::npos) << msg;
  EXPECT_EQ(out, Frame(32 * 32 * 3, 0xAB));  // outputs only on success
}

TEST(MjRender, SizesMayChangeBetweenCalls) {
  EnvOwner e("mujoco:halfcheetah");
  std::vector<float> obs(e.info.obs_dim);
  ASSERT_EQ(lfd_env_reset(e.env, 2, obs.data()), LFD_OK);
  const Frame small = render(e.env, 24, 16);
  const Frame wide = render(e.env, 80, 40);  // the offscreen buffer grows
  expect_not_blank(wide, "80x40");
  const Frame tall = render(e.env, 7, 61);   // odd sizes, inside the grown buffer
  expect_not_blank(tall, "7x61");
  EXPECT_EQ(small, render(e.env, 24, 16));   // same state, same picture after the growth
}

TEST(MjRender, RendersBeforeTheFirstResetAndAfterTheEnd) {
  EnvOwner e("mujoco:inverted_double_pendulum");
  expect_not_blank(render(e.env, 32, 32), "before reset");
  std::vector<float> obs(e.info.obs_dim);
  ASSERT_EQ(lfd_env_reset(e.env, 0, obs.data()), LFD_OK);
  drive(e.env, e.info, 1000);  // falls over: the episode ends
  expect_not_blank(render(e.env, 32, 32), "after the end");
}

TEST(MjRender, FileAndAttachedEnvsRenderAndLeaveTheHostModelAlone) {
  const std::string path = lfd_mujoco_test::write_temp(lfd_mujoco_test::kCartXml);
  lfd_env* file_env = nullptr;
  ASSERT_EQ(lfd_mujoco_env_create_from_file(path.c_str(), lfd_mujoco_test::kCartMapping, nullptr,
                                            &file_env),
            LFD_OK)
      << lfd_last_error();
  std::vector<float> obs(16);
  ASSERT_EQ(lfd_env_reset(file_env, 0, obs.data()), LFD_OK);
  // No camera in the model: the default is MuJoCo's free camera.
  const Frame from_file = render(file_env, 32, 32);
  expect_not_blank(from_file, "MJCF file env");
  EXPECT_EQ(from_file, render(file_env, 32, 32, "free"));
  Frame out(32 * 32 * 3);
  EXPECT_EQ(lfd_env_render(file_env, 32, 32, "track", out.data()), LFD_E_NOT_FOUND);
  EXPECT_NE(std::string(lfd_last_error()).find("the model's cameras are 'free'"),
            std::string::npos)
      << lfd_last_error();
  lfd_env_destroy(file_env);
  std::remove(path.c_str());

  mjModel* m = lfd_mujoco_test::load_text(lfd_mujoco_test::kCartXml);
  ASSERT_NE(m, nullptr);
  mjData* d = mj_makeData(m);
  const int offwidth = m->vis.global.offwidth, offheight = m->vis.global.offheight;
  lfd_env* attached = nullptr;
  ASSERT_EQ(lfd_mujoco_env_attach(m, d, lfd_mujoco_test::kCartMapping, nullptr, &attached),
            LFD_OK)
      << lfd_last_error();
  ASSERT_EQ(lfd_env_reset(attached, 0, obs.data()), LFD_OK);
  // Wider than the model's 640-pixel offscreen buffer: the buffer is made
  // for the request. (This unlit model is mostly black background.)
  const Frame wide = render(attached, 800, 120);
  EXPECT_GT(variance(wide), 5.0);
  EXPECT_GT(colours(wide), 20u);
  EXPECT_EQ(m->vis.global.offwidth, offwidth);
  EXPECT_EQ(m->vis.global.offheight, offheight);
  EXPECT_EQ(render(attached, 32, 32), from_file);  // same model, same state
  lfd_env_destroy(attached);
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(MjRender, ManyEnvsEachWithTheirOwnContext) {
  // Contexts are per env and freed with it: a sequence of envs that each
  // render, interleaved, and are destroyed in another order.
  std::vector<lfd_env*> envs;
  for (int i = 0; i < 4; ++i) {
    lfd_env* env = nullptr;
    ASSERT_EQ(lfd_env_create(i % 2 ? "mujoco:ant" : "mujoco:push", nullptr, &env), LFD_OK);
    envs.push_back(env);
  }
  std::vector<Frame> first;
  for (lfd_env* env : envs) first.push_back(render(env, 16, 16));
  for (size_t i = 0; i < envs.size(); ++i) EXPECT_EQ(first[i], render(envs[i], 16, 16));
  EXPECT_EQ(first[0], first[2]);
  EXPECT_NE(first[0], first[1]);
  lfd_env_destroy(envs[1]);
  lfd_env_destroy(envs[3]);
  EXPECT_EQ(first[0], render(envs[0], 16, 16));
  lfd_env_destroy(envs[0]);
  lfd_env_destroy(envs[2]);
}

}  // namespace
