#include "learners/vins_rl/vins_rl.h"

#include <algorithm>
#include <array>
#include <vector>

#include "core/error.h"
#include "env/vec_env.h"

namespace lfd {
namespace {

const char* kOwner = "learner 'vins_rl'";
const std::string kAlgo = "vins_rl";
const std::string kPrefix = "vins.";  // the inner VINS's checkpoint entries
// Keeps the stage's reset seeds apart from every other use of `seed`.
constexpr uint64_t kResetSalt = 0x5649'4E53'524C'0001ull;
constexpr uint64_t kRngSalt = 0x5649'4E53'524C'0002ull;

// The curve's learner columns (docs/learners/vins_rl.md).
const std::vector<std::string> kCurveColumns = {"td_loss", "model_loss", "buffer_size"};

Transitions empty_transitions(uint32_t obs_dim, uint32_t act_dim, size_t n) {
  Transitions t;
  t.obs_dim = obs_dim;
  t.act_dim = act_dim;
  const Eigen::Index c = static_cast<Eigen::Index>(n);
  t.obs.resize(obs_dim, c);
  t.next_obs.resize(obs_dim, c);
  t.act.resize(act_dim, c);
  t.rew.resize(c);
  t.terminal.resize(n);
  t.level.assign(n, 0);
  t.episode.resize(n);
  t.step.resize(n);
  return t;
}

// The first n columns of t.
void keep_first(size_t n, Transitions* t) {
  const Eigen::Index c = static_cast<Eigen::Index>(n);
  t->obs.conservativeResize(Eigen::NoChange, c);
  t->next_obs.conservativeResize(Eigen::NoChange, c);
  t->act.conservativeResize(Eigen::NoChange, c);
  t->rew.conservativeResize(c);
  t->terminal.resize(n);
  t->level.resize(n);
  t->episode.resize(n);
  t->step.resize(n);
}

}  // namespace

VinsRlLearner::VinsRlLearner(const Config& cfg) {
  ConfigReader r(cfg, kOwner);
  total_steps_ = static_cast<uint64_t>(r.get_int("steps", 100000, 0, int64_t{1} << 40));
  stage_steps_ = static_cast<uint32_t>(r.get_int("stage_steps", 2000, 1, int64_t{1} << 30));
  inner_updates_ = static_cast<uint32_t>(r.get_int("inner_updates", 1000, 0, int64_t{1} << 30));
  zero_base_ = r.get_choice("option", "zero", {"zero", "bc"}) == "zero";
  seed_ = static_cast<uint64_t>(r.get_int("seed", 0, 0, int64_t{1} << 52));
  curve_opt_ = read_curve_options(r);
  if (cfg.count("vins_option"))
    fail(LFD_E_CONFIG, "%s: set the acting option with 'option' (zero or bc), not 'vins_option'",
         kOwner);
  // vins_<key> goes to the internal VinsLearner as <key> (it validates them);
  // its seed defaults to ours, its option is ours.
  vins_cfg_ = {{"seed", std::to_string(seed_)}};
  for (const auto& kv : cfg)
    if (kv.first.rfind("vins_", 0) == 0 && kv.first.size() > 5)
      vins_cfg_[kv.first.substr(5)] = r.get_string(kv.first, "");
  vins_cfg_["option"] = zero_base_ ? "zero" : "bc";
  r.finish();
  resolved_ = r.resolved();
  vins_ = std::make_unique<VinsLearner>(vins_cfg_);
  rng_.seed_with(seed_ ^ kRngSalt);
  curve_ = CurveRecorder(curve_opt_, kCurveColumns);
}

void VinsRlLearner::add_demonstrations(const Dataset& ds) {
  Learner::add_demonstrations(ds);
  try {
    vins_->add_demonstrations(ds);
  } catch (...) {
    demos_.pop_back();
    throw;
  }
}

void VinsRlLearner::check_env(const Env& env) const {
  const EnvSpec& s = env.spec();
  if (s.act_space.is_discrete())
    fail(LFD_E_DIMENSION, "%s needs box actions; env '%s' has %s", kOwner, s.name.c_str(),
         s.act_space.describe().c_str());
  if (demos_.empty()) return;
  const Dataset& d = demos_.front();
  if (s.obs_dim != d.obs_dim() || !s.act_space.compatible(d.action_space()))
    fail(LFD_E_DIMENSION, "%s: env '%s' has %u observation values and %s actions; the "
         "demonstrations have %u and %s", kOwner, s.name.c_str(), s.obs_dim,
         s.act_space.describe().c_str(), d.obs_dim(), d.action_space().describe().c_str());
}

void VinsRlLearner::set_env(Env* env) {
  if (env != nullptr) check_env(*env);
  env_ = env;
}

uint64_t VinsRlLearner::steps_done() const {
  // The inner VINS keeps counting its updates in the stages; those are not
  // units of the RL phase, so its count is frozen when the first stage begins.
  return (offline_done_ ? offline_steps_ : vins_->steps_done()) + env_steps_;
}

bool VinsRlLearner::finished() const {
  return (offline_done_ || vins_->finished()) && env_steps_ >= total_steps_;
}

uint64_t VinsRlLearner::default_budget() const {
  return (offline_done_ ? offline_steps_ : vins_->default_budget()) + total_steps_;
}

TrainReport VinsRlLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
  if (env_ == nullptr)
    fail(LFD_E_STATE, "%s is online; call lfd_learner_set_env first", kOwner);
  if (demos_.empty())
    fail(LFD_E_STATE, "%s has no demonstrations; call lfd_learner_add_demonstrations first",
         kOwner);
  check_env(*env_);
  started_ = true;
  if (!offline_done_ && !vins_->finished()) {
    TrainReport report = vins_->iterate(budget_left, progress);
    ++iteration_;
    report.iteration = iteration_;
    report.steps = steps_done();
    report.finished = finished();
    return report;
  }
  return stage(progress);
}

TrainReport VinsRlLearner::stage(ProgressReporter& progress) {
  if (env_steps_ >= total_steps_) {
    TrainReport done;
    done.finished = true;
    done.iteration = iteration_;
    done.steps = steps_done();
    done.elapsed_seconds = progress.elapsed();
    return done;
  }
  const Env& env = *env_;
  progress.set_stage("rl");
  progress.set_names("value loss", "model loss");  // value: td
  curve_.resume_clock();
  if (!offline_done_) {
    vins_->ensure_prepared();
    offline_steps_ = vins_->steps_done();
    offline_done_ = true;
    // The curve's first row (steps 0): the VINS policy before any interaction.
    if (vins_->trained()) {
      CurveRow row0;
      row0.values = {vins_->last_td_loss(), vins_->last_model_loss(),
                     static_cast<double>(vins_->buffer_size())};
      try {
        curve_.record(&env, row0, [this] { return export_policy(); });
      } catch (...) {
        curve_.pause_clock();
        throw;
      }
    }
  }
  const uint64_t n = std::min<uint64_t>(stage_steps_, total_steps_ - env_steps_);
  const uint32_t od = env_->spec().obs_dim, ad = env_->spec().act_space.dim;
  Transitions t = empty_transitions(od, ad, static_cast<size_t>(n));
  std::vector<float> obs(od), next(od), act(ad);
  std::vector<double> returns;
  uint32_t successes = 0;
  // A failed stage changes nothing but the env.
  const Rng rng_before = rng_;
  const uint64_t episodes_before = episodes_;
  size_t kept = 0;
  try {
    if (n > 0) {
      // Every stage starts fresh episodes, so a stage boundary is a resume point.
      env_->reset(episode_seed(seed_ ^ kResetSalt, 0, episodes_), obs.data());
      double ret = 0;
      uint32_t len = 0;
      for (uint64_t i = 0; i < n; ++i) {
        vins_->act(obs.data(), act.data(), zero_base_, &rng_);
        const StepResult r = env_->step(act.data(), next.data());
        ret += r.reward;
        // A simulator failure's observation is not a real state: not stored.
        if (!(r.end_flags & LFD_END_SIM_FAILURE)) {
          const Eigen::Index c = static_cast<Eigen::Index>(kept);
          t.obs.col(c) = Eigen::Map<const Eigen::VectorXf>(obs.data(), od);
          t.act.col(c) = Eigen::Map<const Eigen::VectorXf>(act.data(), ad);
          t.next_obs.col(c) = Eigen::Map<const Eigen::VectorXf>(next.data(), od);
          t.rew[c] = r.reward;
          // Terminal only for a true end; a horizon cut keeps bootstrapping.
          t.terminal[kept] = (r.end_flags & LFD_END_TERMINATED) ? 1 : 0;
          t.episode[kept] = static_cast<uint32_t>(episodes_ - episodes_before);
          t.step[kept] = len;
          ++kept;
        }
        ++len;
        // Progress and cancellation within the stage (rate-limited to ~100 ms).
        progress.report(steps_done() + i + 1);
        if (r.end_flags) {
          returns.push_back(ret);
          if (r.end_flags & LFD_END_SUCCESS) ++successes;
          ++episodes_;
          ret = 0;
          len = 0;
          if (i + 1 < n) env_->reset(episode_seed(seed_ ^ kResetSalt, 0, episodes_), obs.data());
        } else {
          obs.swap(next);
        }
      }
      // The episode the stage cut is not continued: count it as used.
      if (len > 0) ++episodes_;
    }
    keep_first(kept, &t);
    if (kept > 0) vins_->append_transitions(t);
  } catch (...) {
    rng_ = rng_before;
    episodes_ = episodes_before;
    curve_.pause_clock();
    throw;
  }
  collected_.append(t);
  env_steps_ += n;
  ++stages_;
  ++iteration_;
  // Algorithm 3: TD without negative sampling, model and target updates.
  // One update per call (the same as one call of n) for the stage's means.
  double td_sum = 0, model_sum = 0;
  try {
    for (uint32_t i = 0; i < inner_updates_; ++i) {
      vins_->train_value_model(1, /*negative_sampling=*/false);
      td_sum += vins_->last_td_loss();
      model_sum += vins_->last_model_loss();
    }
  } catch (...) {
    curve_.pause_clock();
    throw;
  }
  const double updates = static_cast<double>(inner_updates_);
  td_loss_ = inner_updates_ > 0 ? td_sum / updates : NAN;
  model_loss_ = inner_updates_ > 0 ? model_sum / updates : NAN;
  CurveRow row;
  row.steps = env_steps_;
  if (!returns.empty()) {
    double s = 0;
    for (double x : returns) s += x;
    last_return_ = s / static_cast<double>(returns.size());
    last_success_ = static_cast<double>(successes) / static_cast<double>(returns.size());
  } else {
    last_return_ = last_success_ = NAN;
  }
  row.train_return = last_return_;
  row.train_success = last_success_;
  const double td = td_loss_, model = model_loss_;
  row.values = {td, model, static_cast<double>(vins_->buffer_size())};
  try {
    curve_.record(&env, row, [this] { return export_policy(); });
  } catch (...) {
    curve_.pause_clock();
    throw;
  }
  curve_.pause_clock();
  TrainReport report;
  report.iteration = iteration_;
  report.steps = steps_done();
  report.loss = td;
  report.validation_loss = model;
  report.train_return = last_return_;
  report.finished = finished();
  progress.report(steps_done(), td, model);
  report.elapsed_seconds = progress.elapsed();
  return report;
}

PolicySnapshot VinsRlLearner::export_policy() const {
  if (!trained())
    fail(LFD_E_STATE, "%s has not been trained yet; call lfd_learner_train first", kOwner);
  PolicySnapshot s = vins_->export_policy();
  s.algorithm = kAlgo;
  s.procedure_params["option"] = zero_base_ ? 1 : 0;
  s.metadata["vins_config"] = s.metadata["config"];
  s.metadata["config"] = config_to_text(resolved_);
  s.metadata["train_steps"] = std::to_string(steps_done());
  s.metadata["env_steps"] = std::to_string(env_steps_);
  if (!std::isnan(last_return_)) s.metadata["train_return"] = strformat("%.6g", last_return_);
  return s;
}

void VinsRlLearner::describe_state(StateArchive& ar) {
  ar.datasets(demos_);
  describe_nested(*vins_, kPrefix, ar);  // its entries prefixed "vins." (datasets shared)
  ar.pack("counters", offline_done_, offline_steps_, env_steps_, stages_, episodes_, iteration_);
  ar.rng("rng", rng_);
  ar.item("last_return", last_return_);
  ar.item("last_success", last_success_);
  ar.item("td_loss", td_loss_);
  ar.item("model_loss", model_loss_);
  // The transitions collected online (the inner VINS's buffer holds them after the demos').
  Transitions& c = collected_;
  uint64_t od = c.obs_dim, ad = c.act_dim, n = c.size();
  ar.pack("collected_dims", od, ad, n);
  if (ar.loading() && n > 0) {
    if (od != demos_.front().obs_dim() || ad != demos_.front().act_dim())
      ar.reject("collected transitions of %llu x %llu do not fit the demonstrations",
                static_cast<unsigned long long>(od), static_cast<unsigned long long>(ad));
    c = empty_transitions(static_cast<uint32_t>(od), static_cast<uint32_t>(ad),
                          static_cast<size_t>(n));
  }
  const Eigen::Index cols = static_cast<Eigen::Index>(n);
  ar.item("collected_obs", c.obs, static_cast<Eigen::Index>(od), cols);
  ar.item("collected_act", c.act, static_cast<Eigen::Index>(ad), cols);
  ar.item("collected_next_obs", c.next_obs, static_cast<Eigen::Index>(od), cols);
  ar.item("collected_rew", c.rew, static_cast<size_t>(n));
  std::vector<uint64_t> terminal(c.terminal.begin(), c.terminal.end());
  ar.item("collected_terminal", terminal, static_cast<size_t>(n));
  ar.item("collected_episode", c.episode, static_cast<size_t>(n));
  ar.item("collected_step", c.step, static_cast<size_t>(n));
  // Only with a curve: its wall time would make otherwise equal checkpoints differ.
  if (curve_.enabled()) ar.nested("curve.", [&](StateArchive& a) { curve_.describe(a); });
  if (ar.saving()) return;
  for (size_t i = 0; i < terminal.size(); ++i) {
    if (terminal[i] > 1) ar.reject("'collected_terminal' holds a value other than 0 or 1");
    c.terminal[i] = static_cast<uint8_t>(terminal[i]);
  }
  if (n > 0) vins_->append_transitions(c);
  started_ = iteration_ > 0 || vins_->steps_done() > 0;
}

}  // namespace lfd
