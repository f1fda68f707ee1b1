// What the offline learners with a tanh-squashed actor share (sprinql,
// iqlearn, sqil, dwbc, demodice): the demonstrations as transitions with
// standardized observations and actions scaled into [-1, 1], and the policy
// snapshot of their actor.
#ifndef LFD_SDK_LEARNERS_OFFLINE_ACTOR_DATA_H_
#define LFD_SDK_LEARNERS_OFFLINE_ACTOR_DATA_H_

#include <string>
#include <vector>

#include "core/config.h"
#include "core/normalizer.h"
#include "data/dataset.h"
#include "data/policy_snapshot.h"
#include "data/transitions.h"
#include "rl/squashed_actor.h"

namespace lfd {

struct OfflineActorData {
  ActionSpace act_space;  // bounded box
  uint32_t obs_dim = 0, act_dim = 0;
  RunningNormalizer norm;  // applied to data.obs and data.next_obs
  Transitions data;        // actions in [-1, 1]
};

// The data of `demos`. The observation statistics come from the transitions
// whose level is in `stats_levels` (every transition when empty); the
// normalizer clips at +-100. LFD_E_STATE without transitions, LFD_E_CONFIG
// (naming `owner`) for actions without finite bounds.
OfflineActorData make_offline_actor_data(const std::vector<Dataset>& demos,
                                         const std::vector<int32_t>& stats_levels,
                                         const std::string& owner);

// The snapshot of `actor` trained on `d`: the normalizer, the actor's
// network as "pi" (Gaussian head with a state-dependent std, tanh squash
// into the bounds: it acts with tanh(mean)), the common and demonstration
// metadata and train_steps.
PolicySnapshot offline_actor_snapshot(const std::string& algorithm, const OfflineActorData& d,
                                      const rl::SquashedGaussianActor& actor,
                                      const Config& resolved, const std::vector<Dataset>& demos,
                                      uint64_t steps);

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_OFFLINE_ACTOR_DATA_H_
