// IRPO (Gong et al., "Iterative Regularized Policy Optimization with
// Imperfect Demonstrations", ICML 2024) and, with one iteration and no
// boosting, its KL-regularized baselines (VPT: fixed lambda; TGRL-style:
// lambda annealed to 0; PROTO-style: towards an EMA of the policy).
//
// Iteration k = 1..K, each a sequence of phases and every phase boundary a
// resume point:
//   clone   a fresh actor-critic, observation statistics seeded with D_{k-1},
//           behavior cloning on D_{k-1} (Gaussian NLL with an entropy weight,
//           a validation split, the best-validation weights; learners/bc_init)
//           -> pi_BC; pi_BC evaluated and kept as the best policy so far;
//   warmup  PPO updates of the value network alone (the actor frozen) on
//           rollouts of pi_BC;
//   rl      PPO with the penalty lambda KL(pi_BC || pi_theta) (rl/ppo_update's
//           KL hook: fixed, linear or EMA); every eval_every updates and at the
//           end the policy is evaluated and kept when it beats the best;
//   boost   the best policy rolled out (deterministic) and
//           D_k = D_{k-1} <-_f D'_k (data/boost.h).
// The env-step budget `steps` is split equally over the K iterations (the
// last takes the remainder), warmup_fraction of each for the warm-up; both
// phases run whole rollouts. Evaluation and boosting episodes are not
// counted. The exported policy is the best one. docs/learners/irpo.md has
// every key.
#ifndef LFD_SDK_LEARNERS_IRPO_IRPO_H_
#define LFD_SDK_LEARNERS_IRPO_IRPO_H_

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/normalizer.h"
#include "data/boost.h"
#include "learners/actor_critic_learner.h"
#include "rl/ppo_update.h"

namespace lfd {

// What one iteration did (one row of the learner's iteration table).
struct IrpoIterationRow {
  // D_{k-1}, cloned in this iteration.
  double demos = NAN, demo_steps = NAN, demo_length = NAN, demo_return = NAN, demo_success = NAN;
  double bc_return = NAN, bc_success = NAN;      // pi_BC evaluated
  double best_return = NAN, best_success = NAN;  // the kept policy evaluated
  double replaced = NAN, added = NAN, rejected = NAN;  // the boost
  double boosted_demos = NAN, boosted_length = NAN, boosted_success = NAN;  // D_k
};

class IrpoLearner : public ActorCriticLearner {
 public:
  enum class Phase : uint32_t { kClone = 0, kWarmup = 1, kRl = 2, kBoost = 3, kDone = 4 };

  explicit IrpoLearner(const Config& cfg);

  std::string algorithm() const override { return "irpo"; }
  TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) override;
  bool finished() const override { return phase_ == Phase::kDone; }
  // The env steps the phases will take: each phase's share of `steps`
  // rounded up to whole rollouts.
  uint64_t default_budget() const override;
  bool trained() const override { return has_best_; }
  bool unpaid_work_pending() const override { return phase_ == Phase::kBoost; }
  // The best policy (by evaluation), with the iteration table as metadata
  // "irpo_iterations" (one line per iteration, `key=value` pairs).
  PolicySnapshot export_policy() const override;

  Phase phase() const { return phase_; }
  uint32_t iteration_index() const { return k_; }  // 0-based, K when done
  const std::vector<IrpoIterationRow>& history() const { return history_; }
  // The policy of this iteration's behavior cloning (the KL reference).
  const rl::ActorCritic& reference() const { return ref_; }
  const rl::ActorCritic& best() const { return best_; }  // the best policy so far
  const rl::PpoStats& last_stats() const { return last_stats_; }
  // The iteration table as text (what export_policy stores).
  std::string history_text() const;

 private:
  void prepare() override;
  void describe_optimizer(StateArchive& ar, uint64_t t) override;
  uint64_t optimizer_steps() const override { return updater_.adam().t(); }
  void describe_state(StateArchive& ar) override;

  uint64_t iteration_budget(uint32_t k) const;
  uint64_t warmup_budget(uint32_t k) const;
  // "<phase> k/K" for progress reports.
  std::string stage_label(const char* phase) const;
  TrainReport clone(ProgressReporter& progress);
  TrainReport rollout_phase(ProgressReporter& progress);
  TrainReport boost(ProgressReporter& progress);
  // Deterministic evaluation of ac with obs statistics `norm` (eval_episodes
  // from the fixed evaluation seed).
  void evaluate_model(const rl::ActorCritic& ac, const RunningNormalizer& norm, double* ret,
                      double* success);
  // (success, return) or return alone, per select_by.
  bool beats_best(double ret, double success) const;
  void keep_as_best(double ret, double success);
  TrainReport phase_report(ProgressReporter& progress, double loss);
  // Fresh Adam for the RL phase and for the frozen-actor warm-up.
  void make_updaters();

  // Config.
  rl::PpoOptions ppo_;
  float lr_ = 3e-4f;
  bool lr_linear_ = true;
  uint32_t iterations_ = 3;
  double warmup_fraction_ = 0.1;
  rl::KlSchedule kl_template_;
  uint32_t eval_every_ = 10, eval_episodes_ = 10;
  bool select_by_success_ = false;
  BoostOptions boost_;
  bool boost_off_ = false;       // boost_by=off: D_k = D_{k-1} (the ablation)
  uint32_t boost_episodes_ = 0;  // 0 = as many as D_{k-1} holds
  bool clone_from_best_ = false;  // clone_from=best: iteration k > 1 fine-tunes the best policy

  // State.
  Phase phase_ = Phase::kClone;
  uint32_t k_ = 0;
  uint64_t phase_steps_ = 0, phase_updates_ = 0;
  rl::ActorCritic ref_, best_;
  RunningNormalizer best_norm_;
  bool has_best_ = false;
  double best_return_ = NAN, best_success_ = NAN;
  rl::KlSchedule kl_;
  rl::PpoUpdater updater_, warm_;
  rl::PpoStats last_stats_;
  std::vector<IrpoIterationRow> history_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_IRPO_IRPO_H_
