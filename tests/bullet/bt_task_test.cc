#include "bt_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bullet_test_util.h"

namespace {

using lfd_bullet_test::make;
using lfd_bullet_test::random_policy;
using lfd_bullet_test::rollout;

const char* const kTasks[] = {"cartpole", "cartpole_swingup", "reacher", "push"};

// Same seed, same episode, whatever ran in between; another seed, another
// start.
TEST(BtTask, ResetIsDeterministicForEveryTask) {
  for (const char* name : kTasks) {
    SCOPED_TRACE(name);
    auto t = make(name);
    const uint32_t n = t->shape().act_dim;
    const auto a = rollout(*t, 42, random_policy(5, n), 60);
    rollout(*t, 43, random_policy(6, n), 60);
    const auto b = rollout(*t, 42, random_policy(5, n), 60);
    EXPECT_EQ(a.obs, b.obs);
    EXPECT_EQ(a.rewards, b.rewards);
    EXPECT_EQ(a.end_flags, b.end_flags);
    auto fresh = make(name);
    EXPECT_EQ(rollout(*fresh, 42, random_policy(5, n), 60).obs, a.obs);
    EXPECT_NE(rollout(*t, 44, random_policy(5, n), 1).obs[0], a.obs[0]);
  }
}

// get_state after some steps, set_state into a fresh env of the same task:
// the same observation and, for the contact-free multibody tasks, exactly
// the same continuation.
TEST(BtTask, StateRoundTripsIntoAnotherEnv) {
  for (const char* name : kTasks) {
    SCOPED_TRACE(name);
    auto a = make(name);
    auto b = make(name);
    const auto& s = a->shape();
    std::vector<float> oa(s.obs_dim), ob(s.obs_dim), act(s.act_dim, 0.25f);
    a->reset(3, oa.data());
    float r;
    uint32_t f;
    for (int k = 0; k < 5; ++k) a->step(act.data(), oa.data(), &r, &f);
    std::vector<double> st(s.state_dim), st2(s.state_dim);
    a->get_state(st.data());
    b->reset(99, ob.data());
    b->set_state(st.data(), ob.data());
    EXPECT_EQ(oa, ob);
    b->get_state(st2.data());
    EXPECT_EQ(st, st2);
    EXPECT_EQ(b->steps_taken(), 5u);
    if (std::string(name) != "push") {
      for (int k = 0; k < 10; ++k) {
        float ra, rb;
        uint32_t fa, fb;
        a->step(act.data(), oa.data(), &ra, &fa);
        b->step(act.data(), ob.data(), &rb, &fb);
        ASSERT_EQ(oa, ob) << "step " << k;
        ASSERT_EQ(ra, rb);
      }
    }
  }
}

// A huge velocity injected through set_state ends the next step as a
// simulator failure, never a normal transition: finite observation (the
// previous one), reward 0, and the world put back to its pre-step state.
TEST(BtTask, RunawayBodyEndsTheEpisodeAsSimFailure) {
  for (const char* name : kTasks) {
    SCOPED_TRACE(name);
    auto t = make(name);
    const auto& s = t->shape();
    std::vector<float> obs(s.obs_dim), before(s.obs_dim), act(s.act_dim, 0.0f);
    std::vector<double> st(s.state_dim), after(s.state_dim);
    t->reset(1, obs.data());
    t->get_state(st.data());
    // The first body's velocity block: rigid bodies have it at 7..9; the
    // fixed-base multibodies have q then q_dot (q_dot of joint 0 at n_q).
    st[std::string(name) == "push" ? 12 : 2] = 1e6;  // box v_x, or q_dot of joint 0
    t->set_state(st.data(), before.data());
    float r = 5;
    uint32_t f = 0;
    t->step(act.data(), obs.data(), &r, &f);
    EXPECT_EQ(f, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
    EXPECT_EQ(r, 0.0f);
    for (size_t i = 0; i < obs.size(); ++i) {
      EXPECT_TRUE(std::isfinite(obs[i]));
      EXPECT_EQ(obs[i], before[i]);
    }
    t->get_state(after.data());
    EXPECT_EQ(after, st);
    // A reset makes it usable again.
    t->reset(1, obs.data());
    t->step(act.data(), obs.data(), &r, &f);
    EXPECT_EQ(f & LFD_END_SIM_FAILURE, 0u);
  }
}

// A blow-up that develops inside the physics (a body far out on the edge of
// the bound, pushed on) is caught after the substep it happens in.
TEST(BtTask, BlowUpDuringPhysicsIsCaught) {
  auto t = make("push");
  std::vector<float> obs(17);
  std::vector<double> st(t->shape().state_dim);
  t->reset(1, obs.data());
  t->get_state(st.data());
  st[18] = 999.99;  // pusher x, just inside the 1e3 m bound, moving out
  t->set_state(st.data(), obs.data());
  const float act[2] = {1, 0};
  float r;
  uint32_t f;
  t->step(act, obs.data(), &r, &f);
  EXPECT_EQ(f, LFD_END_TRUNCATED | LFD_END_SIM_FAILURE);
}

TEST(BtTask, BadStateIsRefused) {
  auto t = make("push");
  std::vector<float> obs(17);
  std::vector<double> st(t->shape().state_dim);
  t->reset(1, obs.data());
  t->get_state(st.data());
  std::vector<double> bad = st;
  for (int i = 3; i < 12; ++i) bad[i] = 0;  // a zero matrix for the box's rotation
  EXPECT_THROW(t->set_state(bad.data(), obs.data()), lfd_adapter::AdapterError);
  bad = st;
  bad[36] = -1;  // step count
  EXPECT_THROW(t->set_state(bad.data(), obs.data()), lfd_adapter::AdapterError);
}

TEST(BtTask, SubstepsAndTimestepAreFixedPerTask) {
  EXPECT_EQ(make("cartpole")->substeps(), 4);
  EXPECT_DOUBLE_EQ(make("cartpole")->timestep(), 0.005);
  EXPECT_EQ(make("reacher")->substeps(), 4);
  EXPECT_EQ(make("push")->substeps(), 8);
  EXPECT_DOUBLE_EQ(make("push")->timestep(), 0.005);
}

TEST(BtTask, UnknownTaskAndOptionAreRefused) {
  try {
    make("hopper");
    FAIL();
  } catch (const lfd_adapter::AdapterError& e) {
    EXPECT_EQ(e.status(), LFD_E_NOT_FOUND);
    EXPECT_NE(std::string(e.what()).find("bullet:cartpole"), std::string::npos);
  }
  try {
    make("push", {{"speed", "1"}});
    FAIL();
  } catch (const lfd_adapter::AdapterError& e) {
    EXPECT_EQ(e.status(), LFD_E_CONFIG);
    EXPECT_NE(std::string(e.what()).find("max_speed"), std::string::npos);
  }
}

}  // namespace
