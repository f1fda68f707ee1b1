#include "rl/gae.h"

#include <cstddef>

#include "core/error.h"

namespace lfd::rl {

void compute_gae(const GaeInput& in, float gamma, float lambda, float* advantages,
                 float* returns) {
  if (!in.rewards || !in.values || !in.end_flags || !in.final_values || !in.last_values ||
      !advantages || !returns)
    fail(LFD_E_INVALID_ARGUMENT, "compute_gae: every array must be non-NULL");
  if (!(gamma >= 0.0f && gamma <= 1.0f) || !(lambda >= 0.0f && lambda <= 1.0f))
    fail(LFD_E_INVALID_ARGUMENT, "compute_gae: gamma (%g) and lambda (%g) must be in [0, 1]",
         static_cast<double>(gamma), static_cast<double>(lambda));
  const size_t n = in.envs;
  for (size_t i = 0; i < n; ++i) {
    float next_adv = 0.0f;
    for (size_t t = in.steps; t-- > 0;) {
      const size_t k = t * n + i;
      const uint32_t f = in.end_flags[k];
      float next_value;
      bool cut = true;
      if (f & LFD_END_TERMINATED) {
        next_value = 0.0f;
      } else if (f & LFD_END_TRUNCATED) {
        next_value = in.final_values[k];
      } else {
        next_value = t + 1 < in.steps ? in.values[k + n] : in.last_values[i];
        cut = t + 1 >= in.steps;
      }
      const float delta = in.rewards[k] + gamma * next_value - in.values[k];
      const float a = delta + (cut ? 0.0f : gamma * lambda * next_adv);
      advantages[k] = a;
      returns[k] = a + in.values[k];
      next_adv = a;
    }
  }
}

}  // namespace lfd::rl
