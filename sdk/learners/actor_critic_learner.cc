#include "learners/actor_critic_learner.h"

#include <cmath>
#include <cstring>
#include <exception>

#include "core/error.h"
#include "data/dataset_io.h"
#include "data/transitions.h"
#include "learners/snapshot_metadata.h"

namespace lfd {

void ActorCriticLearner::summarize_episodes(const rl::RolloutEpisodes& eps, double* last_return,
                                            CurveRow* row, const Collective* coll) {
  double sum = 0;
  for (double r : eps.returns) sum += r;
  // Returns, episodes, successes.
  double v[3] = {sum, static_cast<double>(eps.returns.size()),
                 static_cast<double>(eps.successes)};
  if (coll != nullptr && coll->distributed()) coll->sum(v, 3, "episode statistics");
  if (v[1] == 0) return;
  *last_return = v[0] / v[1];
  row->train_return = *last_return;
  row->train_success = v[2] / v[1];
}

void ActorCriticLearner::read_shared_config(ConfigReader& r, bool normalize_reward_default,
                                            uint64_t rng_salt,
                                            std::vector<std::string> curve_columns,
                                            const BcInitOptions* bc_defaults) {
  set_ = read_online_settings(r, normalize_reward_default, bc_defaults);
  r.finish();
  check_online_settings(set_, owner_);
  resolved_ = r.resolved();
  rng_salt_ = rng_salt;
  rng_.seed_with(set_.seed ^ rng_salt);
  curve_columns_ = std::move(curve_columns);
  curve_ = CurveRecorder(set_.curve, curve_columns_);
}

void ActorCriticLearner::on_replica_set() {
  rng_.seed_with(rank_seed(set_.seed ^ rng_salt_, replica_rank_));
}

void ActorCriticLearner::set_env(Env* env) {
  check_env_fits(env, prepared_, shape_, owner_);
  env_ = env;
  envs_.set_target(env);
}

ActorCriticLearner::FreshModel ActorCriticLearner::build_model(const std::vector<Dataset>& demos,
                                                               const BcInitOptions& bc,
                                                               uint64_t seed,
                                                               const ModelStart* start) const {
  const EnvShape shape = EnvShape::of(env_->spec());
  const bool clone = bc.steps > 0;
  if (clone) check_bc_init_demos(demos, shape.obs_dim, shape.act_space, env_->spec().name, owner_);
  rl::ActorCriticSpec net = set_.net;
  net.obs_dim = shape.obs_dim;
  net.act_space = shape.act_space;
  Rng init(seed);
  FreshModel m{shape, rl::ActorCritic(net, init),
               rl::Collector(set_.collector, shape.obs_dim, set_.num_envs, shape.state_dim),
               BcInitStats(), std::string()};
  if (start != nullptr) {
    if (start->ac->num_params() != m.ac.num_params())
      fail(LFD_E_STATE, "%s: the model to start from has %zu parameters, this env's %zu", owner_,
           start->ac->num_params(), m.ac.num_params());
    m.ac = *start->ac;
    m.collector.set_stats(*start->obs_stats, *start->return_stats);
  }
  if (clone) {
    const Transitions t = Transitions::from(demos);
    // The cloned policy sees its inputs normalized as the rollouts will
    // normalize them: by statistics that start from the demonstrations (or,
    // from a given model, by that model's own).
    if (set_.collector.normalize_obs && start == nullptr) m.collector.seed_obs_stats(t.obs);
    const BcInitData d = bc_init_data(t, shape.act_space,
                                      set_.collector.normalize_obs ? &m.collector.obs_stats()
                                                                   : nullptr);
    m.bc = bc_init_train(bc, d, seed, &m.ac, owner_);
    m.digest = demos_digest(demos);
  }
  return m;
}

bool ActorCriticLearner::prepare_model() {
  if (prepared_) return false;
  adopt_model(build_model(demos_, set_.bc_init, set_.seed));
  return true;
}

void ActorCriticLearner::adopt_model(FreshModel&& m) {
  shape_ = m.shape;
  env_name_ = env_->spec().name;
  ac_ = std::move(m.ac);
  collector_ = std::move(m.collector);
  bc_init_ = m.bc;
  bc_init_digest_ = m.digest;
  prepared_ = true;
}

VecEnv& ActorCriticLearner::begin_iteration() {
  if (env_ == nullptr)
    fail(LFD_E_STATE, "%s is online; call lfd_learner_set_env first", owner_);
  VecEnv* vec = nullptr;
  auto start = [&] {
    prepare();
    vec = &envs_.bind(env_, set_.num_envs, set_.num_threads, shape_, owner_);
  };
  if (!coll_->distributed()) {
    start();
  } else {
    coll_->agreed("the start of an iteration (preparing the model, binding the env copies)",
                  start);
    if (!replicas_synced_) {
      check_replica_config();
      nn::Vector p;
      ac_.get_params(&p);
      if (iteration_ == 0) {
        coll_->broadcast_from_root(p.data(), static_cast<size_t>(p.size()), "initial parameters");
        ac_.set_params(p);
        collector_.set_collective(coll_.get());
        collector_.broadcast_stats();
      } else {
        coll_->check_identical(p.data(), static_cast<size_t>(p.size()),
                               "the parameters at the first iteration of this process");
      }
      replicas_synced_ = true;
    }
  }
  started_ = true;
  curve_.resume_clock();
  return *vec;
}

void ActorCriticLearner::collect_rollout(VecEnv& vec, rl::RolloutEpisodes* eps,
                                         ProgressReporter& progress) {
  collector_.set_collective(coll_.get());
  collector_.collect(vec, ac_, iteration_, rng_, &buf_, eps,
                     [&](uint64_t done) { progress.report(steps_ + done); });
  buf_.compute_advantages(set_.gamma, set_.lambda);
}

TrainReport ActorCriticLearner::end_iteration(const CurveRow& row, double loss,
                                              ProgressReporter& progress) {
  std::exception_ptr err;
  try {
    if (coll_->rank() == 0) curve_.record(env_, row, [this] { return export_policy(); });
  } catch (...) {
    err = std::current_exception();
  }
  curve_.pause_clock();
  if (coll_->distributed()) {
    nn::Vector p;
    ac_.get_params(&p);
    coll_->check_identical(p.data(), static_cast<size_t>(p.size()),
                           "the parameters after an iteration", err);
  } else if (err) {
    std::rethrow_exception(err);
  }
  TrainReport report;
  report.iteration = iteration_;
  report.steps = row.steps;
  report.loss = loss;
  report.train_return = last_return_;
  report.finished = finished();
  progress.report(row.steps, loss, last_return_);
  report.elapsed_seconds = progress.elapsed();
  return report;
}

PolicySnapshot ActorCriticLearner::export_policy() const {
  if (!trained())
    fail(LFD_E_STATE, "%s has not been trained yet; call lfd_learner_train first", owner_);
  PolicySnapshot s =
      ac_.snapshot(algorithm(), set_.collector.normalize_obs ? &collector_.obs_stats() : nullptr);
  set_common_metadata(resolved_, &s);
  if (!env_name_.empty()) s.metadata["env"] = env_name_;
  s.metadata["train_steps"] = std::to_string(steps_);
  if (!std::isnan(last_return_)) s.metadata["train_return"] = strformat("%.6g", last_return_);
  if (bc_init_.done) {
    s.metadata["dataset_digest"] = bc_init_digest_;
    s.metadata["bc_init_loss"] = strformat("%.6g", bc_init_.loss_after);
    s.metadata["bc_init_transitions"] = std::to_string(bc_init_.transitions);
  }
  return s;
}

void ActorCriticLearner::describe_bc_init(StateArchive& ar) {
  if (set_.bc_init.steps == 0) return;
  // Before the first iteration: the demonstrations still to be cloned.
  if (!prepared_) {
    ar.datasets(demos_);
    return;
  }
  if (ar.saving() ? bc_init_.done : ar.has("bc_init")) {
    bc_init_.done = true;
    ar.pack("bc_init", bc_init_.steps, bc_init_.transitions, bc_init_.loss_before,
            bc_init_.loss_after);
    ar.item("bc_init.digest", bc_init_digest_);
  }
}

void ActorCriticLearner::describe_state(StateArchive& ar) {
  ar.item("prepared", prepared_);
  describe_bc_init(ar);
  if (!prepared_) return;
  shape_.describe(ar);
  if (ar.loading()) {
    rl::ActorCriticSpec net = set_.net;
    net.obs_dim = shape_.obs_dim;
    net.act_space = shape_.act_space;
    Rng init(0);  // shapes only: the parameters are loaded next
    ac_ = rl::ActorCritic(net, init);
    collector_ = rl::Collector(set_.collector, shape_.obs_dim, set_.num_envs, shape_.state_dim);
  }
  ar.network("pi", ac_.pi());
  ar.network("vf", ac_.vf());
  ar.item("log_std", ac_.log_std(), static_cast<size_t>(ac_.log_std().size()));
  uint64_t t = optimizer_steps();
  ar.pack("counters", steps_, iteration_, t);
  describe_optimizer(ar, t);
  ar.rng("rng", rng_);
  ar.item("last_return", last_return_);
  ar.nested("collector.", [&](StateArchive& a) { collector_.describe(a); });
  // Only with a curve: its wall time would make otherwise equal checkpoints differ.
  if (curve_.enabled()) ar.nested("curve.", [&](StateArchive& a) { curve_.describe(a); });
  // Written by lfd 1.2 and later (the policy's "env" metadata).
  if (ar.saving() ? !env_name_.empty() : ar.has("env")) ar.item("env", env_name_);
  if (ar.loading()) {
    started_ = iteration_ > 0;
    envs_.drop();
  }
}

}  // namespace lfd
