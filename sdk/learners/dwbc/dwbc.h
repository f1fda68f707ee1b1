// DWBC, discriminator-weighted behavior cloning (Xu, Zhan, Yin, Qin, ICML
// 2022), as the SPRINQL comparison uses it: the best level is the expert set
// D_E, every other level merged is the supplementary set D_O (the ranking
// among them is not used). A discriminator d(s, a, log pi) learns by
// positive-unlabeled learning which pairs are expert-like; the policy is BC
// on D_E and D_O with weights from d. docs/learners/dwbc.md has the keys
// and where this follows the authors' code.
#ifndef LFD_SDK_LEARNERS_DWBC_DWBC_H_
#define LFD_SDK_LEARNERS_DWBC_DWBC_H_

#include <string>
#include <vector>

#include "core/rng.h"
#include "data/transitions.h"
#include "learners/curve.h"
#include "learners/learner.h"
#include "learners/offline_actor_data.h"
#include "nn/adam.h"
#include "nn/mlp.h"
#include "rl/squashed_actor.h"

namespace lfd {

class DwbcLearner : public Learner {
 public:
  explicit DwbcLearner(const Config& cfg);

  std::string algorithm() const override { return "dwbc"; }
  TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) override;
  uint64_t steps_done() const override { return steps_; }
  bool finished() const override { return prepared_ && steps_ >= max_steps_; }
  uint64_t default_budget() const override { return max_steps_; }
  bool trained() const override { return steps_ > 0; }
  PolicySnapshot export_policy() const override;

  // d on (s, a) of the data at the current policy (normalized states, unit
  // actions), for tests: the mean over the expert and the other transitions.
  void mean_discriminator(double* expert, double* other);

 protected:
  void describe_state(StateArchive& ar) override;

 private:
  void prepare();
  void step();
  // d(s, a, log pi per dim) for a batch: forward through the two branches
  // and the head (kept for backward); values clipped to [0.1, 0.9].
  nn::RowVector discriminator(const nn::Matrix& s, const nn::Matrix& a,
                              const nn::Matrix& logp_dim);
  // Accumulates the gradient of a loss with dL/dd (zero where d was clipped).
  void discriminator_backward(const nn::RowVector& dd);

  // Config.
  std::vector<uint32_t> hidden_;
  float lr_ = 1e-4f, policy_wd_ = 5e-3f, alpha_ = 7.5f, eta_ = 0.5f;
  uint32_t batch_ = 256, d_every_ = 100;
  bool pu_ = true;
  uint64_t max_steps_ = 500000, seed_ = 0;
  CurveOptions curve_opt_;

  // State.
  bool prepared_ = false;
  OfflineActorData d_;
  uint32_t obs_dim_ = 0, act_dim_ = 0;
  LevelSampler expert_, other_;
  rl::SquashedGaussianActor actor_;
  nn::Mlp branch_sa_, branch_lp_, head_;  // (s, a) -> 128, log pi -> 128, 256 -> 256 -> 1
  nn::Adam actor_adam_, d_adam_;
  Rng rng_;
  uint64_t steps_ = 0, iteration_ = 0;
  double last_policy_loss_ = NAN, last_d_loss_ = NAN;
  CurveRecorder curve_;
  // Scratch of the pending discriminator pass.
  nn::RowVector raw_d_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_DWBC_DWBC_H_
