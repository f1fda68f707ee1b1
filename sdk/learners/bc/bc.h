// Behavior cloning: supervised regression (MSE or Gaussian NLL with an
// entropy bonus) or classification (cross-entropy) of demonstrated actions,
// minibatch Adam, a validation split with early stopping, and optional
// per-quality-level weights (W-BC).
#ifndef LFD_SDK_LEARNERS_BC_BC_H_
#define LFD_SDK_LEARNERS_BC_BC_H_

#include <exception>
#include <map>
#include <string>
#include <vector>

#include "core/normalizer.h"
#include "core/rng.h"
#include "data/transitions.h"
#include "learners/curve.h"
#include "learners/learner.h"
#include "nn/adam.h"
#include "nn/mlp.h"

namespace lfd {

class BcLearner : public Learner {
 public:
  explicit BcLearner(const Config& cfg);

  std::string algorithm() const override { return "bc"; }
  bool replicable() const override { return true; }
  TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) override;
  uint64_t steps_done() const override { return steps_; }
  bool finished() const override;
  uint64_t default_budget() const override { return max_steps_; }
  bool trained() const override { return steps_ > 0; }
  PolicySnapshot export_policy() const override;

  enum class Loss { kMse, kGaussianNll, kCrossEntropy };
  Loss loss_kind() const { return loss_; }
  // Validation loss of the best parameters so far (NaN before the first epoch).
  double best_validation_loss() const { return best_val_; }
  // Mean training loss of the last whole epoch (NaN before), and the epochs done.
  double last_train_loss() const { return last_train_loss_; }
  uint64_t epochs() const { return iteration_; }

 protected:
  void describe_state(StateArchive& ar) override;

 private:
  void prepare();  // builds data, split, normalizer, networks (once)
  // A replica's first iteration in this process: rank 0's parameters (fresh)
  // or a check that every rank holds the same ones (resumed), and a check
  // that every rank holds the same demonstrations.
  void sync_replicas();
  // One gradient step's loss and gradients on idx; a replica's averaged
  // over the ranks, with every rank's outcome (and `pending`) agreed on.
  double step_loss(const uint32_t* idx, size_t n, std::exception_ptr pending);
  // Records the curve row (rank 0), then a replica's parameter checksum.
  void finish_iteration(double train_loss, double validation_loss, bool record);
  // Loss (and gradients into pi_ and log_std_grad_ when train) on columns idx.
  double batch_loss(const uint32_t* idx, size_t n, bool train);
  double validation_loss();
  void end_epoch(TrainReport& report);
  // The learning curve's row after an epoch (or the last, partial one).
  void record_curve(double train_loss, double validation_loss);

  // Config.
  Loss loss_ = Loss::kMse;
  std::string loss_name_;
  std::vector<uint32_t> hidden_;
  Activation activation_ = Activation::kRelu;
  bool layer_norm_ = false;
  nn::Adam::Options adam_opt_;
  uint32_t batch_size_ = 256;
  uint64_t max_steps_ = 20000;
  double val_fraction_ = 0.1;
  uint32_t patience_ = 20;
  double entropy_coef_ = 1e-3;
  bool state_std_ = false;
  double log_std_init_ = -0.5, log_std_min_ = -5.0, log_std_max_ = 2.0;
  std::string squash_opt_;
  bool normalize_obs_ = true;
  std::map<int32_t, double> level_weights_;
  std::vector<int64_t> levels_;  // empty = all
  uint64_t seed_ = 0;
  CurveOptions curve_opt_;

  // State.
  bool prepared_ = false;
  Rng rng_;
  Transitions data_;
  std::vector<float> weights_;  // per transition (empty = uniform)
  std::vector<uint32_t> val_idx_;
  EpochSampler sampler_;
  RunningNormalizer norm_;
  bool squash_ = false;
  ActionSpace act_space_;
  uint32_t obs_dim_ = 0;
  nn::Mlp pi_;
  nn::Adam adam_;
  CurveRecorder curve_;
  nn::Vector log_std_, log_std_grad_;
  nn::Adam adam_log_std_;
  nn::Vector best_params_, best_log_std_;
  bool has_best_ = false;
  double best_val_ = NAN, last_train_loss_ = NAN;
  uint64_t steps_ = 0, iteration_ = 0, bad_epochs_ = 0;
  double epoch_loss_sum_ = 0;
  uint64_t epoch_batches_ = 0;
  // Scratch.
  nn::Matrix xb_, ab_, target_, grad_, grad_tmp_;
  nn::Vector wb_;
  std::vector<float> reduce_;
  std::vector<int32_t> labels_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_BC_BC_H_
