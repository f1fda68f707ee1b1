#include "learners/softguide/softguide.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "data/transitions.h"
#include "learners/bc_init.h"
#include "nn/adam.h"
#include "nn/losses.h"

namespace lfd {
namespace {

const char* kOwner = "learner 'softguide'";
constexpr uint64_t kRngSalt = 0x534f'4654'4755'0001ull;
constexpr uint64_t kSubsetSalt = 0x534f'4654'4755'0002ull;
constexpr uint64_t kDiscSalt = 0x534f'4654'4755'0003ull;

// The curve's columns after trpo's (docs/learners/softguide.md).
const std::vector<std::string> kExtraColumns = {
    "discrepancy", "tolerance", "case", "nu", "recovery_steps", "discrepancy_after",
    "disc_loss", "shaping"};

}  // namespace

SoftguideLearner::SoftguideLearner(const Config& cfg) : TrpoLearner(kOwner) {
  ConfigReader r(cfg, kOwner);
  const std::string mode =
      r.get_choice("mode", "constrained", {"constrained", "penalty", "imitate", "pofd"});
  mode_ = mode == "constrained" ? Mode::kConstrained
          : mode == "penalty"   ? Mode::kPenalty
          : mode == "imitate"   ? Mode::kImitate
                                : Mode::kPofd;
  disc_.kind = rl::parse_discrepancy(r.get_choice("discrepancy", "l2", {"l2", "mmd"}));
  disc_.bandwidth = r.get_double("mmd_bandwidth", 1.0, 0.0, 1e6);
  disc_.samples = static_cast<uint32_t>(r.get_int("mmd_samples", 1024, 0, 1 << 20));
  d0_ = r.get_double("tolerance", 0.1, 0.0, 1e6);
  relative_ = r.get_bool("tolerance_relative", true);
  const std::string sched =
      r.get_choice("tolerance_schedule", "geometric", {"geometric", "linear", "quadratic"});
  schedule_ = sched == "geometric" ? Schedule::kGeometric
              : sched == "linear"  ? Schedule::kLinear
                                   : Schedule::kQuadratic;
  rate_ = r.get_double("tolerance_rate", 0.01, 0.0, 1e6);
  d_max_ = r.get_double("tolerance_max", 10.0, 0.0, 1e12);
  recovery_steps_ = static_cast<uint32_t>(r.get_int("recovery_steps", 500, 0, 1 << 24));
  recovery_lr_ = r.get_double("recovery_lr", 1e-3, 1e-8, 1.0);
  recovery_when_over_ =
      r.get_choice("recovery_when", "infeasible", {"infeasible", "over"}) == "over";
  penalty_ = r.get_double("penalty_coef", 1.0, 0.0, 1e6);
  penalty_linear_ =
      r.get_choice("penalty_schedule", "fixed", {"fixed", "linear"}) == "linear";
  pofd_coef_ = r.get_double("pofd_coef", 0.1, 0.0, 1e6);
  pofd_lr_ = r.get_double("pofd_lr", 3e-4, 1e-8, 1.0);
  pofd_steps_ = static_cast<uint32_t>(r.get_int("pofd_steps", 10, 0, 1 << 20));
  pofd_batch_ = static_cast<uint32_t>(r.get_int("pofd_batch", 256, 2, 1 << 20));
  pofd_hidden_.clear();
  for (int64_t h : r.get_int_list("pofd_hidden", {64, 64}, 1, 8192))
    pofd_hidden_.push_back(static_cast<uint32_t>(h));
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
  // Relative: d_0 is `tolerance` times the discrepancy of the first policy
  // (before it is known, or when that is not positive, d_0 = `tolerance`).
  const double d0 = relative_ && std::isfinite(d_first_) && d_first_ > 0 ? d0_ * d_first_ : d0_;
  double d = d0;
  switch (schedule_) {
    case Schedule::kGeometric: d = d0 * std::pow(1.0 + rate_, kd); break;
    case Schedule::kLinear: d = d0 + rate_ * kd; break;
    case Schedule::kQuadratic: d = d0 + (rate_ * kd) * (rate_ * kd); break;
  }
  return std::min(d, d_max_);
}

BcInitData SoftguideLearner::demo_data() const {
  if (demos_.empty())
    fail(LFD_E_STATE, "%s needs demonstrations; call lfd_learner_add_demonstrations first",
         kOwner);
  return bc_init_data(Transitions::from(demos_), shape_.act_space,
                      set_.collector.normalize_obs ? &collector_.obs_stats() : nullptr);
}

rl::DemoDiscrepancy SoftguideLearner::discrepancy() {
  const BcInitData d = demo_data();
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
    auto gn = g.head(n_net);  // b without its log-std part (zero: D sees the mean only)
    adam.step(p.net->params(), gn);
  }
  return recovery_steps_;
}

rl::TrpoStepStats SoftguideLearner::policy_step(const rl::PolicyRef& p,
                                                const rl::SurrogateBatch& batch) {
  rl::DemoDiscrepancy disc = discrepancy();
  SoftguideStats g;
  nn::Vector b;
  g.discrepancy = disc.evaluate(p, &b);
  if (!std::isfinite(d_first_)) d_first_ = g.discrepancy;  // the first policy's
  g.tolerance = tolerance(iteration_);
  rl::TrpoStepHooks hooks;
  rl::TrpoStepStats st;
  if (mode_ == Mode::kPofd) {
    st = rl::trpo_step(p, batch, step_);  // on the shaped advantages (shape_rollout)
    g.disc_loss = guide_.disc_loss;
    g.shaping = guide_.shaping;
    g.nu = pofd_coef_;
  } else if (mode_ == Mode::kConstrained) {
    const double c = g.tolerance - g.discrepancy;
    if (recovery_when_over_ && c < 0) {
      // recovery_when=over: every iteration that starts over the tolerance
      // recovers (Adam on D) instead of taking the dual step.
      g.which = rl::ConstraintCase::kInfeasible;
      g.recovery_steps = recover(p, disc, g.tolerance);
      g.discrepancy_after = disc.evaluate(p);
      guide_ = g;
      return st;
    }
    rl::DualSolution sol;
    hooks.direction = rl::constrained_direction(b, c, &sol);
    // Every trial must keep D <= d_k, except when the whole trust region is
    // feasible (the authors' code checks nothing then); over the tolerance
    // (c < 0) a trial must reduce D (CPO's rule: the linearization only
    // reaches d to first order, so demanding D <= d would reject every
    // fraction and the policy would never move).
    hooks.feasible = [&] {
      if (sol.which == rl::ConstraintCase::kInactive) return true;
      const double v = disc.evaluate(p);
      return c >= 0 ? v <= g.tolerance : v < g.discrepancy;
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

void SoftguideLearner::ensure_discriminator() {
  if (pofd_net_.num_params() > 0) return;
  nn::MlpSpec spec;
  spec.input_dim = shape_.obs_dim + shape_.act_space.dim;
  spec.hidden = pofd_hidden_;
  spec.output_dim = 1;
  spec.activation = Activation::kTanh;
  Rng init(set_.seed ^ kDiscSalt);
  pofd_net_ = nn::Mlp(spec, init);
  nn::Adam::Options ao;
  ao.lr = static_cast<float>(pofd_lr_);
  pofd_adam_ = nn::Adam(pofd_net_.num_params(), ao);
}

// POfD (Kang et al., 2018): the discriminator learns to tell the rollout's
// (s, a) pairs (label 1) from the demonstrations' (label 0) with balanced
// minibatches, then every reward becomes r - lambda log D(s, a) (D the
// probability of "the policy's"; -log D = softplus(-logit)) and the
// advantages are recomputed.
void SoftguideLearner::shape_rollout() {
  if (mode_ != Mode::kPofd) return;
  ensure_discriminator();
  const BcInitData d = demo_data();
  const uint32_t od = shape_.obs_dim, ad = shape_.act_space.dim;
  const Eigen::Index n = static_cast<Eigen::Index>(buf_.size()), ne = d.obs.cols();
  if (n == 0 || ne == 0)
    fail(LFD_E_STATE, "%s: POfD needs demonstrated steps and a rollout (%lld and %lld)", kOwner,
         static_cast<long long>(ne), static_cast<long long>(n));
  // The rollout's pairs, actions clipped as the env applies them.
  nn::Matrix pol(od + ad, n), exp(od + ad, ne);
  for (Eigen::Index i = 0; i < n; ++i) {
    pol.col(i).head(od) = buf_.obs.col(i);
    pol.col(i).tail(ad) = buf_.act.col(i);
    shape_.act_space.clip(pol.col(i).tail(ad).data());
  }
  exp.topRows(od) = d.obs;
  exp.bottomRows(ad) = d.act;
  const uint32_t half = std::max<uint32_t>(1, pofd_batch_ / 2);
  nn::Matrix xb(od + ad, 2 * half), grad;
  nn::RowVector yb(2 * half);
  yb.head(half).setOnes();
  yb.tail(half).setZero();
  double loss = NAN;
  for (uint32_t k = 0; k < pofd_steps_; ++k) {
    for (uint32_t j = 0; j < half; ++j) {
      xb.col(j) = pol.col(static_cast<Eigen::Index>(rng_.uniform_int(static_cast<uint64_t>(n))));
      xb.col(half + j) =
          exp.col(static_cast<Eigen::Index>(rng_.uniform_int(static_cast<uint64_t>(ne))));
    }
    const nn::Matrix& z = pofd_net_.forward(xb);
    loss = nn::bce_with_logits(z, yb, nullptr, &grad);
    if (!std::isfinite(loss))
      fail(LFD_E_NUMERIC, "%s: the POfD discriminator's loss became %g", kOwner, loss);
    pofd_net_.zero_grad();
    pofd_net_.backward(grad);
    pofd_adam_.step(pofd_net_.params(), pofd_net_.grads());
  }
  nn::Matrix z;
  pofd_net_.infer_batch(pol, z);
  double sum = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double bonus = pofd_coef_ * nn::softplus(-static_cast<double>(z(0, i)));
    buf_.reward[static_cast<size_t>(i)] += static_cast<float>(bonus);
    sum += bonus;
  }
  buf_.compute_advantages(set_.gamma, set_.lambda);
  guide_.disc_loss = loss;
  guide_.shaping = sum / static_cast<double>(n);
}

// A failed iteration leaves the first discrepancy, the statistics and POfD's
// discriminator as they were (its training happens inside the iteration).
std::function<void()> SoftguideLearner::own_state_restorer() {
  return [this, d_first = d_first_, guide = guide_, net = pofd_net_, adam = pofd_adam_] {
    d_first_ = d_first;
    guide_ = guide;
    pofd_net_ = net;
    pofd_adam_ = adam;
  };
}

std::vector<double> SoftguideLearner::extra_curve_values() const {
  return {guide_.discrepancy, guide_.tolerance, static_cast<double>(guide_.which), guide_.nu,
          static_cast<double>(guide_.recovery_steps), guide_.discrepancy_after,
          guide_.disc_loss, guide_.shaping};
}

void SoftguideLearner::describe_state(StateArchive& ar) {
  TrpoLearner::describe_state(ar);
  // The demonstrations are the constraint: always in the checkpoint (the
  // base already wrote them when they wait for cloning).
  if (!(set_.bc_init.steps > 0 && !prepared_)) ar.datasets(demos_);
  if (!prepared_) return;
  ar.item("softguide.d_first", d_first_);
  // POfD's discriminator, once it exists (after the first rollout).
  if (mode_ != Mode::kPofd) return;
  bool has = pofd_net_.num_params() > 0;
  ar.item("pofd.present", has);
  if (!has) return;
  if (ar.loading()) ensure_discriminator();
  ar.network("pofd.disc", pofd_net_);
  ar.adam("pofd.adam", pofd_adam_);
}

}  // namespace lfd
