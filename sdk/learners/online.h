// What every actor-critic online learner (ppo, trpo and the methods built on
// them) shares: the common config keys, the vector of env copies around the
// host's env, the checkpoint entries of the model and its spaces, and the
// summary of the episodes a rollout ended.
#ifndef LFD_SDK_LEARNERS_ONLINE_H_
#define LFD_SDK_LEARNERS_ONLINE_H_

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/rng.h"
#include "core/space.h"
#include "data/checkpoint.h"
#include "env/vec_env.h"
#include "core/progress.h"
#include "learners/bc_init.h"
#include "learners/curve.h"
#include "learners/learner.h"
#include "rl/actor_critic.h"
#include "rl/env_view.h"
#include "rl/rollout.h"

namespace lfd {

struct OnlineSettings {
  uint32_t num_envs = 1, num_threads = 1;
  rl::ActorCriticSpec net;          // obs_dim / act_space filled from the env later
  rl::CollectorOptions collector;   // steps, gamma, seed filled from the keys below
  float gamma = 0.99f, lambda = 0.95f;
  uint64_t total_steps = 1000000;
  uint64_t seed = 0;
  CurveOptions curve;
  BcInitOptions bc_init;            // steps 0 = no initialization from demonstrations
};

// Reads num_envs, num_threads, steps_per_rollout, gamma, lambda, hidden,
// activation, log_std_init, ortho_init, normalize_obs, normalize_reward
// (default `normalize_reward_default`), obs_clip, reward_clip, steps, seed,
// the curve keys and the bc_init keys (docs/learners/ppo.md lists them). Call after the
// learner's own keys and before r.finish(); then check_online_settings.
OnlineSettings read_online_settings(ConfigReader& r, bool normalize_reward_default);
// LFD_E_CONFIG when num_threads > num_envs.
void check_online_settings(const OnlineSettings& s, const char* owner);

// The dimensions a learner was built for.
struct EnvShape {
  uint32_t obs_dim = 0, state_dim = 0;
  ActionSpace act_space;
  static EnvShape of(const EnvSpec& spec);
  bool fits(const EnvSpec& spec) const;
};

// For set_env: LFD_E_DIMENSION naming both shapes when a prepared learner
// is given an env of other dimensions (env may be null).
void check_env_fits(const Env* env, bool prepared, const EnvShape& shape, const char* owner);

// num_envs copies of the host's env: env 0 is a view of it (not owned), the
// others are made with make_env from its name, so num_envs > 1 needs an env
// made from a spec. Rebuilt only when the env's name changes.
class OnlineEnvs {
 public:
  // LFD_E_CONFIG when a copy cannot be made or has other dimensions.
  VecEnv& bind(Env* env, uint32_t num_envs, uint32_t num_threads, const EnvShape& shape,
               const char* owner);
  void set_target(Env* env);  // the view follows env (nullptr detaches)
  void drop();                // forget the copies (after a checkpoint load)

 private:
  std::unique_ptr<VecEnv> vec_;
  rl::EnvView* view_ = nullptr;  // owned by vec_
  std::string name_;
};

// Checkpoint entries under the learner's state: networks "pi" and "vf",
// floats "log_std", "act_low", "act_high", u64s "space".
void save_model(const rl::ActorCritic& ac, const EnvShape& shape, LearnerState* st);
// Rebuilds the model; LFD_E_FORMAT (naming `algorithm`) when entries are
// missing or the networks do not fit `net`'s hidden layers.
rl::ActorCritic load_model(const LearnerState& st, const rl::ActorCriticSpec& net,
                           const std::string& algorithm, EnvShape* shape);

// Typed lookups of a learner's checkpoint entries: LFD_E_FORMAT "<algorithm>
// checkpoint lacks 'key'" when missing (or, with n != SIZE_MAX, of another size).
const std::vector<uint64_t>& state_u64s(const LearnerState& st, const std::string& key, size_t n,
                                        const std::string& algorithm);
const std::vector<float>& state_floats(const LearnerState& st, const std::string& key,
                                       const std::string& algorithm);

// The RNG and a double (bit-exact) as u64 entries.
void save_rng(const Rng& rng, const std::string& key, LearnerState* st);
std::array<uint64_t, 6> load_rng(const LearnerState& st, const std::string& key,
                                 const std::string& algorithm);
void save_double(double v, const std::string& key, LearnerState* st);
double load_double(const LearnerState& st, const std::string& key, const std::string& algorithm);


// The episodes a rollout ended: their mean raw return into *last_return
// (unchanged when none ended) and the curve row's train_return /
// train_success (NaN when none).
void summarize_episodes(const rl::RolloutEpisodes& eps, double* last_return, CurveRow* row);

// The snapshot an online learner exports: the deterministic policy on raw
// observations (`obs_stats` as its normalizer when not null) with metadata
// config, sdk_version, train_steps and train_return.
PolicySnapshot online_snapshot(const rl::ActorCritic& ac, const std::string& algorithm,
                               const RunningNormalizer* obs_stats, const Config& resolved,
                               uint64_t steps, double last_return);

// The end of an iteration: records the curve row (its clock paused
// afterwards, also when recording throws), reports progress and returns the
// report.
TrainReport finish_iteration(CurveRecorder& curve, const Env& env, const CurveRow& row,
                             const std::function<PolicySnapshot()>& policy, uint64_t iteration,
                             double loss, double last_return, bool finished,
                             ProgressReporter& progress);

// The base of the actor-critic online learners (ppo, trpo): the state they
// share (settings, model, collector, RNG, counters, curve, env copies) and
// the overrides that are the same for all of them. A learner reads its own
// keys, then calls read_shared_config; implements prepare() (calling
// prepare_model() and building its optimizer when that returns true) and
// iterate() (starting with begin_iteration()).
class ActorCriticLearner : public Learner {
 public:
  bool online() const override { return true; }
  void set_env(Env* env) override;
  uint64_t steps_done() const override { return steps_; }
  bool finished() const override { return steps_ >= set_.total_steps; }
  uint64_t default_budget() const override { return set_.total_steps; }
  bool trained() const override { return iteration_ > 0; }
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

 protected:
  // owner: "learner 'NAME'" for messages (a string literal).
  explicit ActorCriticLearner(const char* owner) : owner_(owner) {}

  // Reads the shared keys (read_online_settings), finishes r, checks the
  // settings, keeps the resolved config, seeds the RNG with seed ^ rng_salt
  // and sets up the curve with the learner's columns.
  void read_shared_config(ConfigReader& r, bool normalize_reward_default, uint64_t rng_salt,
                          std::vector<std::string> curve_columns);
  // Builds once what the learner needs from env_ (before binding envs).
  virtual void prepare() = 0;
  // The first time: shape_, ac_ and collector_ from env_, then, with
  // bc_init_steps > 0, the observation statistics seeded with the
  // demonstrations and the policy cloned from them (bc_init.h); prepared_
  // set. Returns true then (the learner builds its optimizer), false
  // afterwards. Throws (and prepares nothing) when the demonstrations are
  // missing or do not fit the env.
  bool prepare_model();
  // Checkpoint entries of the initialization: with bc_init on and the model
  // not prepared yet, the demonstrations (so a checkpoint taken before the
  // first iteration still initializes after a resume); once it ran, its
  // stats ("bc_init" u64s, "bc_init.digest" string). Nothing with bc_init off.
  void save_bc_init(LearnerState* st) const;
  // Restores what save_bc_init stored (the demonstrations replace demos_).
  // LFD_E_FORMAT (naming `algorithm`) for malformed entries, before changing
  // anything; call it after the learner's other checks.
  void load_bc_init(const LearnerState& st, const std::string& algorithm);
  // The start of every iteration: LFD_E_STATE without an env, prepare(), the
  // env copies bound, the curve's clock running. Returns the vector env.
  VecEnv& begin_iteration();
  // A new, empty recorder with this learner's curve settings (load_state).
  CurveRecorder new_curve() const { return CurveRecorder(set_.curve, curve_columns_); }

  const char* owner_;
  Config resolved_;
  OnlineSettings set_;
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
  CurveRecorder curve_;
  OnlineEnvs envs_;
  rl::RolloutBuffer buf_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_ONLINE_H_
