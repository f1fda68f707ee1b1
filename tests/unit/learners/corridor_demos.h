// Test data shared by the VINS tests: noisy-expert demonstrations on
// builtin:point_reach that cover only a corridor of the start space.
#ifndef LFD_TESTS_UNIT_LEARNERS_CORRIDOR_DEMOS_H_
#define LFD_TESTS_UNIT_LEARNERS_CORRIDOR_DEMOS_H_

#include <algorithm>
#include <vector>

#include "core/rng.h"
#include "data/dataset.h"
#include "env/env.h"

namespace lfd::testing {

// point_reach state: px py vx vy gx gy t; the corridor's goal.
constexpr double kGoalX = 0.5, kGoalY = 0.0;

// Noisy-expert demonstrations (action noise N(0, 0.3^2), clipped) towards
// the goal (kGoalX, kGoalY), starting at rest in the strip x in [-0.9, -0.6],
// y in [-0.3, 0.3]; successful episodes only. The demonstrated states cover a
// corridor to the left of the goal.
inline Dataset corridor_demos(Env& env, int episodes, uint64_t seed) {
  const EnvSpec& sp = env.spec();
  Dataset ds(sp.obs_dim, sp.act_space);
  ds.fields() = sp.fields;
  Rng rng(seed);
  std::vector<float> obs(sp.obs_dim), act(2);
  for (int made = 0, tries = 0; made < episodes && tries < 10 * episodes; ++tries) {
    env.reset(seed + tries, obs.data());
    const double s[7] = {rng.uniform(-0.9, -0.6), rng.uniform(-0.3, 0.3), 0, 0, kGoalX, kGoalY, 0};
    env.set_state(s, obs.data());
    Episode ep;
    ep.quality_level = 0;
    ep.obs = obs;
    for (;;) {
      env.expert_act(obs.data(), act.data());
      for (float& a : act)
        a = std::max(-1.0f, std::min(1.0f, a + static_cast<float>(0.3 * rng.normal())));
      const StepResult r = env.step(act.data(), obs.data());
      ep.act.insert(ep.act.end(), act.begin(), act.end());
      ep.rew.push_back(r.reward);
      ep.obs.insert(ep.obs.end(), obs.begin(), obs.end());
      if (r.end_flags) {
        ep.end_flags = r.end_flags;
        break;
      }
    }
    if (!ep.success()) continue;
    ds.add_episode(ep);
    ++made;
  }
  return ds;
}

}  // namespace lfd::testing

#endif  // LFD_TESTS_UNIT_LEARNERS_CORRIDOR_DEMOS_H_
