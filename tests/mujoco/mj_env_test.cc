#include "mj_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <atomic>
#include <memory>
#include <thread>
#include <string>
#include <vector>

#include "adapter_error.h"
#include "embedded_models.h"
#include "mj_guard.h"
#include "mujoco/mj_test_util.h"

namespace lfd_mujoco {
namespace {

using lfd_adapter::AdapterError;

// A minimal task over the cart model: obs = qpos, qvel; reward = cart x.
class CartEnv : public MjEnv {
 public:
  explicit CartEnv(mjModel* m, int frame_skip = 2) : MjEnv(m, nullptr, true, frame_skip) {
    shape_.name = "test:cart";
    shape_.obs_dim = static_cast<uint32_t>(m_->nq + m_->nv);
    shape_.act_dim = 2;
    shape_.low = {-1.0f, -1.0f};
    shape_.high = {1.0f, 1.0f};
    shape_.fields = {{"qpos", 0, 2}, {"qvel", 2, 2}};
    init_shape();
  }
  mjData* data() { return d_; }
  uint32_t steps() const { return steps_; }

 protected:
  void on_reset(lfd_adapter::Rng& rng) override {
    d_->qpos[1] = rng.uniform(-0.1, 0.1);
  }
  void evaluate(const float*, float* reward, uint32_t* flags) override {
    *reward = static_cast<float>(d_->qpos[0]);
    *flags = 0;
  }
  void observe(float* obs) override {
    for (int i = 0; i < m_->nq; ++i) obs[i] = static_cast<float>(d_->qpos[i]);
    for (int i = 0; i < m_->nv; ++i) obs[m_->nq + i] = static_cast<float>(d_->qvel[i]);
  }
};

std::unique_ptr<CartEnv> make_cart(int frame_skip = 2) {
  mjModel* m = lfd_mujoco_test::load_text(lfd_mujoco_test::kCartXml);
  if (m == nullptr) return nullptr;
  return std::make_unique<CartEnv>(m, frame_skip);
}

TEST(MjEnv, ShapeAndStateDim) {
  auto env = make_cart();
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->shape().obs_dim, 4u);
  // time + nq + nv + na + 7 * nmocap
  EXPECT_EQ(env->shape().state_dim, 1u + 2u + 2u);
}

TEST(MjEnv, ResetIsDeterministicAndFrameSkipAdvancesTime) {
  auto env = make_cart(3);
  float a[4], b[4], c[4];
  env->reset(7, a);
  env->reset(7, b);
  env->reset(8, c);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a[i], b[i]);
  EXPECT_NE(a[1], c[1]);
  const float act[2] = {0.5f, 0.0f};
  float r;
  uint32_t flags = 99;
  env->step(act, a, &r, &flags);
  EXPECT_EQ(flags, 0u);
  EXPECT_EQ(env->steps(), 1u);
  EXPECT_NEAR(env->data()->time, 3 * 0.01, 1e-12);
  EXPECT_EQ(env->data()->ctrl[0], 0.5);
}

TEST(MjEnv, GetSetStateRoundTrip) {
  auto env = make_cart();
  float obs[4], o1[4], o2[4];
  env->reset(1, obs);
  const float act[2] = {1.0f, 0.2f};
  float r;
  uint32_t f;
  for (int i = 0; i < 5; ++i) env->step(act, obs, &r, &f);
  std::vector<double> s(env->shape().state_dim);
  env->get_state(s.data());
  env->step(act, o1, &r, &f);
  env->set_state(s.data(), obs);
  env->step(act, o2, &r, &f);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(o1[i], o2[i]);
  s[1] = NAN;
  try {
    env->set_state(s.data(), obs);
    ADD_FAILURE();
  } catch (const AdapterError& e) {
    EXPECT_EQ(e.status(), LFD_E_NUMERIC);
  }
}

TEST(MjEnv, HugeStateEndsAsSimFailure) {
  auto env = make_cart();
  float obs[4];
  env->reset(1, obs);
  std::vector<double> s(env->shape().state_dim);
  env->get_state(s.data());
  s[1 + 2 + 0] = 5e7;  // qvel of the cart beyond kBlowUp but below MuJoCo's limit
  env->set_state(s.data(), obs);
  const float act[2] = {0, 0};
  float r = 1;
  uint32_t f = 0;
  env->step(act, obs, &r, &f);
  EXPECT_EQ(f, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
  EXPECT_EQ(r, 0.0f);
  for (float v : obs) EXPECT_TRUE(std::isfinite(v));
}

TEST(MjEnv, MuJoCoAutoResetEndsAsSimFailure) {
  auto env = make_cart();
  float obs[4];
  env->reset(1, obs);
  std::vector<double> s(env->shape().state_dim);
  env->get_state(s.data());
  s[1 + 2 + 1] = 1e12;  // above mjMAXVAL: MuJoCo resets the data itself
  env->set_state(s.data(), obs);
  const float act[2] = {0, 0};
  float r = 1;
  uint32_t f = 0;
  env->step(act, obs, &r, &f);
  EXPECT_EQ(f, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
  for (float v : obs) EXPECT_TRUE(std::isfinite(v));
  // The next episode is normal again.
  env->reset(2, obs);
  env->step(act, obs, &r, &f);
  EXPECT_EQ(f, 0u);
}

void control_error(const mjModel*, mjData*) { mju_error("control callback failed"); }

TEST(MjEnv, MuJoCoErrorInStepThrowsAndEnvRecovers) {
  auto env = make_cart();
  float obs[4];
  env->reset(1, obs);
  const float act[2] = {0, 0};
  float r;
  uint32_t f;
  mjcb_control = control_error;
  try {
    env->step(act, obs, &r, &f);
    ADD_FAILURE() << "no error";
  } catch (const AdapterError& e) {
    EXPECT_NE(std::string(e.what()).find("control callback failed"), std::string::npos);
  }
  mjcb_control = nullptr;
  env->reset(1, obs);
  env->step(act, obs, &r, &f);
  EXPECT_EQ(f, 0u);
}

// Errors injected on one thread only: the other thread's env steps on
// undisturbed, and each error returns to the thread that raised it.
thread_local bool tl_inject = false;
void maybe_error(const mjModel*, mjData*) {
  if (tl_inject) mju_error("injected on this thread");
}

TEST(MjEnv, TwoThreadsStepWhileOneFails) {
  auto a = make_cart();
  auto b = make_cart();
  std::atomic<int> a_errors{0}, b_errors{0}, a_steps{0}, b_steps{0};
  mjcb_control = maybe_error;
  auto run = [](CartEnv* env, bool inject, std::atomic<int>* errors, std::atomic<int>* steps) {
    float obs[4], r;
    uint32_t f;
    env->reset(1, obs);
    const float act[2] = {0.3f, -0.1f};
    for (int i = 0; i < 400; ++i) {
      tl_inject = inject && i % 7 == 3;
      try {
        env->step(act, obs, &r, &f);
        ++*steps;
        if (f != 0) env->reset(static_cast<uint64_t>(i), obs);
      } catch (const AdapterError& e) {
        if (std::string(e.what()).find("injected on this thread") != std::string::npos) ++*errors;
        tl_inject = false;  // mj_forward in reset runs the control callback too
        env->reset(static_cast<uint64_t>(i), obs);
      }
    }
    tl_inject = false;
  };
  std::thread ta(run, a.get(), true, &a_errors, &a_steps);
  std::thread tb(run, b.get(), false, &b_errors, &b_steps);
  ta.join();
  tb.join();
  mjcb_control = nullptr;
  EXPECT_EQ(a_errors.load(), 57);  // i % 7 == 3 for i < 400
  EXPECT_EQ(a_steps.load(), 400 - 57);
  EXPECT_EQ(b_errors.load(), 0);
  EXPECT_EQ(b_steps.load(), 400);
  EXPECT_EQ(mju_user_error, nullptr);
}

TEST(MjEnv, LoadModelFileErrors) {
  try {
    load_model_file("/nonexistent/dir/model.xml");
    ADD_FAILURE();
  } catch (const AdapterError& e) {
    EXPECT_EQ(e.status(), LFD_E_IO);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/model.xml"), std::string::npos);
  }
  const std::string path = lfd_mujoco_test::write_temp("<mujoco><worldbody><body>");
  try {
    load_model_file(path);
    ADD_FAILURE();
  } catch (const AdapterError& e) {
    EXPECT_EQ(e.status(), LFD_E_FORMAT);
    EXPECT_NE(std::string(e.what()).find("MuJoCo refused"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(MjEnv, EmbeddedModels) {
  try {
    load_embedded_model("no_such_model.xml");
    ADD_FAILURE();
  } catch (const AdapterError& e) {
    EXPECT_EQ(e.status(), LFD_E_NOT_FOUND);
  }
  const std::vector<std::string> names = embedded_model_names();
  for (const std::string& n : names) {
    EXPECT_FALSE(embedded_model_text(n).empty()) << n;
  }
  ASSERT_FALSE(names.empty()) << "no model is embedded";
  // Every embedded model compiles (the tasks' models are checked here too).
  for (const std::string& n : names) {
    mjModel* m = nullptr;
    try {
      m = load_embedded_model(n);
    } catch (const AdapterError& e) {
      ADD_FAILURE() << n << ": " << e.what();
    }
    delete_model(m);
  }
}

}  // namespace
}  // namespace lfd_mujoco
