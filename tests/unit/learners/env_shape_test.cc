// Tests of EnvShape (sdk/learners/env_shape.h).
#include "learners/env_shape.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "unit/archive_util.h"
#include "unit/status_of.h"

namespace lfd {
namespace {

using lfd::testing::code_of;
using lfd::testing::load_described;
using lfd::testing::save_described;

TEST(EnvShapeTest, DescribesItselfInLfd11sLayoutAndRefusesInvalidSpaces) {
  EnvShape shape;
  shape.obs_dim = 3;
  shape.state_dim = 2;
  shape.act_space = ActionSpace::box(1, {-2}, {2});
  LearnerState st;
  save_described(shape, &st, "");
  EXPECT_EQ(st.u64s.at("space"), (std::vector<uint64_t>{3, LFD_SPACE_BOX, 1, 0, 2}));
  EXPECT_EQ(st.floats.at("act_low"), std::vector<float>{-2});
  EnvShape back;
  load_described(back, st, "");
  EXPECT_EQ(back.obs_dim, 3u);
  EXPECT_EQ(back.state_dim, 2u);
  EXPECT_EQ(back.act_space.high, std::vector<float>{2});

  std::string msg;
  LearnerState bad = st;
  bad.u64s["space"][1] = 7;  // no such kind
  EXPECT_EQ(code_of([&] { load_described(back, bad, ""); }, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("'space'"), std::string::npos) << msg;
  bad = st;
  bad.floats["act_low"] = {-1, -1};  // two bounds for one dimension
  EXPECT_EQ(code_of([&] { load_described(back, bad, ""); }), LFD_E_FORMAT);
  bad = st;
  bad.u64s.erase("space");
  EXPECT_EQ(code_of([&] { load_described(back, bad, ""); }, &msg), LFD_E_FORMAT);
  EXPECT_NE(msg.find("lacks the integer entry 'space'"), std::string::npos) << msg;
}

TEST(EnvShapeTest, APreparedShapeRefusesAnEnvOfOtherDimensions) {
  auto env = make_env("builtin:pendulum", Config());
  const EnvShape shape = EnvShape::of(env->spec());
  EXPECT_TRUE(shape.fits(env->spec()));
  auto other = make_env("builtin:point_reach", Config());
  std::string msg;
  EXPECT_EQ(code_of([&] { check_env_fits(other.get(), true, shape, "test"); }, &msg),
            LFD_E_DIMENSION);
  EXPECT_NE(msg.find("builtin:point_reach"), std::string::npos) << msg;
  EXPECT_NO_THROW(check_env_fits(other.get(), false, shape, "test"));
}

}  // namespace
}  // namespace lfd
