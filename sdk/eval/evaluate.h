// The evaluation protocol and the demonstration recorder: both roll a policy
// (or an env's scripted expert) out in an Env.
#ifndef LFD_SDK_EVAL_EVALUATE_H_
#define LFD_SDK_EVAL_EVALUATE_H_

#include <cstdint>

#include "core/progress.h"
#include "data/boost.h"
#include "data/dataset.h"
#include "env/env.h"
#include "policy/policy.h"

namespace lfd {

struct EvalResult {
  uint32_t episodes = 0;
  double mean_return = 0, std_return = 0, success_rate = 0, mean_length = 0;
};

// Episodes that never end stop here when the env has no horizon.
constexpr uint32_t kDefaultEvalStepLimit = 10000;

// Throws LFD_E_DIMENSION when the policy and env disagree.
void check_compatible(const Policy& policy, const Env& env);

// Runs `episodes` deterministic episodes; episode i is reset with seed + i.
EvalResult evaluate(const Policy& policy, Env& env, uint32_t episodes, uint64_t seed,
                    ProgressReporter* progress = nullptr);

struct RecordOptions {
  uint32_t episodes = 10;
  uint64_t seed = 0;
  int32_t quality_level = 0;
  bool only_successful = false;
  float noise = 0.0f;
  uint32_t max_attempts = 0;  // 0 = 100 * episodes
  float random_prob = 0.0f;   // epsilon: per step, a uniform random action instead
  uint64_t max_steps = 0;     // stop at this many recorded steps in all (0 = none)
};

// Appends episodes of `policy` (nullptr: the env's expert) with action noise
// to `ds`: box actions get N(0, (noise * (high - low) / 2)^2) per coordinate
// (noise itself as the std when unbounded), then are clipped; discrete
// actions are replaced by a uniform choice with probability `noise`. Then,
// with probability `random_prob` per step, the whole action is replaced by a
// uniform random one (box: uniform in [low, high]; discrete: uniform choice),
// drawn from its own stream so that random_prob = 0 leaves the noise as before.
// At random_prob = 1 the policy is never called, and an env without a
// scripted expert needs no policy.
void record(Env& env, const Policy* policy, const RecordOptions& opt, Dataset& ds,
            ProgressReporter* progress = nullptr);

// IRPO's boosting by rollouts (data/boost.h): `episodes` deterministic
// episodes of `policy` (nullptr: the env's expert; 0 episodes: as many as d
// holds), episode i reset with seed + i, then boost_dataset(d, them, o).
// Checks o and d before rolling out; d is unchanged when anything fails.
BoostStats boost_from_rollouts(Env& env, const Policy* policy, Dataset& d, const BoostOptions& o,
                               uint32_t episodes, uint64_t seed,
                               ProgressReporter* progress = nullptr);

}  // namespace lfd

#endif  // LFD_SDK_EVAL_EVALUATE_H_
