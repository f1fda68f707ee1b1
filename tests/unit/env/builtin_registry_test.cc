#include "env/builtin_registry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "unit/env/env_test_util.h"

namespace lfd {
namespace {

TEST(BuiltinRegistryTest, TasksAreSortedAndMakeTheirEnv) {
  const auto& tasks = builtin_tasks();
  ASSERT_EQ(tasks.size(), 3u);
  for (size_t i = 1; i < tasks.size(); ++i)
    EXPECT_LT(std::string(tasks[i - 1].name), std::string(tasks[i].name));
  for (const auto& t : tasks)
    EXPECT_EQ(t.make({})->spec().name, std::string("builtin:") + t.name);
}

TEST(BuiltinRegistryTest, UnknownNameIsNotFound) {
  EXPECT_LFD_ERROR(make_builtin_env("hopper", {}), LFD_E_NOT_FOUND,
                   "known: builtin:mountain_car, builtin:pendulum, builtin:point_reach");
}

TEST(BuiltinRegistryTest, SpecNameListsOptionsInKeyOrder) {
  EXPECT_EQ(builtin_spec_name("x", {}), "builtin:x");
  EXPECT_EQ(builtin_spec_name("x", {{"b", "2"}, {"a", "1"}}), "builtin:x?a=1&b=2");
}

TEST(BuiltinRegistryTest, WrapAngle) {
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(wrap_angle(2 * pi + 0.5), 0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(-2 * pi - 0.5), -0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(pi + 0.25), -pi + 0.25, 1e-12);
  for (double a = -20; a < 20; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -pi);
    EXPECT_LT(w, pi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
  }
}

TEST(BuiltinRegistryTest, ConfigOwner) {
  EXPECT_EQ(builtin_config_owner("pendulum"), "env 'builtin:pendulum'");
}

}  // namespace
}  // namespace lfd
