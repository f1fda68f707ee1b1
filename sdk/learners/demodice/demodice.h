// DemoDICE (Kim, Seo, Lee, Jeon, Hwang, Yang, Kim, ICLR 2022) as the SPRINQL
// comparison uses it: D_E the best level, D_U every level. A discriminator
// c(s, a) separates D_E from D_U and gives the reward r = log(d_E / d_U);
// nu(s) solves the convex dual
//   min_nu (1 - gamma) E_{s0}[nu(s0)] + (1 + alpha) log E_{D_U}[exp(A / (1 + alpha))],
//   A = r + gamma nu(s') - nu(s);
// the policy is weighted BC on D_U with w proportional to exp(A / (1 + alpha)).
// One joint step of the three networks per batch, gradient penalties on the
// discriminator (0.1, one-centred) and on nu (1e-4, squared norm), as the
// authors' code. docs/learners/demodice.md.
#ifndef LFD_SDK_LEARNERS_DEMODICE_DEMODICE_H_
#define LFD_SDK_LEARNERS_DEMODICE_DEMODICE_H_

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

class DemoDiceLearner : public Learner {
 public:
  explicit DemoDiceLearner(const Config& cfg);

  std::string algorithm() const override { return "demodice"; }
  TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) override;
  uint64_t steps_done() const override { return steps_; }
  bool finished() const override { return prepared_ && steps_ >= max_steps_; }
  uint64_t default_budget() const override { return max_steps_; }
  bool trained() const override { return steps_ > 0; }
  PolicySnapshot export_policy() const override;

  // Mean reward r = log(d_E / d_U) over the expert and over the other
  // transitions (tests).
  void mean_reward(double* expert, double* other) const;

 protected:
  void describe_state(StateArchive& ar) override;

 private:
  void prepare();
  void step();

  // Config.
  std::vector<uint32_t> hidden_;
  float lr_ = 3e-4f, gamma_ = 0.99f, alpha_ = 0.0f, gp_c_ = 0.1f, gp_nu_ = 1e-4f;
  uint32_t batch_ = 512;
  uint64_t max_steps_ = 2000000, seed_ = 0;
  CurveOptions curve_opt_;

  // State.
  bool prepared_ = false;
  OfflineActorData d_;
  LevelSampler expert_, union_;
  std::vector<uint32_t> initial_;  // columns of first steps (the s0 of D_U)
  rl::SquashedGaussianActor actor_;
  nn::Mlp cost_, nu_;
  nn::Adam actor_adam_, cost_adam_, nu_adam_;
  Rng rng_;
  uint64_t steps_ = 0, iteration_ = 0;
  double last_c_loss_ = NAN, last_nu_loss_ = NAN, last_actor_loss_ = NAN;
  CurveRecorder curve_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_DEMODICE_DEMODICE_H_
