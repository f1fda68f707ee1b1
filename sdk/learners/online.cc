#include "learners/online.h"

#include <cmath>
#include <cstring>

#include "core/error.h"
#include "data/dataset_io.h"
#include "data/transitions.h"

namespace lfd {

OnlineSettings read_online_settings(ConfigReader& r, bool normalize_reward_default) {
  OnlineSettings s;
  s.num_envs = static_cast<uint32_t>(r.get_int("num_envs", 1, 1, 4096));
  s.num_threads = static_cast<uint32_t>(r.get_int("num_threads", 1, 1, 256));
  s.collector.steps = static_cast<uint32_t>(r.get_int("steps_per_rollout", 2048, 1, 1 << 20));
  s.gamma = static_cast<float>(r.get_double("gamma", 0.99, 0.0, 1.0));
  s.lambda = static_cast<float>(r.get_double("lambda", 0.95, 0.0, 1.0));
  s.net.hidden.clear();
  for (int64_t h : r.get_int_list("hidden", {64, 64}, 1, 8192))
    s.net.hidden.push_back(static_cast<uint32_t>(h));
  s.net.activation =
      r.get_choice("activation", "tanh", {"tanh", "relu"}) == "tanh" ? Activation::kTanh
                                                                       : Activation::kRelu;
  s.net.log_std_init = static_cast<float>(r.get_double("log_std_init", 0.0, -20.0, 2.0));
  s.net.ortho_init = r.get_bool("ortho_init", true);
  s.collector.normalize_obs = r.get_bool("normalize_obs", true);
  s.collector.normalize_reward = r.get_bool("normalize_reward", normalize_reward_default);
  s.collector.obs_clip = r.get_double("obs_clip", 10.0, 1e-3, 1e6);
  s.collector.reward_clip = r.get_double("reward_clip", 10.0, 1e-3, 1e6);
  s.total_steps = static_cast<uint64_t>(r.get_int("steps", 1000000, 1, int64_t{1} << 50));
  s.seed = static_cast<uint64_t>(r.get_int("seed", 0, 0, INT64_MAX));
  s.curve = read_curve_options(r);
  s.bc_init = read_bc_init_options(r);
  s.collector.gamma = s.gamma;
  s.collector.seed = s.seed;
  return s;
}

void check_online_settings(const OnlineSettings& s, const char* owner) {
  if (s.num_threads > s.num_envs)
    fail(LFD_E_CONFIG, "%s: 'num_threads' (%u) must not exceed 'num_envs' (%u)", owner,
         s.num_threads, s.num_envs);
}

EnvShape EnvShape::of(const EnvSpec& spec) {
  EnvShape s;
  s.obs_dim = spec.obs_dim;
  s.state_dim = spec.state_dim;
  s.act_space = spec.act_space;
  return s;
}

bool EnvShape::fits(const EnvSpec& spec) const {
  return spec.obs_dim == obs_dim && spec.act_space.compatible(act_space) &&
         spec.state_dim == state_dim;
}

void check_env_fits(const Env* env, bool prepared, const EnvShape& shape, const char* owner) {
  if (env == nullptr || !prepared) return;
  const EnvSpec& s = env->spec();
  if (!shape.fits(s))
    fail(LFD_E_DIMENSION, "%s was trained on %u observation values and %s actions (state_dim "
         "%u); env '%s' has %u, %s, %u", owner, shape.obs_dim, shape.act_space.describe().c_str(),
         shape.state_dim, s.name.c_str(), s.obs_dim, s.act_space.describe().c_str(), s.state_dim);
}

VecEnv& OnlineEnvs::bind(Env* env, uint32_t num_envs, uint32_t num_threads, const EnvShape& shape,
                         const char* owner) {
  // Copies are made from the env's name: a differently named env (other
  // options) needs new copies.
  if (vec_ && name_ == env->spec().name) {
    view_->set_target(env);
    return *vec_;
  }
  vec_.reset();
  view_ = nullptr;
  std::vector<std::unique_ptr<Env>> envs;
  auto view = std::make_unique<rl::EnvView>(env);
  rl::EnvView* v = view.get();
  envs.push_back(std::move(view));
  const std::string name = env->spec().name;
  for (uint32_t i = 1; i < num_envs; ++i) {
    std::unique_ptr<Env> e;
    try {
      e = make_env(name, Config());
    } catch (const Error& err) {
      fail(LFD_E_CONFIG, "%s: 'num_envs' = %u needs copies of the env, made from its name '%s', "
           "which failed (%s); a host (callback) env supports only num_envs=1", owner, num_envs,
           name.c_str(), err.what());
    }
    if (!shape.fits(e->spec()))
      fail(LFD_E_CONFIG, "%s: env made from '%s' differs from the given env; a host (callback) "
           "env supports only num_envs=1", owner, name.c_str());
    envs.push_back(std::move(e));
  }
  vec_ = std::make_unique<VecEnv>(std::move(envs), num_threads);
  view_ = v;
  name_ = name;
  return *vec_;
}

void OnlineEnvs::set_target(Env* env) {
  if (view_) view_->set_target(env);
}

void OnlineEnvs::drop() {
  vec_.reset();
  view_ = nullptr;
  name_.clear();
}

const std::vector<uint64_t>& state_u64s(const LearnerState& st, const std::string& key, size_t n,
                                        const std::string& algorithm) {
  auto it = st.u64s.find(key);
  if (it == st.u64s.end() || (n != SIZE_MAX && it->second.size() != n))
    fail(LFD_E_FORMAT, "%s checkpoint lacks '%s' or it has the wrong size", algorithm.c_str(),
         key.c_str());
  return it->second;
}

const std::vector<float>& state_floats(const LearnerState& st, const std::string& key,
                                       const std::string& algorithm) {
  auto it = st.floats.find(key);
  if (it == st.floats.end())
    fail(LFD_E_FORMAT, "%s checkpoint lacks '%s'", algorithm.c_str(), key.c_str());
  return it->second;
}

void save_model(const rl::ActorCritic& ac, const EnvShape& shape, LearnerState* st) {
  st->networks.push_back(ac.pi().to_data("pi"));
  st->networks.push_back(ac.vf().to_data("vf"));
  st->floats["log_std"].assign(ac.log_std().data(), ac.log_std().data() + ac.log_std().size());
  st->floats["act_low"] = shape.act_space.low;
  st->floats["act_high"] = shape.act_space.high;
  st->u64s["space"] = {shape.obs_dim, shape.act_space.kind, shape.act_space.dim,
                       shape.act_space.n, shape.state_dim};
}

rl::ActorCritic load_model(const LearnerState& st, const rl::ActorCriticSpec& net,
                           const std::string& algorithm, EnvShape* shape) {
  const auto& sp = state_u64s(st, "space", 5, algorithm);
  ActionSpace as;
  as.kind = static_cast<uint32_t>(sp[1]);
  as.dim = static_cast<uint32_t>(sp[2]);
  as.n = static_cast<uint32_t>(sp[3]);
  as.low = state_floats(st, "act_low", algorithm);
  as.high = state_floats(st, "act_high", algorithm);
  if ((as.kind != LFD_SPACE_BOX && as.kind != LFD_SPACE_DISCRETE) ||
      (!as.low.empty() && as.low.size() != as.dim) || as.low.size() != as.high.size())
    fail(LFD_E_FORMAT, "%s checkpoint has an invalid action space", algorithm.c_str());
  if (st.networks.size() != 2 || st.networks[0].name != "pi" || st.networks[1].name != "vf")
    fail(LFD_E_FORMAT, "%s checkpoint must hold the networks 'pi' and 'vf'", algorithm.c_str());
  const uint32_t obs_dim = static_cast<uint32_t>(sp[0]);
  rl::ActorCritic ac(obs_dim, as, st.networks[0], st.networks[1],
                     state_floats(st, "log_std", algorithm));
  rl::ActorCriticSpec n = net;
  n.obs_dim = obs_dim;
  n.act_space = as;
  Rng r(0);
  if (ac.num_params() != rl::ActorCritic(n, r).num_params())
    fail(LFD_E_FORMAT, "%s checkpoint networks do not match the config's 'hidden'",
         algorithm.c_str());
  shape->obs_dim = obs_dim;
  shape->act_space = as;
  shape->state_dim = static_cast<uint32_t>(sp[4]);
  return ac;
}

void save_rng(const Rng& rng, const std::string& key, LearnerState* st) {
  const auto rs = rng.state();
  st->u64s[key] = std::vector<uint64_t>(rs.begin(), rs.end());
}

std::array<uint64_t, 6> load_rng(const LearnerState& st, const std::string& key,
                                 const std::string& algorithm) {
  const auto& r = state_u64s(st, key, 6, algorithm);
  std::array<uint64_t, 6> rs;
  std::copy(r.begin(), r.end(), rs.begin());
  return rs;
}

void save_double(double v, const std::string& key, LearnerState* st) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  st->u64s[key] = {bits};
}

double load_double(const LearnerState& st, const std::string& key, const std::string& algorithm) {
  const uint64_t bits = state_u64s(st, key, 1, algorithm)[0];
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void summarize_episodes(const rl::RolloutEpisodes& eps, double* last_return, CurveRow* row) {
  if (eps.returns.empty()) return;
  double sum = 0;
  for (double r : eps.returns) sum += r;
  const double n = static_cast<double>(eps.returns.size());
  *last_return = sum / n;
  row->train_return = *last_return;
  row->train_success = static_cast<double>(eps.successes) / n;
}

PolicySnapshot online_snapshot(const rl::ActorCritic& ac, const std::string& algorithm,
                               const RunningNormalizer* obs_stats, const Config& resolved,
                               uint64_t steps, double last_return) {
  PolicySnapshot s = ac.snapshot(algorithm, obs_stats);
  s.metadata["config"] = config_to_text(resolved);
  s.metadata["sdk_version"] =
      strformat("%d.%d.%d", LFD_VERSION_MAJOR, LFD_VERSION_MINOR, LFD_VERSION_PATCH);
  s.metadata["train_steps"] = std::to_string(steps);
  if (!std::isnan(last_return)) s.metadata["train_return"] = strformat("%.6g", last_return);
  return s;
}

TrainReport finish_iteration(CurveRecorder& curve, const Env& env, const CurveRow& row,
                             const std::function<PolicySnapshot()>& policy, uint64_t iteration,
                             double loss, double last_return, bool finished,
                             ProgressReporter& progress) {
  try {
    curve.record(env, row, policy);
  } catch (...) {
    curve.pause_clock();
    throw;
  }
  curve.pause_clock();
  TrainReport report;
  report.iteration = iteration;
  report.steps = row.steps;
  report.loss = loss;
  report.train_return = last_return;
  report.finished = finished;
  progress.report(row.steps, loss, last_return);
  report.elapsed_seconds = progress.elapsed();
  return report;
}

void ActorCriticLearner::read_shared_config(ConfigReader& r, bool normalize_reward_default,
                                            uint64_t rng_salt,
                                            std::vector<std::string> curve_columns) {
  set_ = read_online_settings(r, normalize_reward_default);
  r.finish();
  check_online_settings(set_, owner_);
  resolved_ = r.resolved();
  rng_.seed_with(set_.seed ^ rng_salt);
  curve_columns_ = std::move(curve_columns);
  curve_ = new_curve();
}

void ActorCriticLearner::set_env(Env* env) {
  check_env_fits(env, prepared_, shape_, owner_);
  env_ = env;
  envs_.set_target(env);
}

bool ActorCriticLearner::prepare_model() {
  if (prepared_) return false;
  const EnvShape shape = EnvShape::of(env_->spec());
  const bool bc = set_.bc_init.steps > 0;
  if (bc)
    check_bc_init_demos(demos_, shape.obs_dim, shape.act_space, env_->spec().name, owner_);
  rl::ActorCriticSpec net = set_.net;
  net.obs_dim = shape.obs_dim;
  net.act_space = shape.act_space;
  Rng init(set_.seed);
  rl::ActorCritic ac(net, init);
  rl::Collector col(set_.collector, shape.obs_dim, set_.num_envs, shape.state_dim);
  BcInitStats stats;
  std::string digest;
  if (bc) {
    const Transitions t = Transitions::from(demos_);
    // The cloned policy sees its inputs normalized as the rollouts will
    // normalize them: by statistics that start from the demonstrations.
    if (set_.collector.normalize_obs) col.seed_obs_stats(t.obs);
    const BcInitData d = bc_init_data(t, shape.act_space,
                                      set_.collector.normalize_obs ? &col.obs_stats() : nullptr);
    stats = bc_init_train(set_.bc_init, d, set_.seed, &ac, owner_);
    for (const Dataset& ds : demos_) digest += (digest.empty() ? "" : ",") + dataset_digest(ds);
  }
  shape_ = shape;
  ac_ = std::move(ac);
  collector_ = std::move(col);
  bc_init_ = stats;
  bc_init_digest_ = digest;
  prepared_ = true;
  return true;
}

void ActorCriticLearner::save_bc_init(LearnerState* st) const {
  if (set_.bc_init.steps == 0) return;
  if (!prepared_) {
    st->datasets = demos_;
    return;
  }
  if (!bc_init_.done) return;
  uint64_t before, after;
  std::memcpy(&before, &bc_init_.loss_before, sizeof before);
  std::memcpy(&after, &bc_init_.loss_after, sizeof after);
  st->u64s["bc_init"] = {bc_init_.steps, bc_init_.transitions, before, after};
  st->strings["bc_init.digest"] = bc_init_digest_;
}

void ActorCriticLearner::load_bc_init(const LearnerState& st, const std::string& algorithm) {
  BcInitStats stats;
  std::string digest;
  if (st.u64s.count("bc_init")) {
    const auto& v = state_u64s(st, "bc_init", 4, algorithm);
    stats.done = true;
    stats.steps = v[0];
    stats.transitions = v[1];
    std::memcpy(&stats.loss_before, &v[2], sizeof stats.loss_before);
    std::memcpy(&stats.loss_after, &v[3], sizeof stats.loss_after);
    auto it = st.strings.find("bc_init.digest");
    if (it == st.strings.end())
      fail(LFD_E_FORMAT, "%s checkpoint lacks 'bc_init.digest'", algorithm.c_str());
    digest = it->second;
  }
  // Demonstrations are stored only while they are still to be cloned.
  if (!st.datasets.empty()) demos_ = st.datasets;
  bc_init_ = stats;
  bc_init_digest_ = digest;
}

VecEnv& ActorCriticLearner::begin_iteration() {
  if (env_ == nullptr)
    fail(LFD_E_STATE, "%s is online; call lfd_learner_set_env first", owner_);
  prepare();
  VecEnv& vec = envs_.bind(env_, set_.num_envs, set_.num_threads, shape_, owner_);
  started_ = true;
  curve_.resume_clock();
  return vec;
}

PolicySnapshot ActorCriticLearner::export_policy() const {
  if (!trained())
    fail(LFD_E_STATE, "%s has not been trained yet; call lfd_learner_train first", owner_);
  PolicySnapshot s = online_snapshot(
      ac_, algorithm(), set_.collector.normalize_obs ? &collector_.obs_stats() : nullptr,
      resolved_, steps_, last_return_);
  if (bc_init_.done) {
    s.metadata["dataset_digest"] = bc_init_digest_;
    s.metadata["bc_init_loss"] = strformat("%.6g", bc_init_.loss_after);
    s.metadata["bc_init_transitions"] = std::to_string(bc_init_.transitions);
  }
  return s;
}

}  // namespace lfd
