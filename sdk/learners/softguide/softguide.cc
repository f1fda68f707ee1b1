#include "learners/softguide/softguide.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "data/transitions.h"
#include "learners/bc_init.h"
#include "nn/adam.h"

namespace lfd {
namespace {

const char* kOwner = "learner 'softguide'";
constexpr uint64_t kRngSalt = 0x534f'4654'4755'0001ull;
constexpr uint64_t kSubsetSalt = 0x534f'4654'4755'0002ull;

// The curve's columns after trpo's (docs/learners/softguide.md).
const std::vector<std::string> kExtraColumns = {
    "discrepancy", "tolerance", "case", "nu", "recovery_steps", "discrepancy_after"};

}  // namespace

SoftguideLearner::SoftguideLearner(const Config& cfg) : TrpoLearner(kOwner) {
  ConfigReader r(cfg, kOwner);
  const std::string mode =
      r.get_choice("mode", "constrained", {"constrained", "penalty", "imitate"});
  mode_ = mode == "constrained" ? Mode::kConstrained
          : mode == "penalty"   ? Mode::kPenalty
                                : Mode::kImitate;
  disc_.kind = rl::parse_discrepancy(r.get_choice("discrepancy", "mmd", {"mmd", "l2"}));
  disc_.bandwidth = r.get_double("mmd_bandwidth", 1.0, 1e-6, 1e6);
  disc_.samples = static_cast<uint32_t>(r.get_int("mmd_samples", 1024, 0, 1 << 20));
  d0_ = r.get_double("tolerance", 0.01, 0.0, 1e6);
  const std::string sched =
      r.get_choice("tolerance_schedule", "geometric", {"geometric", "linear", "quadratic"});
  schedule_ = sched == "geometric" ? Schedule::kGeometric
              : sched == "linear"  ? Schedule::kLinear
                                   : Schedule::kQuadratic;
  rate_ = r.get_double("tolerance_rate", 0.01, 0.0, 1e6);
  d_max_ = r.get_double("tolerance_max", 10.0, 0.0, 1e12);
  recovery_steps_ = static_cast<uint32_t>(r.get_int("recovery_steps", 500, 0, 1 << 24));
  recovery_lr_ = r.get_double("recovery_lr", 1e-3, 1e-8, 1.0);
  penalty_ = r.get_double("penalty_coef", 1.0, 0.0, 1e6);
  penalty_linear_ =
      r.get_choice("penalty_schedule", "fixed", {"fixed", "linear"}) == "linear";
  read_trpo_config(r, kRngSalt, kExtraColumns);
  if (mode_ == Mode::kConstrained && schedule_ == Schedule::kGeometric && d0_ == 0 &&
      rate_ > 0)
    fail(LFD_E_CONFIG, "%s: a geometric tolerance schedule from 'tolerance'=0 never opens; "
         "give 'tolerance' > 0 (or tolerance_schedule=linear|quadratic)", kOwner);
}

void SoftguideLearner::add_demonstrations(const Dataset& ds) {
  if (ds.action_space().is_discrete())
    fail(LFD_E_UNSUPPORTED, "%s: the demonstration discrepancy needs box actions; the "
         "dataset has %s", kOwner, ds.action_space().describe().c_str());
  Learner::add_demonstrations(ds);
}

double SoftguideLearner::tolerance(uint64_t k) const {
  const double kd = static_cast<double>(k);
  double d = d0_;
  switch (schedule_) {
    case Schedule::kGeometric: d = d0_ * std::pow(1.0 + rate_, kd); break;
    case Schedule::kLinear: d = d0_ + rate_ * kd; break;
    case Schedule::kQuadratic: d = d0_ + (rate_ * kd) * (rate_ * kd); break;
  }
  return std::min(d, d_max_);
}

rl::DemoDiscrepancy SoftguideLearner::discrepancy() {
  if (demos_.empty())
    fail(LFD_E_STATE, "%s needs demonstrations; call lfd_learner_add_demonstrations first",
         kOwner);
  const Transitions t = Transitions::from(demos_);
  const BcInitData d = bc_init_data(t, shape_.act_space,
                                    set_.collector.normalize_obs ? &collector_.obs_stats()
                                                                 : nullptr);
  rl::DemoDiscrepancy disc(disc_, d.obs, d.act);
  Rng subset(set_.seed ^ kSubsetSalt ^ iteration_);
  disc.resample(subset);
  return disc;
}

uint32_t SoftguideLearner::recover(const rl::PolicyRef& p, rl::DemoDiscrepancy& disc,
                                   double d) {
  nn::Adam::Options ao;
  ao.lr = static_cast<float>(recovery_lr_);
  nn::Adam adam(p.net->num_params(), ao);
  nn::Vector g;
  const Eigen::Index n_net = static_cast<Eigen::Index>(p.net->num_params());
  for (uint32_t k = 0; k < recovery_steps_; ++k) {
    const double v = disc.evaluate(p, &g);
    if (!std::isfinite(v))
      fail(LFD_E_NUMERIC, "%s: the discrepancy became %g in the recovery step", kOwner, v);
    if (v < d) return k;
    nn::Vector gn = g.head(n_net);
    adam.step(p.net->params(), gn);
  }
  return recovery_steps_;
}

rl::TrpoStepStats SoftguideLearner::policy_step(const rl::PolicyRef& p,
                                                const rl::SurrogateBatch& batch) {
  rl::DemoDiscrepancy disc = discrepancy();
  SoftguideStats g;
  g.tolerance = tolerance(iteration_);
  nn::Vector b;
  g.discrepancy = disc.evaluate(p, &b);
  rl::TrpoStepHooks hooks;
  rl::TrpoStepStats st;
  if (mode_ == Mode::kConstrained) {
    const double c = g.tolerance - g.discrepancy;
    rl::DualSolution sol;
    hooks.direction = rl::constrained_direction(b, c, &sol);
    // Every trial must keep D <= d_k, except when the whole trust region is
    // feasible (the authors' code checks nothing then).
    hooks.feasible = [&] {
      return sol.which == rl::ConstraintCase::kInactive || disc.evaluate(p) <= g.tolerance;
    };
    st = rl::trpo_step(p, batch, step_, hooks);
    g.which = sol.which;
    g.nu = sol.nu;
    g.recovery_steps = 0;
    if (sol.which == rl::ConstraintCase::kInfeasible)
      g.recovery_steps = recover(p, disc, g.tolerance);
  } else {
    double lambda = 1.0;
    rl::SurrogateBatch zero;
    const rl::SurrogateBatch* used = &batch;
    if (mode_ == Mode::kPenalty) {
      const double frac =
          static_cast<double>(steps_) / static_cast<double>(std::max<uint64_t>(1, set_.total_steps));
      lambda = penalty_ * (penalty_linear_ ? std::max(0.0, 1.0 - frac) : 1.0);
    } else {
      zero = batch;  // imitation: no reward
      zero.advantages.setZero();
      used = &zero;
    }
    hooks.objective_term = [&](nn::Vector* grad) {
      const double v = disc.evaluate(p, grad);
      if (grad) *grad *= static_cast<float>(-lambda);
      return -lambda * v;
    };
    st = rl::trpo_step(p, *used, step_, hooks);
    g.nu = lambda;
  }
  g.discrepancy_after = disc.evaluate(p);
  guide_ = g;
  return st;
}

std::vector<double> SoftguideLearner::extra_curve_values() const {
  return {guide_.discrepancy, guide_.tolerance, static_cast<double>(guide_.which), guide_.nu,
          static_cast<double>(guide_.recovery_steps), guide_.discrepancy_after};
}

void SoftguideLearner::describe_state(StateArchive& ar) {
  TrpoLearner::describe_state(ar);
  // The demonstrations are the constraint: always in the checkpoint (the
  // base already wrote them when they wait for cloning).
  if (!(set_.bc_init.steps > 0 && !prepared_)) ar.datasets(demos_);
}

}  // namespace lfd
