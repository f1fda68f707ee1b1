// Prints the scripted experts' success rate, return and episode length per
// noise level: the source of the numbers in docs/envs.md. Disabled because
// it only reports; run it with
//   build/<dir>/tests/lfd_env_tests --gtest_also_run_disabled_tests
//       --gtest_filter='*ExpertStats*'
#include <gtest/gtest.h>

#include <cstdio>

#include "env/env.h"
#include "unit/env/env_test_util.h"

namespace lfd {
namespace {

TEST(BuiltinExpertStatsTest, DISABLED_PrintExpertStats) {
  const char* specs[] = {"builtin:point_reach", "builtin:mountain_car",
                         "builtin:mountain_car?actions=continuous", "builtin:pendulum"};
  const double noises[] = {0.0, 0.1, 0.3, 0.5, 1.0};
  const int episodes = 200;
  std::printf("| env | noise | success | mean return | mean length |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const char* spec : specs) {
    auto env = make_env(spec, {});
    for (double noise : noises) {
      const envtest::Summary s = envtest::evaluate_expert(*env, episodes, noise);
      std::printf("| %s | %.1f | %.3f | %.1f | %.1f |\n", spec, noise, s.success_rate,
                  s.mean_return, s.mean_length);
    }
  }
  std::printf("(%d episodes each, reset seeds 1000.., noise seeds 7777..)\n", episodes);
}

}  // namespace
}  // namespace lfd
