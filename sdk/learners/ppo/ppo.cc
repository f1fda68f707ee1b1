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

std::vector<float> to_floats(const nn::Vector& v) {
  return std::vector<float>(v.data(), v.data() + v.size());
}
nn::Vector from_floats(const std::vector<float>& v) {
  return Eigen::Map<const nn::Vector>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

PpoLearner::PpoLearner(const Config& cfg) {
  ConfigReader r(cfg, kOwner);
  num_envs_ = static_cast<uint32_t>(r.get_int("num_envs", 1, 1, 4096));
  num_threads_ = static_cast<uint32_t>(r.get_int("num_threads", 1, 1, 256));
  ppo_steps_ = static_cast<uint32_t>(r.get_int("steps_per_rollout", 2048, 1, 1 << 20));
  ppo_.epochs = static_cast<uint32_t>(r.get_int("epochs", 10, 1, 10000));
  ppo_.minibatch = static_cast<uint32_t>(r.get_int("minibatch_size", 64, 1, 1 << 24));
  lr_ = static_cast<float>(r.get_double("lr", 3e-4, 1e-8, 1.0));
  lr_linear_ = r.get_choice("lr_schedule", "linear", {"linear", "constant"}) == "linear";
  ppo_.clip = static_cast<float>(r.get_double("clip", 0.2, 1e-4, 10.0));
  ppo_.clip_vf = static_cast<float>(r.get_double("clip_vf", 0.0, 0.0, 1e6));
  ppo_.vf_coef = static_cast<float>(r.get_double("vf_coef", 0.5, 0.0, 1e3));
  ppo_.ent_coef = static_cast<float>(r.get_double("ent_coef", 0.0, 0.0, 10.0));
  ppo_.max_grad_norm = static_cast<float>(r.get_double("max_grad_norm", 0.5, 0.0, 1e6));
  ppo_.target_kl = static_cast<float>(r.get_double("target_kl", 0.0, 0.0, 10.0));
  ppo_.normalize_advantages = r.get_bool("normalize_advantages", true);
  gamma_ = static_cast<float>(r.get_double("gamma", 0.99, 0.0, 1.0));
  lambda_ = static_cast<float>(r.get_double("lambda", 0.95, 0.0, 1.0));
  net_.hidden.clear();
  for (int64_t h : r.get_int_list("hidden", {64, 64}, 1, 8192))
    net_.hidden.push_back(static_cast<uint32_t>(h));
  net_.activation =
      r.get_choice("activation", "tanh", {"tanh", "relu"}) == "tanh" ? Activation::kTanh
                                                                       : Activation::kRelu;
  net_.log_std_init = static_cast<float>(r.get_double("log_std_init", 0.0, -20.0, 2.0));
  net_.ortho_init = r.get_bool("ortho_init", true);
  col_.normalize_obs = r.get_bool("normalize_obs", true);
  col_.normalize_reward = r.get_bool("normalize_reward", true);
  col_.obs_clip = r.get_double("obs_clip", 10.0, 1e-3, 1e6);
  col_.reward_clip = r.get_double("reward_clip", 10.0, 1e-3, 1e6);
  total_steps_ = static_cast<uint64_t>(r.get_int("steps", 1000000, 1, int64_t{1} << 50));
  seed_ = static_cast<uint64_t>(r.get_int("seed", 0, 0, INT64_MAX));
  curve_opt_ = read_curve_options(r);
  r.finish();
  if (num_threads_ > num_envs_)
    fail(LFD_E_CONFIG, "%s: 'num_threads' (%u) must not exceed 'num_envs' (%u)", kOwner,
         num_threads_, num_envs_);
  resolved_ = r.resolved();
  col_.steps = ppo_steps_;
  col_.gamma = gamma_;
  col_.seed = seed_;
  ppo_.lr = lr_;
  rng_.seed_with(seed_ ^ 0x5bd1e9955bd1e995ull);
  curve_ = CurveRecorder(curve_opt_, kCurveColumns);
}

void PpoLearner::set_env(Env* env) {
  if (env && prepared_) {
    const EnvSpec& s = env->spec();
    if (s.obs_dim != obs_dim_ || !s.act_space.compatible(act_space_) || s.state_dim != state_dim_)
      fail(LFD_E_DIMENSION, "%s was trained on %u observation values and %s actions (state_dim "
           "%u); env '%s' has %u, %s, %u", kOwner, obs_dim_, act_space_.describe().c_str(),
           state_dim_, s.name.c_str(), s.obs_dim, s.act_space.describe().c_str(), s.state_dim);
  }
  env_ = env;
  if (view_) view_->set_target(env);
}

void PpoLearner::prepare() {
  if (prepared_) return;
  const EnvSpec& s = env_->spec();
  obs_dim_ = s.obs_dim;
  act_space_ = s.act_space;
  state_dim_ = s.state_dim;
  net_.obs_dim = obs_dim_;
  net_.act_space = act_space_;
  Rng init(seed_);
  ac_ = rl::ActorCritic(net_, init);
  updater_ = rl::PpoUpdater(ppo_, ac_.num_params());
  collector_ = rl::Collector(col_, obs_dim_, num_envs_, state_dim_);
  prepared_ = true;
}

void PpoLearner::bind_envs() {
  // Copies are made from the env's name: a differently named env (other
  // options) needs new copies.
  if (vec_ && vec_name_ == env_->spec().name) {
    view_->set_target(env_);
    return;
  }
  vec_.reset();
  view_ = nullptr;
  std::vector<std::unique_ptr<Env>> envs;
  auto view = std::make_unique<rl::EnvView>(env_);
  rl::EnvView* v = view.get();
  envs.push_back(std::move(view));
  const std::string name = env_->spec().name;
  for (uint32_t i = 1; i < num_envs_; ++i) {
    std::unique_ptr<Env> e;
    try {
      e = make_env(name, Config());
    } catch (const Error& err) {
      fail(LFD_E_CONFIG, "%s: 'num_envs' = %u needs copies of the env, made from its name '%s', "
           "which failed (%s); a host (callback) env supports only num_envs=1", kOwner,
           num_envs_, name.c_str(), err.what());
    }
    const EnvSpec& s = e->spec();
    if (s.obs_dim != obs_dim_ || !s.act_space.compatible(act_space_) || s.state_dim != state_dim_)
      fail(LFD_E_CONFIG, "%s: env made from '%s' differs from the given env; a host (callback) "
           "env supports only num_envs=1", kOwner, name.c_str());
    envs.push_back(std::move(e));
  }
  vec_ = std::make_unique<VecEnv>(std::move(envs), num_threads_);
  view_ = v;
  vec_name_ = name;
}

TrainReport PpoLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
  (void)budget_left;  // an iteration is always one whole rollout (resume points)
  if (env_ == nullptr)
    fail(LFD_E_STATE, "%s is online; call lfd_learner_set_env first", kOwner);
  prepare();
  bind_envs();
  started_ = true;
  curve_.resume_clock();

  // A failed rollout or update changes nothing.
  const rl::Collector col_before = collector_;
  const Rng rng_before = rng_;
  const rl::ActorCritic ac_before = ac_;
  const rl::PpoUpdater upd_before = updater_;
  rl::RolloutEpisodes eps;
  float lr = lr_;
  try {
    collector_.collect(*vec_, ac_, iteration_, rng_, &buf_, &eps);
    buf_.compute_advantages(gamma_, lambda_);
    const double frac = static_cast<double>(steps_) / static_cast<double>(total_steps_);
    lr = lr_linear_ ? static_cast<float>(lr_ * std::max(0.0, 1.0 - frac)) : lr_;
    last_stats_ = updater_.update(ac_, buf_, lr, rng_);
  } catch (...) {
    collector_ = col_before;
    rng_ = rng_before;
    ac_ = ac_before;
    updater_ = upd_before;
    curve_.pause_clock();
    throw;
  }
  steps_ += buf_.size();
  ++iteration_;
  CurveRow row;
  row.steps = steps_;
  if (!eps.returns.empty()) {
    double sum = 0;
    for (double r : eps.returns) sum += r;
    last_return_ = sum / static_cast<double>(eps.returns.size());
    row.train_return = last_return_;
    row.train_success =
        static_cast<double>(eps.successes) / static_cast<double>(eps.returns.size());
  }
  row.values = {last_stats_.policy_loss, last_stats_.value_loss, last_stats_.entropy,
                last_stats_.approx_kl,   last_stats_.clip_fraction, last_stats_.kl_ref, lr};
  try {
    curve_.record(*env_, row, [this] { return export_policy(); });
  } catch (...) {
    curve_.pause_clock();
    throw;
  }
  curve_.pause_clock();
  TrainReport report;
  report.iteration = iteration_;
  report.steps = steps_;
  report.loss = last_stats_.policy_loss + ppo_.vf_coef * last_stats_.value_loss;
  report.train_return = last_return_;
  report.finished = finished();
  progress.report(steps_, report.loss, last_return_);
  report.elapsed_seconds = progress.elapsed();
  return report;
}

PolicySnapshot PpoLearner::export_policy() const {
  if (!trained())
    fail(LFD_E_STATE, "%s has not been trained yet; call lfd_learner_train first", kOwner);
  PolicySnapshot s =
      ac_.snapshot("ppo", col_.normalize_obs ? &collector_.obs_stats() : nullptr);
  s.metadata["config"] = config_to_text(resolved_);
  s.metadata["sdk_version"] =
      strformat("%d.%d.%d", LFD_VERSION_MAJOR, LFD_VERSION_MINOR, LFD_VERSION_PATCH);
  s.metadata["train_steps"] = std::to_string(steps_);
  if (!std::isnan(last_return_)) s.metadata["train_return"] = strformat("%.6g", last_return_);
  return s;
}

LearnerState PpoLearner::save_state() const {
  LearnerState st;
  st.algorithm = "ppo";
  st.config = resolved_;
  st.u64s["prepared"] = {prepared_ ? 1u : 0u};
  if (!prepared_) return st;
  st.networks.push_back(ac_.pi().to_data("pi"));
  st.networks.push_back(ac_.vf().to_data("vf"));
  st.floats["log_std"] = to_floats(ac_.log_std());
  st.floats["adam_m"] = to_floats(updater_.adam().m());
  st.floats["adam_v"] = to_floats(updater_.adam().v());
  st.floats["act_low"] = act_space_.low;
  st.floats["act_high"] = act_space_.high;
  st.u64s["space"] = {obs_dim_, act_space_.kind, act_space_.dim, act_space_.n, state_dim_};
  st.u64s["counters"] = {steps_, iteration_, updater_.adam().t()};
  const auto rs = rng_.state();
  st.u64s["rng"] = std::vector<uint64_t>(rs.begin(), rs.end());
  uint64_t bits;
  std::memcpy(&bits, &last_return_, sizeof bits);
  st.u64s["last_return"] = {bits};
  collector_.save(&st, "collector.");
  // Only with a curve: its wall time would make otherwise equal checkpoints differ.
  if (curve_.enabled()) curve_.save(&st, "curve.");
  return st;
}

void PpoLearner::load_state(const LearnerState& st) {
  auto u64 = [&](const char* k, size_t n) -> const std::vector<uint64_t>& {
    auto it = st.u64s.find(k);
    if (it == st.u64s.end() || it->second.size() != n)
      fail(LFD_E_FORMAT, "ppo checkpoint lacks '%s' or it has the wrong size", k);
    return it->second;
  };
  auto f32 = [&](const char* k) -> const std::vector<float>& {
    auto it = st.floats.find(k);
    if (it == st.floats.end()) fail(LFD_E_FORMAT, "ppo checkpoint lacks '%s'", k);
    return it->second;
  };
  if (u64("prepared", 1)[0] == 0) return;
  const auto& sp = u64("space", 5);
  ActionSpace as;
  as.kind = static_cast<uint32_t>(sp[1]);
  as.dim = static_cast<uint32_t>(sp[2]);
  as.n = static_cast<uint32_t>(sp[3]);
  as.low = f32("act_low");
  as.high = f32("act_high");
  if ((as.kind != LFD_SPACE_BOX && as.kind != LFD_SPACE_DISCRETE) ||
      (!as.low.empty() && as.low.size() != as.dim) || as.low.size() != as.high.size())
    fail(LFD_E_FORMAT, "ppo checkpoint has an invalid action space");
  if (st.networks.size() != 2 || st.networks[0].name != "pi" || st.networks[1].name != "vf")
    fail(LFD_E_FORMAT, "ppo checkpoint must hold the networks 'pi' and 'vf'");
  rl::ActorCritic ac(static_cast<uint32_t>(sp[0]), as, st.networks[0], st.networks[1],
                     f32("log_std"));
  if (ac.num_params() != [&] {
        Rng r(0);
        rl::ActorCriticSpec n = net_;
        n.obs_dim = static_cast<uint32_t>(sp[0]);
        n.act_space = as;
        return rl::ActorCritic(n, r).num_params();
      }())
    fail(LFD_E_FORMAT, "ppo checkpoint networks do not match the config's 'hidden'");
  rl::PpoUpdater upd(ppo_, ac.num_params());
  const auto& c = u64("counters", 3);
  const auto& m = f32("adam_m");
  const auto& v = f32("adam_v");
  if (m.size() != ac.num_params() || v.size() != ac.num_params())
    fail(LFD_E_FORMAT, "ppo checkpoint Adam state has the wrong size");
  upd.adam().restore(from_floats(m), from_floats(v), c[2]);
  rl::Collector col(col_, static_cast<uint32_t>(sp[0]), num_envs_, static_cast<uint32_t>(sp[4]));
  col.load(st, "collector.");
  const auto& r = u64("rng", 6);
  std::array<uint64_t, 6> rs;
  std::copy(r.begin(), r.end(), rs.begin());
  const auto& lr = u64("last_return", 1);
  CurveRecorder curve(curve_opt_, kCurveColumns);
  if (curve.enabled()) curve.load(st, "curve.");

  // Everything checked: commit.
  obs_dim_ = static_cast<uint32_t>(sp[0]);
  act_space_ = as;
  state_dim_ = static_cast<uint32_t>(sp[4]);
  net_.obs_dim = obs_dim_;
  net_.act_space = act_space_;
  ac_ = std::move(ac);
  updater_ = std::move(upd);
  collector_ = std::move(col);
  rng_.set_state(rs);
  steps_ = c[0];
  iteration_ = c[1];
  std::memcpy(&last_return_, &lr[0], sizeof last_return_);
  curve_ = std::move(curve);
  prepared_ = true;
  started_ = iteration_ > 0;
  vec_.reset();
  view_ = nullptr;
}

}  // namespace lfd
