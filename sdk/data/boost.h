// IRPO's boosting operator D <-_f tau (Gong et al., ICML 2024): a new
// trajectory tau replaces a demonstration tau' of D when f(tau') < f(tau);
// otherwise D is unchanged. Used by the irpo learner between its iterations
// and on its own by `lfd demos boost` / lfd_dataset_boost.
//
// The indicator f (BoostBy), compared lexicographically:
//   kLength      success first; among successes shorter is better (f = -length,
//                the paper's main setting); among failures (or on tasks that
//                never report success) higher return.
//   kReturn      higher return.
//   kSmoothness  success first; then lower mean squared action change
//                mean_t |a_t - a_{t-1}|^2 (f = -smoothness); then higher return.
//   kNone        no test: a candidate always replaces (the ablation "no f").
//
// Which demonstration a candidate competes with (BoostScope):
//   kKey     the demonstrations of the same key: the goal (the observation
//            field "desired_goal" or "goal", at the first step) or, without
//            one, the whole first observation, each value quantized to a grid
//            of `cell`. The worst demonstration of that key is replaced when
//            the candidate beats it; a key with no demonstration gets the
//            candidate added (the official code's per-goal table).
//   kGlobal  the worst demonstration of the whole dataset.
#ifndef LFD_SDK_DATA_BOOST_H_
#define LFD_SDK_DATA_BOOST_H_

#include <cstdint>
#include <string>
#include <vector>

#include "data/dataset.h"

namespace lfd {

enum class BoostBy { kLength, kReturn, kSmoothness, kNone };
enum class BoostScope { kKey, kGlobal };

struct BoostOptions {
  BoostBy by = BoostBy::kLength;
  BoostScope scope = BoostScope::kKey;
  double cell = 0.05;   // key grid (observation units); > 0
};

// "length" | "return" | "smoothness" | "none"; "key" | "global"
// (LFD_E_CONFIG naming the choices otherwise).
BoostBy parse_boost_by(const std::string& s);
BoostScope parse_boost_scope(const std::string& s);
const char* boost_by_name(BoostBy b);
const char* boost_scope_name(BoostScope s);

struct BoostStats {
  uint64_t candidates = 0, replaced = 0, added = 0, rejected = 0;
};

// True when `a` is strictly better than `b` under `by` (kNone: always).
bool boost_better(const Episode& a, const Episode& b, BoostBy by);
// The mean squared change of consecutive actions (0 for fewer than 2 steps).
double episode_smoothness(const Episode& ep, uint32_t act_dim);
// The quantized key of ep's start (see the header comment), as text.
std::string boost_key(const Dataset& d, const Episode& ep, double cell);

// LFD_E_INVALID_ARGUMENT for cell <= 0, LFD_E_STATE when d has an open
// episode (what boost_dataset checks first, for callers that check before
// they record candidates).
void check_boost(const Dataset& d, const BoostOptions& o);

// Boosts `d` with every episode of `candidates` in order (a replaced or
// added episode can itself be replaced by a later candidate). A replacing
// episode takes the replaced one's quality level; an added one gets level 0.
// LFD_E_DIMENSION when the spaces differ, LFD_E_STATE with an open episode,
// LFD_E_INVALID_ARGUMENT for cell <= 0; d unchanged on error.
BoostStats boost_dataset(Dataset& d, const Dataset& candidates, const BoostOptions& o);

}  // namespace lfd

#endif  // LFD_SDK_DATA_BOOST_H_
