// Test data of the ranked-data learners (sprinql, dwbc, demodice, W-BC):
// demonstrations of builtin:point_reach at three quality levels: level 0 is
// the scripted expert with a little noise; levels 1 and 2 replace its action
// by a uniform random one with probability 0.6 and 0.85 per step (a
// distracted demonstrator). The mode of every level's actions is the
// expert's, their mean is shrunk towards 0: a regression on all the data
// moves too timidly to reach the goal in time, a method that finds where
// the demonstrations concentrate does not.
#ifndef LFD_TESTS_UNIT_LEARNERS_RANKED_DEMOS_H_
#define LFD_TESTS_UNIT_LEARNERS_RANKED_DEMOS_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/rng.h"
#include "data/dataset.h"
#include "env/env.h"
#include "eval/evaluate.h"

namespace lfd::testing {

inline Dataset ranked_point_reach(Env& env, int expert_episodes, int level1_episodes,
                                  int level2_episodes, uint64_t seed) {
  const EnvSpec& sp = env.spec();
  Dataset ds(sp.obs_dim, sp.act_space);
  ds.fields() = sp.fields;
  ds.set_env(sp.name);
  Rng rng(seed);
  std::vector<float> obs(sp.obs_dim), act(2);
  const int counts[3] = {expert_episodes, level1_episodes, level2_episodes};
  const double eps[3] = {0.0, 0.6, 0.85};
  uint64_t episode_seed = seed * 1000;
  for (int level = 0; level < 3; ++level) {
    for (int e = 0; e < counts[level]; ++e) {
      env.reset(episode_seed++, obs.data());
      Episode ep;
      ep.quality_level = level;
      ep.obs = obs;
      for (;;) {
        env.expert_act(obs.data(), act.data());
        const bool random = rng.uniform() < eps[level];
        for (float& a : act)
          a = random ? static_cast<float>(rng.uniform(-1.0, 1.0))
                     : std::max(-1.0f, std::min(1.0f, a + static_cast<float>(0.1 * rng.normal())));
        const StepResult r = env.step(act.data(), obs.data());
        ep.act.insert(ep.act.end(), act.begin(), act.end());
        ep.rew.push_back(r.reward);
        ep.obs.insert(ep.obs.end(), obs.begin(), obs.end());
        if (r.end_flags) {
          ep.end_flags = r.end_flags;
          break;
        }
      }
      ds.add_episode(ep);
    }
  }
  return ds;
}

// Continuous mountain car ranked by quality: `expert` episodes of the
// scripted expert with noise 0.2, then 10 with 85% and 20 with 95% uniform
// random actions per step (which mostly fail to reach the flag).
inline Dataset ranked_mountain_car(Env& env, uint32_t expert = 2) {
  Dataset ds(env.spec().obs_dim, env.spec().act_space);
  const float eps[3] = {0.0f, 0.85f, 0.95f};
  const uint32_t episodes[3] = {expert, 10, 20};
  for (int level = 0; level < 3; ++level) {
    RecordOptions o;
    o.episodes = episodes[level];
    o.seed = 100u * static_cast<uint64_t>(level);
    o.quality_level = level;
    o.noise = level == 0 ? 0.2f : 0.0f;
    o.random_prob = eps[level];
    record(env, nullptr, o, ds, nullptr);
  }
  return ds;
}

}  // namespace lfd::testing

#endif  // LFD_TESTS_UNIT_LEARNERS_RANKED_DEMOS_H_
