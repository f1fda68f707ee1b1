#include "learners/ppo/ppo.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"

namespace lfd {
namespace {

const char* kOwner = "learner 'ppo'";

// The curve's learner columns, in this order (docs/learners/ppo.md).
const std::vector<std::string> kCurveColumns = {
    "policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "kl_ref", "lr"};

}  // namespace

rl::PpoOptions read_ppo_options(ConfigReader& r, float* lr, bool* lr_linear) {
  rl::PpoOptions o;
  o.epochs = static_cast<uint32_t>(r.get_int("epochs", 10, 1, 10000));
  o.minibatch = static_cast<uint32_t>(r.get_int("minibatch_size", 64, 1, 1 << 24));
  *lr = static_cast<float>(r.get_double("lr", 3e-4, 1e-8, 1.0));
  *lr_linear = r.get_choice("lr_schedule", "linear", {"linear", "constant"}) == "linear";
  o.clip = static_cast<float>(r.get_double("clip", 0.2, 1e-4, 10.0));
  o.clip_vf = static_cast<float>(r.get_double("clip_vf", 0.0, 0.0, 1e6));
  o.vf_coef = static_cast<float>(r.get_double("vf_coef", 0.5, 0.0, 1e3));
  o.ent_coef = static_cast<float>(r.get_double("ent_coef", 0.0, 0.0, 10.0));
  o.max_grad_norm = static_cast<float>(r.get_double("max_grad_norm", 0.5, 0.0, 1e6));
  o.target_kl = static_cast<float>(r.get_double("target_kl", 0.0, 0.0, 10.0));
  o.normalize_advantages = r.get_bool("normalize_advantages", true);
  o.lr = *lr;
  return o;
}

PpoLearner::PpoLearner(const Config& cfg) : ActorCriticLearner(kOwner) {
  ConfigReader r(cfg, kOwner);
  ppo_ = read_ppo_options(r, &lr_, &lr_linear_);
  read_shared_config(r, /*normalize_reward_default=*/true, 0x5bd1e9955bd1e995ull, kCurveColumns);
}

void PpoLearner::prepare() {
  if (prepare_model()) updater_ = rl::PpoUpdater(ppo_, ac_.num_params());
}

TrainReport PpoLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
  (void)budget_left;  // an iteration is always one whole rollout (resume points)
  VecEnv& vec = begin_iteration();
  progress.set_names("policy + value loss", "training return");

  // A failed rollout or update changes nothing.
  const rl::Collector col_before = collector_;
  const Rng rng_before = rng_;
  const rl::ActorCritic ac_before = ac_;
  const rl::PpoUpdater upd_before = updater_;
  rl::RolloutEpisodes eps;
  float lr = lr_;
  try {
    collect_rollout(vec, &eps, progress);
    const double frac = static_cast<double>(steps_) / static_cast<double>(set_.total_steps);
    lr = lr_linear_ ? static_cast<float>(lr_ * std::max(0.0, 1.0 - frac)) : lr_;
    updater_.set_collective(coll_.get());
    last_stats_ = updater_.update(ac_, buf_, lr, rng_);
    if (coll_->distributed()) {
      // The losses reported: the mean over the ranks.
      rl::PpoStats& st = last_stats_;
      double v[6] = {st.policy_loss, st.value_loss, st.entropy,
                     st.approx_kl,   st.clip_fraction, st.kl_ref};
      coll_->mean(nullptr, 0, v, 6, "ppo statistics");
      st.policy_loss = v[0];
      st.value_loss = v[1];
      st.entropy = v[2];
      st.approx_kl = v[3];
      st.clip_fraction = v[4];
      st.kl_ref = v[5];
    }
  } catch (...) {
    collector_ = col_before;
    rng_ = rng_before;
    ac_ = ac_before;
    updater_ = upd_before;
    curve_.pause_clock();
    throw;
  }
  steps_ += buf_.size() * coll_->size();  // the job's env steps
  ++iteration_;
  CurveRow row;
  row.steps = steps_;
  summarize_episodes(eps, &last_return_, &row, coll_.get());
  row.values = {last_stats_.policy_loss, last_stats_.value_loss, last_stats_.entropy,
                last_stats_.approx_kl,   last_stats_.clip_fraction, last_stats_.kl_ref, lr};
  const double loss = last_stats_.policy_loss + ppo_.vf_coef * last_stats_.value_loss;
  return end_iteration(row, loss, progress);
}

uint64_t PpoLearner::optimizer_steps() const { return updater_.adam().t(); }

void PpoLearner::describe_optimizer(StateArchive& ar, uint64_t t) {
  if (ar.loading()) updater_ = rl::PpoUpdater(ppo_, ac_.num_params());
  ar.adam("adam", updater_.adam(), t);
}

}  // namespace lfd
