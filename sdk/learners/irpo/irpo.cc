#include "learners/irpo/irpo.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "eval/evaluate.h"
#include "learners/ppo/ppo.h"
#include "learners/snapshot_metadata.h"
#include "policy/policy.h"

namespace lfd {
namespace {

const char* kOwner = "learner 'irpo'";
constexpr uint64_t kRngSalt = 0x4952'504f'0000'0001ull;
constexpr uint64_t kEvalSalt = 0x4952'504f'0000'0002ull;
constexpr uint64_t kBoostSalt = 0x4952'504f'0000'0003ull;
constexpr uint64_t kCloneSalt = 0x4952'504f'0000'0004ull;
constexpr size_t kRowValues = 15;  // IrpoIterationRow's fields

// The curve's learner columns, in this order (docs/learners/irpo.md).
const std::vector<std::string> kCurveColumns = {
    "iteration", "phase", "policy_loss", "value_loss", "entropy", "approx_kl", "kl_ref",
    "kl_coef", "lr"};

// One dataset of all the demonstrations (boosting works on one).
Dataset merged(const std::vector<Dataset>& demos) {
  Dataset d = demos.front();
  for (size_t i = 1; i < demos.size(); ++i) d.append(demos[i]);
  return d;
}

double* row_values(IrpoIterationRow& r, size_t i) {
  double* v[kRowValues] = {&r.demos,       &r.demo_steps,  &r.demo_length, &r.demo_return,
                           &r.demo_success, &r.bc_return,  &r.bc_success,  &r.best_return,
                           &r.best_success, &r.replaced,   &r.added,       &r.rejected,
                           &r.boosted_demos, &r.boosted_length, &r.boosted_success};
  return v[i];
}

const char* const kRowNames[kRowValues] = {
    "demos",      "demo_steps", "demo_length", "demo_return",  "demo_success", "bc_return",
    "bc_success", "best_return", "best_success", "replaced",   "added",        "rejected",
    "boosted_demos", "boosted_length", "boosted_success"};

// The actor-critic `ac` under prefix p; loading: with the architecture of `like`.
void describe_ac(StateArchive& ar, const std::string& p, rl::ActorCritic& ac,
                 const rl::ActorCritic& like) {
  if (ar.loading()) ac = like;
  ar.network(p + "pi", ac.pi());
  ar.network(p + "vf", ac.vf());
  ar.item(p + "log_std", ac.log_std(), static_cast<size_t>(like.log_std().size()));
}

}  // namespace

IrpoLearner::IrpoLearner(const Config& cfg) : ActorCriticLearner(kOwner) {
  ConfigReader r(cfg, kOwner);
  ppo_ = read_ppo_options(r, &lr_, &lr_linear_);
  iterations_ = static_cast<uint32_t>(r.get_int("iterations", 3, 1, 1000));
  warmup_fraction_ = r.get_double("warmup_fraction", 0.1, 0.0, 0.9);
  const rl::KlSchedule::Mode mode =
      rl::KlSchedule::parse_mode(r.get_choice("kl_schedule", "fixed", {"fixed", "linear", "ema"}));
  const double coef = r.get_double("kl_coef", 1e-3, 0.0, 1e3);
  const double coef_end = r.get_double("kl_coef_end", 0.0, 0.0, 1e3);
  const double tau = r.get_double("kl_ema_tau", 0.01, 1e-6, 1.0);
  kl_template_ = rl::KlSchedule(mode, static_cast<float>(coef), static_cast<float>(coef_end),
                                static_cast<float>(tau));
  eval_every_ = static_cast<uint32_t>(r.get_int("select_every", 10, 1, 1 << 20));
  eval_episodes_ = static_cast<uint32_t>(r.get_int("select_episodes", 10, 1, 1 << 20));
  select_by_success_ = r.get_choice("select_by", "return", {"return", "success"}) == "success";
  const std::string by =
      r.get_choice("boost_by", "length", {"length", "return", "smoothness", "none", "off"});
  boost_off_ = by == "off";
  if (!boost_off_) boost_.by = parse_boost_by(by);
  boost_.scope = parse_boost_scope(r.get_choice("boost_scope", "key", {"key", "global"}));
  boost_.cell = r.get_double("boost_cell", 0.05, 1e-9, 1e9);
  boost_episodes_ = static_cast<uint32_t>(r.get_int("boost_episodes", 0, 0, 1 << 20));
  clone_from_best_ = r.get_choice("clone_from", "scratch", {"scratch", "best"}) == "best";
  // The `imitation` library's BC, as the authors ran it (docs/learners/irpo.md).
  BcInitOptions bc;
  bc.steps = 5000;
  bc.lr = 1e-3;
  bc.batch = 256;
  bc.loss = BcInitOptions::Loss::kNll;
  bc.entropy_coef = 1e-3;
  bc.val_fraction = 0.02;
  read_shared_config(r, /*normalize_reward_default=*/true, kRngSalt, kCurveColumns, &bc);
  if (set_.bc_init.steps == 0)
    fail(LFD_E_CONFIG, "%s: every iteration starts with behavior cloning; 'bc_init_steps' must "
         "be > 0", kOwner);
}

void IrpoLearner::prepare() {}  // the model is built by each iteration's cloning

uint64_t IrpoLearner::iteration_budget(uint32_t k) const {
  const uint64_t share = set_.total_steps / iterations_;
  return k + 1 == iterations_ ? set_.total_steps - share * (iterations_ - 1) : share;
}

uint64_t IrpoLearner::warmup_budget(uint32_t k) const {
  return static_cast<uint64_t>(warmup_fraction_ * static_cast<double>(iteration_budget(k)));
}

uint64_t IrpoLearner::default_budget() const {
  const uint64_t r = steps_per_iteration();
  const auto whole = [r](uint64_t n) { return (n + r - 1) / r * r; };
  uint64_t total = 0;
  for (uint32_t k = 0; k < iterations_; ++k)
    total += whole(warmup_budget(k)) + whole(iteration_budget(k) - warmup_budget(k));
  return total;
}

std::string IrpoLearner::stage_label(const char* phase) const {
  return std::string(phase) + " " + std::to_string(k_ + 1) + "/" + std::to_string(iterations_);
}

TrainReport IrpoLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
  (void)budget_left;  // a phase step is one whole rollout, cloning or boost (resume points)
  if (env_ == nullptr)
    fail(LFD_E_STATE, "%s is online; call lfd_learner_set_env first", owner_);
  switch (phase_) {
    case Phase::kClone: return clone(progress);
    case Phase::kWarmup:
    case Phase::kRl: return rollout_phase(progress);
    case Phase::kBoost: return boost(progress);
    case Phase::kDone: break;
  }
  TrainReport done;
  done.finished = true;
  done.iteration = iteration_;
  done.steps = steps_;
  done.elapsed_seconds = progress.elapsed();
  return done;
}

void IrpoLearner::evaluate_model(const rl::ActorCritic& ac, const RunningNormalizer& norm,
                                 double* ret, double* success) {
  const Policy pol(ac.snapshot("irpo", set_.collector.normalize_obs ? &norm : nullptr));
  const EvalResult r = evaluate(pol, *env_, eval_episodes_, set_.seed ^ kEvalSalt);
  *ret = r.mean_return;
  *success = r.success_rate;
}

bool IrpoLearner::beats_best(double ret, double success) const {
  if (!has_best_) return true;
  if (select_by_success_ && success != best_success_) return success > best_success_;
  return ret > best_return_;
}

void IrpoLearner::keep_as_best(double ret, double success) {
  best_ = ac_;
  best_norm_ = collector_.obs_stats();
  best_return_ = ret;
  best_success_ = success;
  has_best_ = true;
  history_.back().best_return = ret;
  history_.back().best_success = success;
}

TrainReport IrpoLearner::phase_report(ProgressReporter& progress, double loss) {
  TrainReport report;
  report.iteration = iteration_;
  report.steps = steps_;
  report.loss = loss;
  report.train_return = last_return_;
  report.finished = finished();
  progress.report(steps_, loss, last_return_);
  report.elapsed_seconds = progress.elapsed();
  return report;
}

TrainReport IrpoLearner::clone(ProgressReporter& progress) {
  if (demos_.empty())
    fail(LFD_E_STATE, "%s has no demonstrations; call lfd_learner_add_demonstrations first",
         owner_);
  started_ = true;
  progress.set_stage(stage_label("bc"));
  progress.set_names("bc loss", "training return");
  // Everything on copies: a failure (or a cancel) leaves the learner as it was.
  std::vector<Dataset> d = {merged(demos_)};
  // Iterations after the first clone onto a new model (the paper) or, with
  // clone_from=best, onto a copy of the best policy so far (lfd's option).
  const ModelStart from_best{&best_, &best_norm_, &collector_.return_stats()};
  const bool warm = clone_from_best_ && k_ > 0 && has_best_;
  FreshModel m =
      build_model(d, set_.bc_init, set_.seed ^ (kCloneSalt * (k_ + 1)), warm ? &from_best : nullptr);
  IrpoIterationRow row;
  const LevelStats data = d.front().summary();
  row.demos = static_cast<double>(data.episodes);
  row.demo_steps = static_cast<double>(data.steps);
  row.demo_length = data.mean_length;
  row.demo_return = data.mean_return;
  row.demo_success = data.success_rate;
  evaluate_model(m.ac, m.collector.obs_stats(), &row.bc_return, &row.bc_success);

  adopt_model(std::move(m));
  demos_ = std::move(d);
  ref_ = ac_;
  kl_ = kl_template_;
  if (kl_.mode() == rl::KlSchedule::Mode::kEma) kl_.update_ema(ac_);  // starts at pi_BC
  make_updaters();
  history_.push_back(row);
  // pi_BC is the first candidate for the best policy of this iteration (and
  // of the run, when no later one beats it).
  if (k_ == 0 || beats_best(row.bc_return, row.bc_success)) keep_as_best(row.bc_return, row.bc_success);
  else {
    history_.back().best_return = best_return_;
    history_.back().best_success = best_success_;
  }
  phase_steps_ = phase_updates_ = 0;
  phase_ = warmup_budget(k_) > 0 ? Phase::kWarmup
           : iteration_budget(k_) > 0 ? Phase::kRl
                                      : Phase::kBoost;
  return phase_report(progress, bc_init_.loss_after);
}

TrainReport IrpoLearner::rollout_phase(ProgressReporter& progress) {
  VecEnv& vec = begin_iteration();
  const bool warm = phase_ == Phase::kWarmup;
  progress.set_stage(stage_label(warm ? "value warm-up" : "rl"));
  progress.set_names("policy + value loss", "training return");
  const uint64_t alloc = warm ? warmup_budget(k_) : iteration_budget(k_) - warmup_budget(k_);
  // A failed rollout, update or evaluation changes nothing.
  const rl::Collector col_before = collector_;
  const Rng rng_before = rng_;
  const rl::ActorCritic ac_before = ac_, best_before = best_;
  const RunningNormalizer best_norm_before = best_norm_;
  const rl::PpoUpdater upd_before = updater_, warm_before = warm_;
  const rl::KlSchedule kl_before = kl_;
  const std::vector<IrpoIterationRow> history_before = history_;
  const double best_ret_before = best_return_, best_succ_before = best_success_;
  rl::RolloutEpisodes eps;
  const double frac = static_cast<double>(phase_steps_) / static_cast<double>(std::max<uint64_t>(1, alloc));
  float lr = lr_;
  rl::KlPenalty pen;
  bool over = false;
  try {
    collect_rollout(vec, &eps, progress);
    if (warm) {
      last_stats_ = warm_.update(ac_, buf_, lr_, rng_);
    } else {
      lr = lr_linear_ ? static_cast<float>(lr_ * std::max(0.0, 1.0 - frac)) : lr_;
      pen = kl_.penalty(&ref_, frac);
      last_stats_ = updater_.update(ac_, buf_, lr, rng_, pen);
      if (kl_.mode() == rl::KlSchedule::Mode::kEma) kl_.update_ema(ac_);
    }
    over = phase_steps_ + buf_.size() >= alloc;
    if (!warm && ((phase_updates_ + 1) % eval_every_ == 0 || over)) {
      double ret = NAN, succ = NAN;
      evaluate_model(ac_, collector_.obs_stats(), &ret, &succ);
      if (beats_best(ret, succ)) keep_as_best(ret, succ);
    }
  } catch (...) {
    collector_ = col_before;
    rng_ = rng_before;
    ac_ = ac_before;
    best_ = best_before;
    best_norm_ = best_norm_before;
    updater_ = upd_before;
    warm_ = warm_before;
    kl_ = kl_before;
    history_ = history_before;
    best_return_ = best_ret_before;
    best_success_ = best_succ_before;
    curve_.pause_clock();
    throw;
  }
  steps_ += buf_.size();
  phase_steps_ += buf_.size();
  ++phase_updates_;
  ++iteration_;
  CurveRow row;
  row.steps = steps_;
  summarize_episodes(eps, &last_return_, &row);
  row.values = {static_cast<double>(k_ + 1), warm ? 1.0 : 2.0, last_stats_.policy_loss,
                last_stats_.value_loss, last_stats_.entropy, last_stats_.approx_kl,
                last_stats_.kl_ref, pen.coef, lr};
  if (over) {
    phase_steps_ = phase_updates_ = 0;
    phase_ = warm && iteration_budget(k_) > warmup_budget(k_) ? Phase::kRl : Phase::kBoost;
  }
  const double loss = last_stats_.policy_loss + ppo_.vf_coef * last_stats_.value_loss;
  return end_iteration(row, loss, progress);
}

TrainReport IrpoLearner::boost(ProgressReporter& progress) {
  progress.set_stage(stage_label("boost"));
  Dataset d = demos_.front();
  IrpoIterationRow& row = history_.back();
  if (boost_off_) {
    row.replaced = row.added = row.rejected = 0;
  } else {
    const Policy pol(best_.snapshot("irpo", set_.collector.normalize_obs ? &best_norm_ : nullptr));
    const BoostStats st =
        boost_from_rollouts(*env_, &pol, d, boost_, boost_episodes_,
                            (set_.seed ^ kBoostSalt) + static_cast<uint64_t>(k_) * 1000003ull);
    row.replaced = static_cast<double>(st.replaced);
    row.added = static_cast<double>(st.added);
    row.rejected = static_cast<double>(st.rejected);
  }
  const LevelStats boosted = d.summary();
  row.boosted_demos = static_cast<double>(boosted.episodes);
  row.boosted_length = boosted.mean_length;
  row.boosted_success = boosted.success_rate;
  demos_ = {std::move(d)};
  ++k_;
  phase_ = k_ >= iterations_ ? Phase::kDone : Phase::kClone;
  return phase_report(progress, NAN);
}

std::string IrpoLearner::history_text() const {
  std::string out;
  for (size_t k = 0; k < history_.size(); ++k) {
    IrpoIterationRow r = history_[k];
    out += strformat("iteration=%zu", k + 1);
    for (size_t i = 0; i < kRowValues; ++i)
      out += strformat(" %s=%.6g", kRowNames[i], *row_values(r, i));
    out += "\n";
  }
  return out;
}

PolicySnapshot IrpoLearner::export_policy() const {
  if (!trained())
    fail(LFD_E_STATE, "%s has not been trained yet; call lfd_learner_train first", owner_);
  PolicySnapshot s =
      best_.snapshot("irpo", set_.collector.normalize_obs ? &best_norm_ : nullptr);
  set_common_metadata(resolved_, &s);
  if (!env_name_.empty()) s.metadata["env"] = env_name_;
  s.metadata["train_steps"] = std::to_string(steps_);
  if (!std::isnan(best_return_)) s.metadata["train_return"] = strformat("%.6g", best_return_);
  s.metadata["dataset_digest"] = bc_init_digest_;
  s.metadata["bc_init_loss"] = strformat("%.6g", bc_init_.loss_after);
  s.metadata["bc_init_transitions"] = std::to_string(bc_init_.transitions);
  s.metadata["irpo_iterations"] = history_text();
  return s;
}

void IrpoLearner::make_updaters() {
  updater_ = rl::PpoUpdater(ppo_, ac_.num_params());
  rl::PpoOptions frozen = ppo_;
  frozen.actor_frozen = true;
  warm_ = rl::PpoUpdater(frozen, ac_.num_params());
}

void IrpoLearner::describe_optimizer(StateArchive& ar, uint64_t t) {
  if (ar.loading()) make_updaters();
  ar.adam("adam", updater_.adam(), t);
  ar.adam("warmup_adam", warm_.adam());
}

void IrpoLearner::describe_state(StateArchive& ar) {
  ActorCriticLearner::describe_state(ar);
  if (!prepared_) return;  // the base described the demonstrations still to clone
  ar.datasets(demos_);     // D_{k-1}: the boosted demonstrations
  uint32_t phase = static_cast<uint32_t>(phase_);
  ar.pack("irpo.counters", phase, k_, phase_steps_, phase_updates_);
  if (ar.loading()) {
    if (phase > static_cast<uint32_t>(Phase::kDone) || k_ > iterations_ ||
        (phase == static_cast<uint32_t>(Phase::kDone)) != (k_ == iterations_))
      ar.reject("'irpo.counters' holds phase %u of iteration %u (of %u)", phase, k_, iterations_);
    if (demos_.size() != 1) ar.reject("irpo keeps one dataset, the checkpoint holds %zu",
                                      demos_.size());
    phase_ = static_cast<Phase>(phase);
  }
  describe_ac(ar, "ref.", ref_, ac_);
  describe_ac(ar, "best.", best_, ac_);
  ar.normalizer("best.obs_stats", best_norm_, shape_.obs_dim);
  ar.item("has_best", has_best_);
  ar.item("best_return", best_return_);
  ar.item("best_success", best_success_);
  bool has_ema = kl_.has_ema();
  ar.item("kl_ema.present", has_ema);
  if (ar.loading()) kl_ = kl_template_;
  if (has_ema) {
    rl::ActorCritic ema = ar.saving() ? kl_.ema() : ac_;
    describe_ac(ar, "kl_ema.", ema, ac_);
    if (ar.loading()) kl_.set_ema(ema);
  }
  std::vector<double> h;
  if (ar.saving())
    for (IrpoIterationRow r : history_)
      for (size_t i = 0; i < kRowValues; ++i) h.push_back(*row_values(r, i));
  ar.item("history", h);
  if (ar.loading()) {
    if (h.size() % kRowValues != 0 || h.size() / kRowValues > iterations_)
      ar.reject("'history' holds %zu values, not whole rows of %zu", h.size(), kRowValues);
    history_.assign(h.size() / kRowValues, IrpoIterationRow());
    for (size_t k = 0; k < history_.size(); ++k)
      for (size_t i = 0; i < kRowValues; ++i) *row_values(history_[k], i) = h[k * kRowValues + i];
    started_ = true;
  }
}

}  // namespace lfd
