// Tests of OnlineEnvs (sdk/learners/online_envs.h).
#include "learners/online_envs.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "unit/status_of.h"

namespace lfd {
namespace {

TEST(OnlineEnvsTest, EnvCopiesNeedANameThatMakesAnEnv) {
  auto env = make_env("builtin:pendulum", Config());
  const EnvShape shape = EnvShape::of(env->spec());
  OnlineEnvs envs;
  VecEnv& vec = envs.bind(env.get(), 3, 1, shape, "test");
  EXPECT_EQ(vec.size(), 3u);
  EXPECT_EQ(&envs.bind(env.get(), 3, 1, shape, "test"), &vec);  // same name: kept
}

}  // namespace
}  // namespace lfd
