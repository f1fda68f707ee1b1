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

std::vector<float> to_floats(const nn::Vector& v) {
  return std::vector<float>(v.data(), v.data() + v.size());
}
nn::Vector from_floats(const std::vector<float>& v) {
  return Eigen::Map<const nn::Vector>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// The curve's learner columns, in this order (docs/learners/trpo.md).
const std::vector<std::string> kCurveColumns = {"surrogate", "expected_improvement", "kl",
                                                "step_fraction", "value_loss", "entropy"};

}  // namespace

TrpoLearner::TrpoLearner(const Config& cfg) {
  ConfigReader r(cfg, kOwner);
  num_envs_ = static_cast<uint32_t>(r.get_int("num_envs", 1, 1, 4096));
  num_threads_ = static_cast<uint32_t>(r.get_int("num_threads", 1, 1, 256));
  rollout_steps_ = static_cast<uint32_t>(r.get_int("steps_per_rollout", 2048, 1, 1 << 20));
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
  gamma_ = static_cast<float>(r.get_double("gamma", 0.99, 0.0, 1.0));
  lambda_ = static_cast<float>(r.get_double("lambda", 0.95, 0.0, 1.0));
  normalize_advantages_ = r.get_bool("normalize_advantages", false);
  net_.hidden.clear();
  for (int64_t h : r.get_int_list("hidden", {64, 64}, 1, 8192))
    net_.hidden.push_back(static_cast<uint32_t>(h));
  net_.activation =
      r.get_choice("activation", "tanh", {"tanh", "relu"}) == "tanh" ? Activation::kTanh
                                                                       : Activation::kRelu;
  net_.log_std_init = static_cast<float>(r.get_double("log_std_init", 0.0, -20.0, 2.0));
  col_.normalize_obs = r.get_bool("normalize_obs", true);
  col_.normalize_reward = r.get_bool("normalize_reward", false);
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
  col_.steps = rollout_steps_;
  col_.gamma = gamma_;
  col_.seed = seed_;
  rng_.seed_with(seed_ ^ 0x7a3c19e5d2b4f681ull);
  curve_ = CurveRecorder(curve_opt_, kCurveColumns);
}

void TrpoLearner::set_env(Env* env) {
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

void TrpoLearner::prepare() {
  if (prepared_) return;
  const EnvSpec& s = env_->spec();
  obs_dim_ = s.obs_dim;
  act_space_ = s.act_space;
  state_dim_ = s.state_dim;
  net_.obs_dim = obs_dim_;
  net_.act_space = act_space_;
  Rng init(seed_);
  ac_ = rl::ActorCritic(net_, init);
  if (critic_.method == rl::CriticMethod::kAdam) {
    nn::Adam::Options ao;
    ao.lr = critic_.lr;
    critic_adam_ = nn::Adam(ac_.vf().num_params(), ao);
  }
  collector_ = rl::Collector(col_, obs_dim_, num_envs_, state_dim_);
  prepared_ = true;
}

// The same binding as PpoLearner::bind_envs (sdk/learners/ppo/ppo.cc); to be
// shared once the lead moves it to a common place.
void TrpoLearner::bind_envs() {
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

rl::PolicyRef TrpoLearner::policy_ref() {
  rl::PolicyRef p;
  p.net = &ac_.pi();
  p.head.categorical = ac_.discrete();
  if (!ac_.discrete()) {
    p.log_std = &ac_.log_std();
    // The clamp ActorCritic::sample uses.
    p.head.gaussian.act_dim = act_space_.dim;
    p.head.gaussian.log_std_min = rl::ActorCritic::kLogStdMin;
    p.head.gaussian.log_std_max = rl::ActorCritic::kLogStdMax;
  }
  return p;
}

TrainReport TrpoLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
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
  const nn::Adam adam_before = critic_adam_;
  rl::RolloutEpisodes eps;
  TrpoIterationStats stats;
  try {
    collector_.collect(*vec_, ac_, iteration_, rng_, &buf_, &eps);
    buf_.compute_advantages(gamma_, lambda_);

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
    stats.step = rl::trpo_step(p, batch, step_);

    const rl::PolicyDist d = rl::policy_distribution(p, batch.obs);
    stats.entropy = ac_.discrete() ? static_cast<double>(nn::categorical_entropy(d.logits).mean())
                                   : static_cast<double>(nn::gaussian_entropy(d.gaussian).mean());
    stats.critic = rl::fit_critic(ac_, buf_, critic_, &critic_adam_, &rng_);
  } catch (...) {
    collector_ = col_before;
    rng_ = rng_before;
    ac_ = ac_before;
    critic_adam_ = adam_before;
    curve_.pause_clock();
    throw;
  }
  last_stats_ = stats;
  steps_ += buf_.size();
  ++iteration_;
  double train_success = NAN;
  if (!eps.returns.empty()) {
    double sum = 0;
    for (double r : eps.returns) sum += r;
    last_return_ = sum / static_cast<double>(eps.returns.size());
    train_success =
        static_cast<double>(eps.successes) / static_cast<double>(eps.returns.size());
  }
  CurveRow row;
  row.steps = steps_;
  row.train_return = eps.returns.empty() ? NAN : last_return_;
  row.train_success = train_success;
  row.values = {stats.step.improvement, stats.step.expected_improvement, stats.step.kl,
                stats.step.step_fraction, stats.critic.mse_after, stats.entropy};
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
  report.loss = stats.critic.mse_after;
  report.train_return = last_return_;
  report.finished = finished();
  progress.report(steps_, report.loss, last_return_);
  report.elapsed_seconds = progress.elapsed();
  return report;
}

PolicySnapshot TrpoLearner::export_policy() const {
  if (!trained())
    fail(LFD_E_STATE, "%s has not been trained yet; call lfd_learner_train first", kOwner);
  PolicySnapshot s =
      ac_.snapshot("trpo", col_.normalize_obs ? &collector_.obs_stats() : nullptr);
  s.metadata["config"] = config_to_text(resolved_);
  s.metadata["sdk_version"] =
      strformat("%d.%d.%d", LFD_VERSION_MAJOR, LFD_VERSION_MINOR, LFD_VERSION_PATCH);
  s.metadata["train_steps"] = std::to_string(steps_);
  if (!std::isnan(last_return_)) s.metadata["train_return"] = strformat("%.6g", last_return_);
  return s;
}

LearnerState TrpoLearner::save_state() const {
  LearnerState st;
  st.algorithm = "trpo";
  st.config = resolved_;
  st.u64s["prepared"] = {prepared_ ? 1u : 0u};
  if (!prepared_) return st;
  st.networks.push_back(ac_.pi().to_data("pi"));
  st.networks.push_back(ac_.vf().to_data("vf"));
  st.floats["log_std"] = to_floats(ac_.log_std());
  const bool adam = critic_.method == rl::CriticMethod::kAdam;
  if (adam) {
    st.floats["critic_adam_m"] = to_floats(critic_adam_.m());
    st.floats["critic_adam_v"] = to_floats(critic_adam_.v());
  }
  st.floats["act_low"] = act_space_.low;
  st.floats["act_high"] = act_space_.high;
  st.u64s["space"] = {obs_dim_, act_space_.kind, act_space_.dim, act_space_.n, state_dim_};
  st.u64s["counters"] = {steps_, iteration_, adam ? critic_adam_.t() : 0u};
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

void TrpoLearner::load_state(const LearnerState& st) {
  auto u64 = [&](const char* k, size_t n) -> const std::vector<uint64_t>& {
    auto it = st.u64s.find(k);
    if (it == st.u64s.end() || it->second.size() != n)
      fail(LFD_E_FORMAT, "trpo checkpoint lacks '%s' or it has the wrong size", k);
    return it->second;
  };
  auto f32 = [&](const char* k) -> const std::vector<float>& {
    auto it = st.floats.find(k);
    if (it == st.floats.end()) fail(LFD_E_FORMAT, "trpo checkpoint lacks '%s'", k);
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
    fail(LFD_E_FORMAT, "trpo checkpoint has an invalid action space");
  if (st.networks.size() != 2 || st.networks[0].name != "pi" || st.networks[1].name != "vf")
    fail(LFD_E_FORMAT, "trpo checkpoint must hold the networks 'pi' and 'vf'");
  rl::ActorCritic ac(static_cast<uint32_t>(sp[0]), as, st.networks[0], st.networks[1],
                     f32("log_std"));
  {
    Rng r(0);
    rl::ActorCriticSpec n = net_;
    n.obs_dim = static_cast<uint32_t>(sp[0]);
    n.act_space = as;
    if (ac.num_params() != rl::ActorCritic(n, r).num_params())
      fail(LFD_E_FORMAT, "trpo checkpoint networks do not match the config's 'hidden'");
  }
  const auto& c = u64("counters", 3);
  nn::Adam adam;
  if (critic_.method == rl::CriticMethod::kAdam) {
    nn::Adam::Options ao;
    ao.lr = critic_.lr;
    adam = nn::Adam(ac.vf().num_params(), ao);
    const auto& m = f32("critic_adam_m");
    const auto& v = f32("critic_adam_v");
    if (m.size() != ac.vf().num_params() || v.size() != ac.vf().num_params())
      fail(LFD_E_FORMAT, "trpo checkpoint critic Adam state has the wrong size");
    adam.restore(from_floats(m), from_floats(v), c[2]);
  }
  rl::Collector col(col_, static_cast<uint32_t>(sp[0]), num_envs_, static_cast<uint32_t>(sp[4]));
  col.load(st, "collector.");
  CurveRecorder curve(curve_opt_, kCurveColumns);
  if (curve.enabled()) curve.load(st, "curve.");
  const auto& r = u64("rng", 6);
  std::array<uint64_t, 6> rs;
  std::copy(r.begin(), r.end(), rs.begin());
  const auto& lr = u64("last_return", 1);

  // Everything checked: commit.
  obs_dim_ = static_cast<uint32_t>(sp[0]);
  act_space_ = as;
  state_dim_ = static_cast<uint32_t>(sp[4]);
  net_.obs_dim = obs_dim_;
  net_.act_space = act_space_;
  ac_ = std::move(ac);
  critic_adam_ = std::move(adam);
  collector_ = std::move(col);
  curve_ = std::move(curve);
  rng_.set_state(rs);
  steps_ = c[0];
  iteration_ = c[1];
  std::memcpy(&last_return_, &lr[0], sizeof last_return_);
  prepared_ = true;
  started_ = iteration_ > 0;
  vec_.reset();
  view_ = nullptr;
}

}  // namespace lfd
