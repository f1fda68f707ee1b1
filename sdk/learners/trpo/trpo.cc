#include "learners/trpo/trpo.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "nn/categorical.h"
#include "nn/gaussian.h"

namespace lfd {
namespace {

const char* kOwner = "learner 'trpo'";

// The curve's learner columns, in this order (docs/learners/trpo.md).
const std::vector<std::string> kCurveColumns = {"surrogate", "expected_improvement", "kl",
                                                "step_fraction", "value_loss", "entropy"};

}  // namespace

TrpoLearner::TrpoLearner(const Config& cfg) : ActorCriticLearner(kOwner) {
  ConfigReader r(cfg, kOwner);
  read_trpo_config(r, 0x7a3c19e5d2b4f681ull, {});
}

void TrpoLearner::read_trpo_config(ConfigReader& r, uint64_t rng_salt,
                                   const std::vector<std::string>& extra_columns) {
  step_.max_kl = r.get_double("max_kl", 0.01, 1e-8, 10.0);
  step_.damping = static_cast<float>(r.get_double("damping", 0.01, 0.0, 1e3));
  step_.cg.max_iterations = static_cast<int>(r.get_int("cg_iters", 20, 1, 10000));
  step_.cg.tolerance = r.get_double("cg_tol", 1e-10, 0.0, 1.0);
  step_.line_search_steps = static_cast<int>(r.get_int("line_search_steps", 10, 1, 100));
  step_.backtrack = r.get_double("backtrack", 0.5, 0.01, 0.99);
  step_.accept_ratio = r.get_double("accept_ratio", 0.1, 0.0, 1.0);
  critic_.method = r.get_choice("critic", "lbfgs", {"lbfgs", "adam"}) == "lbfgs"
                       ? rl::CriticMethod::kLbfgs
                       : rl::CriticMethod::kAdam;
  critic_.lbfgs_iters = static_cast<int>(r.get_int("critic_iters", 25, 1, 100000));
  critic_.lbfgs_history = static_cast<int>(r.get_int("critic_history", 5, 1, 1000));
  critic_.l2 = static_cast<float>(r.get_double("critic_l2", 1e-3, 0.0, 1e3));
  critic_.lr = static_cast<float>(r.get_double("critic_lr", 1e-3, 1e-8, 1.0));
  critic_.epochs = static_cast<uint32_t>(r.get_int("critic_epochs", 5, 1, 10000));
  critic_.minibatch = static_cast<uint32_t>(r.get_int("critic_minibatch", 64, 1, 1 << 24));
  normalize_advantages_ = r.get_bool("normalize_advantages", false);
  std::vector<std::string> columns = kCurveColumns;
  columns.insert(columns.end(), extra_columns.begin(), extra_columns.end());
  read_shared_config(r, /*normalize_reward_default=*/false, rng_salt, std::move(columns));
}

rl::TrpoStepStats TrpoLearner::policy_step(const rl::PolicyRef& p,
                                           const rl::SurrogateBatch& batch) {
  return rl::trpo_step(p, batch, step_, rl::TrpoStepHooks(), coll_.get());
}

void TrpoLearner::prepare() {
  if (prepare_model() && critic_.method == rl::CriticMethod::kAdam) {
    nn::Adam::Options ao;
    ao.lr = critic_.lr;
    critic_adam_ = nn::Adam(ac_.vf().num_params(), ao);
  }
}

rl::PolicyRef TrpoLearner::policy_ref() {
  rl::PolicyRef p;
  p.net = &ac_.pi();
  p.head.categorical = ac_.discrete();
  if (!ac_.discrete()) {
    p.log_std = &ac_.log_std();
    p.head.gaussian = ac_.gaussian_spec();  // the head ActorCritic::sample uses
  }
  return p;
}

TrainReport TrpoLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
  (void)budget_left;  // an iteration is always one whole rollout (resume points)
  VecEnv& vec = begin_iteration();
  progress.set_names("critic loss", "training return");

  // A failed rollout or update changes nothing.
  const rl::Collector col_before = collector_;
  const Rng rng_before = rng_;
  const rl::ActorCritic ac_before = ac_;
  const nn::Adam adam_before = critic_adam_;
  const std::function<void()> restore_own = own_state_restorer();
  rl::RolloutEpisodes eps;
  TrpoIterationStats stats;
  try {
    collect_rollout(vec, &eps, progress);
    shape_rollout();

    const rl::PolicyRef p = policy_ref();
    rl::SurrogateBatch batch;
    batch.obs = buf_.obs;
    const Eigen::Index n = static_cast<Eigen::Index>(buf_.size());
    if (ac_.discrete()) {
      batch.discrete_actions.resize(static_cast<size_t>(n));
      for (Eigen::Index i = 0; i < n; ++i)
        batch.discrete_actions[static_cast<size_t>(i)] = static_cast<int32_t>(buf_.act(0, i));
    } else {
      batch.actions = buf_.act;
    }
    batch.advantages = Eigen::Map<const nn::RowVector>(buf_.advantage.data(), n);
    if (normalize_advantages_ && n > 1) {
      const double mean = batch.advantages.cast<double>().mean();
      const double sd =
          std::sqrt((batch.advantages.cast<double>().array() - mean).square().mean());
      batch.advantages =
          ((batch.advantages.cast<double>().array() - mean) / (sd + 1e-8)).cast<float>().matrix();
    }
    // log pi_old from the training path itself, so the ratio is exactly 1 at
    // theta_old (the collector's inference path may differ in the last bit).
    batch.old_log_prob = rl::policy_log_prob(p, batch);
    stats.step = policy_step(p, batch);

    const rl::PolicyDist d = rl::policy_distribution(p, batch.obs);
    stats.entropy = ac_.discrete() ? static_cast<double>(nn::categorical_entropy(d.logits).mean())
                                   : static_cast<double>(nn::gaussian_entropy(d.gaussian).mean());
    if (coll_->distributed()) {
      double e = stats.entropy;
      coll_->sum(&e, 1, "trpo entropy");
      stats.entropy = e / coll_->size();
    }
    stats.critic = rl::fit_critic(ac_, buf_, critic_, &critic_adam_, &rng_, coll_.get());
  } catch (...) {
    collector_ = col_before;
    rng_ = rng_before;
    ac_ = ac_before;
    critic_adam_ = adam_before;
    if (restore_own) restore_own();
    curve_.pause_clock();
    throw;
  }
  last_stats_ = stats;
  steps_ += buf_.size() * coll_->size();  // the job's env steps
  ++iteration_;
  CurveRow row;
  row.steps = steps_;
  summarize_episodes(eps, &last_return_, &row, coll_.get());
  row.values = {stats.step.improvement, stats.step.expected_improvement, stats.step.kl,
                stats.step.step_fraction, stats.critic.mse_after, stats.entropy};
  const std::vector<double> extra = extra_curve_values();
  row.values.insert(row.values.end(), extra.begin(), extra.end());
  return end_iteration(row, stats.critic.mse_after, progress);
}

uint64_t TrpoLearner::optimizer_steps() const {
  return critic_.method == rl::CriticMethod::kAdam ? critic_adam_.t() : 0;
}

void TrpoLearner::describe_optimizer(StateArchive& ar, uint64_t t) {
  if (critic_.method != rl::CriticMethod::kAdam) return;
  if (ar.loading()) {
    nn::Adam::Options ao;
    ao.lr = critic_.lr;
    critic_adam_ = nn::Adam(ac_.vf().num_params(), ao);
  }
  ar.adam("critic_adam", critic_adam_, t);
}

}  // namespace lfd
