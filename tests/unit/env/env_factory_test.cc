#include "env/env_factory.h"

#include <gtest/gtest.h>

#include "unit/env/env_test_util.h"

namespace lfd {
namespace {

TEST(EnvFactoryTest, ParsesPrefixNameAndQuery) {
  ParsedEnvSpec p = parse_env_spec("builtin:mountain_car?actions=continuous&reward=sparse");
  EXPECT_EQ(p.prefix, "builtin");
  EXPECT_EQ(p.name, "mountain_car");
  EXPECT_EQ(p.options, (Config{{"actions", "continuous"}, {"reward", "sparse"}}));

  p = parse_env_spec("mujoco:hopper");
  EXPECT_EQ(p.prefix, "mujoco");
  EXPECT_EQ(p.name, "hopper");
  EXPECT_TRUE(p.options.empty());
}

TEST(EnvFactoryTest, AcceptsSemicolonsAndEmptyQuery) {
  EXPECT_EQ(parse_env_spec("builtin:point_reach?radius=0.1;horizon=80").options,
            (Config{{"radius", "0.1"}, {"horizon", "80"}}));
  EXPECT_TRUE(parse_env_spec("builtin:point_reach?").options.empty());
}

TEST(EnvFactoryTest, MalformedSpecsAreInvalidArgument) {
  EXPECT_LFD_ERROR(parse_env_spec("point_reach"), LFD_E_INVALID_ARGUMENT, "has no prefix");
  EXPECT_LFD_ERROR(parse_env_spec(""), LFD_E_INVALID_ARGUMENT, "has no prefix");
  EXPECT_LFD_ERROR(parse_env_spec(":point_reach"), LFD_E_INVALID_ARGUMENT, "prefix ''");
  EXPECT_LFD_ERROR(parse_env_spec("builtin:"), LFD_E_INVALID_ARGUMENT, "name ''");
  EXPECT_LFD_ERROR(parse_env_spec("../lib:x"), LFD_E_INVALID_ARGUMENT, "prefix '../lib'");
  EXPECT_LFD_ERROR(parse_env_spec("builtin:point reach"), LFD_E_INVALID_ARGUMENT,
                   "name 'point reach'");
  EXPECT_LFD_ERROR(parse_env_spec("builtin:point_reach?radius"), LFD_E_INVALID_ARGUMENT,
                   "'radius' has no '='");
  EXPECT_LFD_ERROR(parse_env_spec("builtin:point_reach?Radius=1"), LFD_E_INVALID_ARGUMENT,
                   "'Radius' is not valid");
}

TEST(EnvFactoryTest, MakesEachBuiltin) {
  for (const std::string& name : builtin_env_names()) {
    std::unique_ptr<Env> env = make_env(name, {});
    ASSERT_NE(env, nullptr);
    EXPECT_EQ(env->spec().name, name);
  }
  EXPECT_EQ(builtin_env_names(), (std::vector<std::string>{
                                     "builtin:mountain_car", "builtin:pendulum",
                                     "builtin:point_reach"}));
}

TEST(EnvFactoryTest, QueryOptionsApplyAndNameIsCanonical) {
  auto env = make_env("builtin:mountain_car?reward=sparse&actions=continuous", {});
  EXPECT_EQ(env->spec().name, "builtin:mountain_car?actions=continuous&reward=sparse");
  EXPECT_FALSE(env->spec().act_space.is_discrete());
  EXPECT_EQ(env->spec().horizon, 999u);
  // Default values are left out of the canonical name.
  env = make_env("builtin:mountain_car?actions=discrete&reward=sparse", {});
  EXPECT_EQ(env->spec().name, "builtin:mountain_car?reward=sparse");
  env = make_env("builtin:point_reach?radius=0.10&horizon=50", {});
  EXPECT_EQ(env->spec().name, "builtin:point_reach?radius=0.1");
  // The canonical name makes the same env again.
  auto again = make_env(env->spec().name, {});
  EXPECT_EQ(again->spec().name, env->spec().name);
}

TEST(EnvFactoryTest, SpecKeysWinOverConfig) {
  Config cfg{{"reward", "dense"}, {"horizon", "70"}};
  auto env = make_env("builtin:point_reach?reward=sparse", cfg);
  EXPECT_EQ(env->spec().horizon, 70u);
  EXPECT_EQ(env->spec().name, "builtin:point_reach?horizon=70");
  env = make_env("builtin:point_reach", cfg);
  EXPECT_EQ(env->spec().name, "builtin:point_reach?horizon=70&reward=dense");
}

TEST(EnvFactoryTest, UnknownBuiltinListsTheKnownOnes) {
  EXPECT_LFD_ERROR(make_env("builtin:cartpole", {}), LFD_E_NOT_FOUND,
                   "no built-in environment 'builtin:cartpole'; known: builtin:mountain_car, "
                   "builtin:pendulum, builtin:point_reach");
}

TEST(EnvFactoryTest, UnknownKeyNamesTheValidOnes) {
  EXPECT_LFD_ERROR(make_env("builtin:point_reach?radious=0.1", {}), LFD_E_CONFIG,
                   "env 'builtin:point_reach': unknown config key 'radious'; valid keys: "
                   "horizon, radius, reward");
  // A key from cfg is checked the same way.
  EXPECT_LFD_ERROR(make_env("builtin:pendulum", Config{{"lr", "3"}}), LFD_E_CONFIG,
                   "unknown config key 'lr'; valid keys: horizon");
}

TEST(EnvFactoryTest, BadValuesAreConfigErrors) {
  EXPECT_LFD_ERROR(make_env("builtin:mountain_car?actions=box", {}), LFD_E_CONFIG,
                   "'actions' = 'box' is not one of: discrete, continuous");
  EXPECT_LFD_ERROR(make_env("builtin:point_reach?radius=2", {}), LFD_E_CONFIG,
                   "'radius' = 2 is outside");
  EXPECT_LFD_ERROR(make_env("builtin:point_reach?horizon=ten", {}), LFD_E_CONFIG,
                   "'horizon' = 'ten' is not an integer");
  EXPECT_LFD_ERROR(make_env("builtin:pendulum?horizon=10", {}), LFD_E_CONFIG,
                   "'horizon' = 10 is outside [20,");
}

TEST(EnvFactoryTest, OtherPrefixesNeedAnAdapter) {
  // The unit-test binary has no adapter beside it.
  EXPECT_LFD_ERROR(make_env("nosuchsim:hopper", {}), LFD_E_UNSUPPORTED,
                   "env prefix 'nosuchsim:' needs the adapter library liblfd_nosuchsim.so, which "
                   "was not found in");
  EXPECT_LFD_ERROR(make_env("nosuchsim:cartpole?x=1", {}), LFD_E_UNSUPPORTED,
                   "set LFD_ADAPTER_PATH to the directory that holds it");
}

}  // namespace
}  // namespace lfd
