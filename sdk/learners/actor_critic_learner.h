// The base of the actor-critic online learners (ppo, trpo and the methods
// built on them): the state they share (settings, model, collector, RNG,
// counters, curve, env copies), its description for checkpoints, and the
// overrides that are the same for all of them.
#ifndef LFD_SDK_LEARNERS_ACTOR_CRITIC_LEARNER_H_
#define LFD_SDK_LEARNERS_ACTOR_CRITIC_LEARNER_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/rng.h"
#include "env/vec_env.h"
#include "learners/bc_init.h"
#include "learners/curve.h"
#include "learners/env_shape.h"
#include "learners/learner.h"
#include "learners/online_envs.h"
#include "learners/online_settings.h"
#include "rl/actor_critic.h"
#include "rl/rollout.h"

namespace lfd {

// A learner reads its own keys, then calls read_shared_config; implements
// prepare() (calling prepare_model() and building its optimizer when that
// returns true), iterate() (begin_iteration() first, end_iteration() last)
// and describe_optimizer().
class ActorCriticLearner : public Learner {
 public:
  bool online() const override { return true; }
  void set_env(Env* env) override;
  uint64_t steps_done() const override { return steps_; }
  bool finished() const override { return steps_ >= set_.total_steps; }
  uint64_t default_budget() const override { return set_.total_steps; }
  bool trained() const override { return iteration_ > 0; }
  // The deterministic policy on raw observations, with metadata config,
  // sdk_version, env, train_steps, train_return (and bc_init_* when the
  // policy was initialized from demonstrations).
  PolicySnapshot export_policy() const override;

  uint64_t iterations() const { return iteration_; }
  uint32_t steps_per_iteration() const { return set_.num_envs * set_.collector.steps; }
  // The model and the last rollout (normalized observations), e.g. for
  // tests that measure a step independently.
  const rl::ActorCritic& model() const { return ac_; }
  const rl::RolloutBuffer& buffer() const { return buf_; }
  const RunningNormalizer& obs_stats() const { return collector_.obs_stats(); }
  // What the initialization from demonstrations did (done false without it).
  const BcInitStats& bc_init_stats() const { return bc_init_; }

  // The episodes a rollout ended: their mean raw return into *last_return
  // (unchanged when none ended) and the curve row's train_return /
  // train_success (NaN when none). With a distributed `coll`, over the
  // episodes of every rank's rollout.
  static void summarize_episodes(const rl::RolloutEpisodes& eps, double* last_return,
                                 CurveRow* row, const Collective* coll = nullptr);

 protected:
  // owner: "learner 'NAME'" for messages (a string literal).
  explicit ActorCriticLearner(const char* owner) : owner_(owner) {}

  // Reads the shared keys (read_online_settings), finishes r, checks the
  // settings, keeps the resolved config, seeds the RNG with seed ^ rng_salt
  // and sets up the curve with the learner's columns.
  // bc_defaults: see read_online_settings.
  void read_shared_config(ConfigReader& r, bool normalize_reward_default, uint64_t rng_salt,
                          std::vector<std::string> curve_columns,
                          const BcInitOptions* bc_defaults = nullptr);
  // A fresh replica's own action-sampling and minibatch streams.
  void on_replica_set() override;
  // Builds once what the learner needs from env_ (before binding envs).
  virtual void prepare() = 0;
  // The first time: shape_, ac_ and collector_ from env_, then, with
  // bc_init_steps > 0, the observation statistics seeded with the
  // demonstrations and the policy cloned from them (bc_init.h); prepared_
  // set. Returns true then (the learner builds its optimizer), false
  // afterwards. Throws (and prepares nothing) when the demonstrations are
  // missing or do not fit the env.
  bool prepare_model();
  // What prepare_model builds, from any demonstrations and BC options (irpo
  // clones anew in every iteration): a model for env_ initialized from
  // `seed`, its collector, and with bc.steps > 0 the statistics seeded with
  // `demos` and the policy cloned from them (minibatch order from `seed`).
  // With `start` the model is a copy of start->ac instead of a new one, its
  // observation statistics start->obs_stats (not seeded with `demos`: the
  // copied networks expect inputs normalized as before) and its return
  // statistics start->return_stats; cloning then fine-tunes that copy.
  struct ModelStart {
    const rl::ActorCritic* ac;
    const RunningNormalizer* obs_stats;
    const RunningNormalizer* return_stats;
  };
  struct FreshModel {
    EnvShape shape;
    rl::ActorCritic ac;
    rl::Collector collector;
    BcInitStats bc;
    std::string digest;  // demos_digest(demos) when cloned
  };
  FreshModel build_model(const std::vector<Dataset>& demos, const BcInitOptions& bc,
                         uint64_t seed, const ModelStart* start = nullptr) const;
  // Makes m the learner's model (shape, model, collector, cloning stats,
  // env name; prepared_ set). Cannot fail.
  void adopt_model(FreshModel&& m);
  // The start of every iteration: LFD_E_STATE without an env, prepare(), the
  // env copies bound, the curve's clock running. Returns the vector env.
  // A replica agrees with the others on that start, then, in its first
  // iteration, takes rank 0's parameters and statistics (a fresh job) or
  // checks that every rank holds the same parameters (a resumed one).
  VecEnv& begin_iteration();
  // The iteration's rollout into buf_ (its episodes into *eps) and its
  // advantages, reporting progress (and honouring a cancel) about every
  // 100 ms within the rollout: a rollout on a slow env takes many seconds.
  void collect_rollout(VecEnv& vec, rl::RolloutEpisodes* eps, ProgressReporter& progress);
  // The end: the curve row recorded (rank 0 only; its clock paused
  // afterwards, also when recording throws), a replica's parameter checksum
  // compared, progress reported; returns the report.
  TrainReport end_iteration(const CurveRow& row, double loss, ProgressReporter& progress);

  // The shared state in lfd 1.1's layout: "prepared", the initialization
  // from demonstrations, the spaces, networks "pi" and "vf", "log_std",
  // "counters" (steps, iterations, the optimizer's step count), "rng",
  // "last_return", "collector.*" and, with a curve, "curve.*"; the learner's
  // own entries through describe_optimizer.
  void describe_state(StateArchive& ar) override;
  // The learner's optimizer state; `t` is its step count as stored in
  // "counters" (optimizer_steps() when saving). Loading: after ac_ is built.
  virtual void describe_optimizer(StateArchive& ar, uint64_t t) = 0;
  virtual uint64_t optimizer_steps() const = 0;

  const char* owner_;
  OnlineSettings set_;
  uint64_t rng_salt_ = 0;
  std::vector<std::string> curve_columns_;

  bool prepared_ = false;
  EnvShape shape_;
  rl::ActorCritic ac_;
  rl::Collector collector_;
  Rng rng_;
  uint64_t steps_ = 0, iteration_ = 0;
  double last_return_ = NAN;
  BcInitStats bc_init_;
  std::string bc_init_digest_;  // dataset digests of the cloned demonstrations
  std::string env_name_;        // the env prepared on (policy metadata)
  CurveRecorder curve_;
  OnlineEnvs envs_;
  rl::RolloutBuffer buf_;

 private:
  void describe_bc_init(StateArchive& ar);
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_ACTOR_CRITIC_LEARNER_H_
