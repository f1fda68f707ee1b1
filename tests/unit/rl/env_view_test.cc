#include "rl/env_view.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace lfd::rl {
namespace {

TEST(EnvViewTest, ForwardsToTheTargetAndCanBeRetargeted) {
  auto a = make_env("builtin:pendulum", Config());
  auto b = make_env("builtin:pendulum", Config());
  EnvView view(a.get());
  EXPECT_EQ(view.spec().name, "builtin:pendulum");
  float o1[3], o2[3];
  view.reset(7, o1);
  a->reset(7, o2);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(o1[i], o2[i]);
  const float u = 1.0f;
  view.step(&u, o1);
  EXPECT_EQ(a->steps_in_episode(), 1u);
  double s[4];
  view.get_state(s);
  EXPECT_EQ(s[2], 1.0);
  view.set_target(b.get());
  view.set_state(s, o2);
  EXPECT_EQ(b->steps_in_episode(), 1u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(o1[i], o2[i]);
  view.set_target(nullptr);
  try {
    view.reset(1, o1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_STATE);
  }
  auto other = make_env("builtin:point_reach", Config());
  EXPECT_THROW(view.set_target(other.get()), Error);
  EXPECT_THROW(EnvView(nullptr), Error);
}

}  // namespace
}  // namespace lfd::rl
