// Soft expert guidance (Jing, Ma, Huang et al., "Reinforcement Learning from
// Imperfect Demonstrations under Soft Expert Guidance", AAAI 2020): TRPO on
// the env's (sparse) reward subject to the demonstration discrepancy
// D(theta) <= d_k (rl/demo_discrepancy.h), the linearized problem solved
// through its one-constraint dual (rl/constrained_step.h), a line search
// that enforces the constraint, a recovery step (Adam on D until it is under
// d_k) when the trust region holds no feasible point, and the tolerance
// opened as d_{k+1} = (1 + eps) d_k (or the authors' code's schedules).
//
// Three baselines of the paper run on the same engine (mode): `penalty`
// (maximize the surrogate minus lambda D, lambda fixed or annealed
// linearly to 0), `imitate` (MMD-IL: minimize D alone, no reward) and
// `pofd` (Kang et al., ICML 2018: a discriminator between the policy's and
// the demonstrations' (s, a) pairs, the reward shaped to r - lambda log D).
// docs/learners/softguide.md has every key.
#ifndef LFD_SDK_LEARNERS_SOFTGUIDE_SOFTGUIDE_H_
#define LFD_SDK_LEARNERS_SOFTGUIDE_SOFTGUIDE_H_

#include <string>
#include <vector>

#include "learners/bc_init.h"
#include "learners/trpo/trpo.h"
#include "rl/constrained_step.h"
#include "rl/demo_discrepancy.h"

namespace lfd {

struct SoftguideStats {
  double discrepancy = NAN;  // D(theta_k) before the step
  double tolerance = NAN;    // d_k
  rl::ConstraintCase which = rl::ConstraintCase::kInactive;
  double nu = NAN;           // the dual's nu (constrained mode)
  uint32_t recovery_steps = 0;
  double disc_loss = NAN;          // POfD: the discriminator's loss
  double shaping = NAN;            // POfD: mean -lambda log D over the rollout
  double discrepancy_after = NAN;  // D after the step (or the recovery)
};

class SoftguideLearner : public TrpoLearner {
 public:
  enum class Mode { kConstrained, kPenalty, kImitate, kPofd };
  enum class Schedule { kGeometric, kLinear, kQuadratic };

  explicit SoftguideLearner(const Config& cfg);

  std::string algorithm() const override { return "softguide"; }
  // Its step, discrepancy and discriminator are not averaged over ranks yet.
  bool replicable() const override { return false; }
  void add_demonstrations(const Dataset& ds) override;

  // d_k of iteration k (0-based); with a relative tolerance, once the first
  // discrepancy is known.
  double tolerance(uint64_t k) const;
  const SoftguideStats& last_guidance() const { return guide_; }

 protected:
  void describe_state(StateArchive& ar) override;

 private:
  rl::TrpoStepStats policy_step(const rl::PolicyRef& p, const rl::SurrogateBatch& batch) override;
  void shape_rollout() override;
  std::function<void()> own_state_restorer() override;
  // POfD's discriminator (built once the shapes are known).
  void ensure_discriminator();
  std::vector<double> extra_curve_values() const override;
  // The demonstrations as the policy now sees them (the collector's
  // observation statistics; actions clipped into the bounds). LFD_E_STATE
  // without any.
  BcInitData demo_data() const;
  // The discrepancy on them.
  rl::DemoDiscrepancy discrepancy();
  // Adam on D (the policy network) until D < d or recovery_steps_.
  uint32_t recover(const rl::PolicyRef& p, rl::DemoDiscrepancy& disc, double d);

  Mode mode_ = Mode::kConstrained;
  rl::DiscrepancyOptions disc_;
  double d0_ = 0.1, rate_ = 0.01, d_max_ = 10.0;
  bool relative_ = true;
  double d_first_ = NAN;  // D of the first policy (relative tolerance)
  Schedule schedule_ = Schedule::kGeometric;
  uint32_t recovery_steps_ = 500;
  double recovery_lr_ = 1e-3;
  bool recovery_when_over_ = false;  // recovery_when=over
  double penalty_ = 1.0;
  bool penalty_linear_ = false;
  double pofd_coef_ = 0.1, pofd_lr_ = 3e-4;
  uint32_t pofd_steps_ = 10, pofd_batch_ = 256;
  std::vector<uint32_t> pofd_hidden_ = {64, 64};
  nn::Mlp pofd_net_;       // logit of "the pair is the policy's"
  nn::Adam pofd_adam_;
  SoftguideStats guide_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_SOFTGUIDE_SOFTGUIDE_H_
