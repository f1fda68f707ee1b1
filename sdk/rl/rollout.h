// On-policy rollouts: a buffer of T steps x N envs and a collector that fills
// it by stepping a VecEnv with an ActorCritic, normalizing observations and
// scaling rewards on the way.
//
// Observation normalization: a RunningNormalizer over every observation the
// policy sees, updated with each step's N observations before they are
// normalized (as SB3's VecNormalize). The buffer holds the normalized values,
// so the update sees exactly what the policy saw.
// Reward scaling (VecNormalize's): per env a discounted return
// g <- gamma * g + r (reset to 0 when an episode ends), a RunningNormalizer of g
// updated every step, and r' = clip(r / sqrt(var(g) + eps), +-reward_clip).
//
// Resume semantics (so a checkpoint taken between rollouts resumes bit for
// bit): rollout k starts by resetting the vector env with seed
// rollout_seed(seed, k) (auto-resets inside it use that seed's episode
// seeds). When the env has a state (state_dim > 0), every env's state at the
// end of rollout k - 1 is then restored with set_state and its step count
// with Env::continue_episode_at, so episodes continue across rollouts and
// still end at the horizon; without one, every rollout starts fresh episodes (the
// previous rollout's last steps are bootstrapped like a truncation). Both
// the states and the running returns are part of save()/load().
#ifndef LFD_SDK_RL_ROLLOUT_H_
#define LFD_SDK_RL_ROLLOUT_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/collective.h"
#include "core/rng.h"
#include "data/state_archive.h"
#include "env/vec_env.h"
#include "nn/tensor.h"
#include "rl/actor_critic.h"
#include "core/normalizer.h"

namespace lfd::rl {

// Entry t * envs + i is env i at step t (column of obs / act).
struct RolloutBuffer {
  uint32_t steps = 0, envs = 0;
  nn::Matrix obs;                  // obs_dim x T*N, normalized
  nn::Matrix act;                  // act_rows x T*N, as sampled (before clipping)
  std::vector<float> reward;       // scaled when reward scaling is on
  std::vector<float> value, log_prob;
  std::vector<uint32_t> end_flags;
  std::vector<float> final_value;  // value of the final observation where TRUNCATED
  std::vector<float> last_value;   // N: value of the observation after the last step
  std::vector<float> advantage, ret;  // filled by compute_advantages
  size_t size() const { return static_cast<size_t>(steps) * envs; }
  // GAE (rl/gae.h) into advantage and ret.
  void compute_advantages(float gamma, float lambda);
};

struct CollectorOptions {
  uint32_t steps = 2048;         // per env and rollout
  float gamma = 0.99f;           // for reward scaling
  bool normalize_obs = true, normalize_reward = true;
  double obs_clip = 10.0, reward_clip = 10.0;
  uint64_t seed = 0;             // env seeds
};

// Episodes that ended during a rollout (raw, unscaled rewards).
struct RolloutEpisodes {
  std::vector<double> returns;
  std::vector<uint32_t> lengths;
  uint32_t successes = 0;
};

// The seed of rollout k's vector-env reset.
uint64_t rollout_seed(uint64_t seed, uint64_t k);

class Collector {
 public:
  Collector() = default;
  Collector(const CollectorOptions& o, uint32_t obs_dim, uint32_t num_envs, uint32_t state_dim);

  // Rollout number k (0, 1, ...). Throws what the env throws; the collector
  // is then unchanged except for its statistics (the caller should stop).
  // on_step, if given, is called after every vector step with the env steps
  // taken so far in this rollout (progress and cancellation within a rollout:
  // what it throws, collect throws).
  void collect(VecEnv& vec, const ActorCritic& ac, uint64_t k, Rng& rng, RolloutBuffer* buf,
               RolloutEpisodes* episodes,
               const std::function<void(uint64_t)>& on_step = nullptr);

  // Makes the collector one replica's (core/collective.h; null = one
  // process, not owned): env seeds of its rank (rank_seed); a rollout
  // normalizes with the statistics of its start and, at its end, merges
  // every rank's observations and returns into them exactly, with every
  // rank's outcome (a rank that fails makes every rank's collect throw
  // there). One sum per rollout: the ranks step their envs independently.
  void set_collective(const Collective* c) { coll_ = c; }
  // The statistics of rank 0 on every rank.
  void broadcast_stats();

  const RunningNormalizer& obs_stats() const { return obs_stats_; }
  // Adds raw observations (obs_dim x N) to the observation statistics, as if
  // the policy had seen them (BC initialization seeds them with the
  // demonstrations). LFD_E_DIMENSION for another row count.
  void seed_obs_stats(const nn::Matrix& obs);
  // Replaces the observation and return statistics (a model carried over
  // from another collector). LFD_E_DIMENSION for another observation size.
  void set_stats(const RunningNormalizer& obs, const RunningNormalizer& ret);
  const RunningNormalizer& return_stats() const { return ret_stats_; }
  const CollectorOptions& options() const { return opt_; }
  uint32_t num_envs() const { return num_envs_; }

  // The statistics, running returns and continued episodes as state entries
  // ("collector", "obs_stats", ...). Loading: into a collector made with the
  // same options and sizes (LFD_E_FORMAT otherwise).
  void describe(StateArchive& ar);

 private:
  CollectorOptions opt_;
  uint32_t obs_dim_ = 0, num_envs_ = 0, state_dim_ = 0;
  RunningNormalizer obs_stats_, ret_stats_;
  std::vector<double> running_return_;  // reward scaling, per env
  std::vector<double> episode_return_;  // raw, per env (for reports)
  std::vector<uint64_t> episode_length_;
  std::vector<double> env_state_;       // num_envs * state_dim, valid when has_state_
  bool has_state_ = false;
  const Collective* coll_ = nullptr;
  // Scratch.
  std::vector<double> sums_, step_sums_;
  std::vector<float> raw_obs_, next_obs_, final_obs_, rew_, ret_f_;
  std::vector<uint32_t> flags_;
  nn::Matrix x_, a_, fx_;
  nn::RowVector lp_, v_, fv_;
};

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_ROLLOUT_H_
