// SPRINQL's reference reward (Hoang, Mai, Varakantham, NeurIPS 2024, §3.4):
// a reward r(s, a) learned from ranked quality levels so that segments of
// better levels earn more, and the per-level weights made from it. Used by
// `sprinql` (weights and the reward regularizer) and by `bc` with
// level_weights=auto (W-BC).
//
// r(s, a) = 2 (0.1 + sigmoid(f(s, a))) in (0.2, 2.2), f an MLP on
// [normalized observation; action in [-1, 1]]. Each step draws `segments`
// windows of `segment_length` consecutive steps from each level's episodes
// (episodes shorter than that give none; the length is cut to the shortest
// episode when every episode is shorter), perturbs them (state += noise *
// state * N(0,1), action += noise * N(0,1), as the authors' code), and
// minimizes one of:
//   exp_margin (the authors' code): mean over all ordered segment pairs of
//     exp(-(R_i - R_j) exp(max(l_i - l_j, 0))), R the segment's mean reward,
//     l the level's goodness (0 worst .. N-1 best);
//   bradley_terry (the paper's Eq. 7): -mean over pairs from different
//     levels of log sigmoid(R_better - R_worse), R the segment's sum;
// plus smooth_coef times the within-segment term, the mean squared
// difference of r between the segment's steps.
#ifndef LFD_SDK_LEARNERS_REFERENCE_REWARD_H_
#define LFD_SDK_LEARNERS_REFERENCE_REWARD_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/rng.h"
#include "data/state_archive.h"
#include "data/transitions.h"
#include "nn/adam.h"
#include "nn/mlp.h"

namespace lfd {

struct ReferenceRewardOptions {
  std::vector<uint32_t> hidden = {256};
  float lr = 5e-3f;
  uint64_t steps = 10000;
  uint32_t segments = 32;        // per level and step
  uint32_t segment_length = 50;
  float state_noise = 0.1f, action_noise = 0.1f;
  bool bradley_terry = false;    // false: exp_margin
  float smooth_coef = 1.0f;
};

// Reads reward_hidden, reward_lr, reward_steps, reward_segments,
// reward_segment_length, reward_state_noise, reward_action_noise,
// reward_loss (exp_margin | bradley_terry) and reward_smooth_coef.
ReferenceRewardOptions read_reference_reward_options(ConfigReader& r);

// The ranked data the reward trains on: transitions (normalized
// observations, actions in [-1, 1]) and, per rank (0 = best), the columns of
// its level's transitions.
struct RankedTransitions {
  const Transitions* data = nullptr;
  const LevelSampler* levels = nullptr;
};

class ReferenceReward {
 public:
  ReferenceReward() = default;
  // Builds the network and the segment windows. LFD_E_STATE when a level
  // has no episode at all.
  ReferenceReward(const ReferenceRewardOptions& o, const RankedTransitions& data, Rng& rng);

  // One gradient step; returns the loss. Throws LFD_E_NUMERIC if it is not finite.
  double step(Rng& rng);
  uint64_t steps_done() const { return steps_; }
  bool finished() const { return steps_ >= opt_.steps; }
  uint32_t segment_length() const { return length_; }

  // r(s, a) for inputs sa ((obs + act) x B), 1 x B.
  void reward(const nn::Matrix& sa, nn::RowVector* out) const;
  // r at every transition of the data (1 x N).
  nn::RowVector reward_of_data() const;
  // The mean reward of each level's transitions, by rank.
  std::vector<double> level_means() const;
  // The paper's weights w_i = mean_i / sum_j mean_j (sum to 1).
  static std::vector<double> normalized(const std::vector<double>& means);

  const nn::Mlp& net() const { return net_; }
  // Network "<prefix>net", Adam "<prefix>adam", step count "<prefix>steps".
  void describe(StateArchive& ar, const std::string& prefix);

 private:
  // The inputs of one step's segments: columns [segment 0's steps, ...].
  void draw(Rng& rng);

  ReferenceRewardOptions opt_;
  RankedTransitions data_;
  uint32_t length_ = 0;
  std::vector<std::vector<uint32_t>> starts_;  // per rank: first columns of valid windows
  nn::Mlp net_;
  nn::Adam adam_;
  uint64_t steps_ = 0;
  // Scratch.
  nn::Matrix x_, grad_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_REFERENCE_REWARD_H_
