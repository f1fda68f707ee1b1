// Demonstrations flattened into column-per-sample matrices for minibatch
// training, and an epoch-shuffling minibatch sampler. Shared by every
// offline learner.
#ifndef LFD_SDK_DATA_TRANSITIONS_H_
#define LFD_SDK_DATA_TRANSITIONS_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/rng.h"
#include "data/dataset.h"
#include "data/state_archive.h"

namespace lfd {

struct Transitions {
  uint32_t obs_dim = 0, act_dim = 0;
  Eigen::MatrixXf obs;       // obs_dim x N
  Eigen::MatrixXf act;       // act_dim x N
  Eigen::MatrixXf next_obs;  // obs_dim x N
  Eigen::VectorXf rew;       // N
  std::vector<uint8_t> terminal;  // 1 when the episode terminated (not truncated) after it
  std::vector<int32_t> level;     // quality level of the episode
  std::vector<uint32_t> episode;  // index of the episode over all datasets
  std::vector<uint32_t> step;     // time step within the episode

  size_t size() const { return rew.size(); }
  // Flattens the complete episodes of every dataset, in order.
  static Transitions from(const std::vector<Dataset>& datasets);
  uint32_t num_episodes() const { return episode.empty() ? 0 : episode.back() + 1; }
  // Appends t's columns (an empty *this takes t's dimensions). t's episode
  // numbers continue after this one's; empty level/episode/step vectors in t
  // count as 0. LFD_E_DIMENSION when the dimensions or t's column counts
  // disagree (nothing is appended then).
  void append(const Transitions& t);
};

// Copies the columns `idx` of src into dst (resized to rows x idx.size()).
void gather_columns(const Eigen::MatrixXf& src, const uint32_t* idx, size_t n,
                    Eigen::MatrixXf& dst);

// Visits a pool of sample indices in a fresh random order each epoch.
class EpochSampler {
 public:
  EpochSampler() = default;
  explicit EpochSampler(std::vector<uint32_t> pool) : pool_(std::move(pool)) {}
  // Starts a new epoch (shuffles with rng).
  void shuffle(Rng& rng);
  // Up to n indices of the current epoch; fewer at its end; 0 when done.
  size_t next(size_t n, const uint32_t** out);
  bool epoch_done() const { return pos_ >= order_.size(); }
  size_t pool_size() const { return pool_.size(); }
  const std::vector<uint32_t>& order() const { return order_; }
  size_t position() const { return pos_; }
  // The epoch's order and position as two entries of a learner's state.
  // Loading: the order must be empty or a permutation of the pool, the
  // position within it (LFD_E_FORMAT otherwise).
  void describe(StateArchive& ar, const std::string& order_key, const std::string& pos_key);

 private:
  std::vector<uint32_t> pool_, order_;
  size_t pos_ = 0;
};

// Minibatches from ranked quality levels: the same number of transitions
// from each level (with replacement), or uniformly from their pool.
class LevelSampler {
 public:
  LevelSampler() = default;
  // level_of: the quality level of each transition; levels: the levels to
  // sample, in rank order (rank 0 first, usually the best). LFD_E_STATE
  // naming a level without transitions.
  LevelSampler(const std::vector<int32_t>& level_of, const std::vector<int32_t>& levels);
  size_t num_levels() const { return members_.size(); }
  size_t level_size(size_t rank) const { return members_[rank].size(); }
  const std::vector<uint32_t>& members(size_t rank) const { return members_[rank]; }
  // Appends per_level indices from each level in rank order to *idx and
  // their ranks to *rank (both cleared first).
  void sample_balanced(size_t per_level, Rng& rng, std::vector<uint32_t>* idx,
                       std::vector<uint32_t>* rank) const;
  // n indices uniformly over every sampled level's transitions.
  void sample_pooled(size_t n, Rng& rng, std::vector<uint32_t>* idx,
                     std::vector<uint32_t>* rank) const;

 private:
  std::vector<std::vector<uint32_t>> members_;
  std::vector<uint32_t> all_, rank_of_all_;
};

}  // namespace lfd

#endif  // LFD_SDK_DATA_TRANSITIONS_H_
