// N copies of one env stepped together by a small pool of threads, with
// auto-reset. Env i's k-th episode is reset with episode_seed(seed, i, k), so
// trajectories depend on the seed alone, never on the thread count or on
// which thread ran which env.
#ifndef LFD_SDK_ENV_VEC_ENV_H_
#define LFD_SDK_ENV_VEC_ENV_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "env/env.h"

namespace lfd {

// The seed of env `index`'s episode `episode` (a mix of all three).
uint64_t episode_seed(uint64_t seed, uint32_t index, uint64_t episode);

// A fixed set of worker threads that run one job over the items [0, n) and
// wait for all of them. The calling thread works too; items are claimed one
// at a time (fn(i, i + 1)), so which thread runs which item varies: fn must
// not depend on it.
class ParallelFor {
 public:
  explicit ParallelFor(uint32_t num_threads);  // >= 1; num_threads - 1 workers
  ~ParallelFor();
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  uint32_t num_threads() const { return num_threads_; }
  // Calls fn(i, i + 1) for every i in [0, n); returns when all are done.
  // fn must not throw.
  //
  // The pool is never slower than the calling thread alone, give or take
  // the probes: it times blocks of kBlockCalls calls run on the caller alone
  // and blocks run on the whole pool, uses the faster, and re-times the
  // other now and then (after 8 blocks, then twice as many each time the
  // choice holds, and never so often that probes cost over 2% of the time;
  // back to 8 when it flips). A probe of the slower mode ends once it has
  // cost four blocks of the faster. On a busy machine, or with steps too
  // cheap for a hand-off to pay, the faster is the caller alone.
  void run(uint32_t n, const std::function<void(uint32_t, uint32_t)>& fn);

  static constexpr uint32_t kBlockCalls = 16;
  static constexpr uint32_t kMaxProbeInterval = 1u << 20;  // blocks
  // Calls run on the whole pool / on the caller alone so far (for tests and
  // benchmarks).
  uint64_t pooled_calls() const { return pooled_calls_; }
  uint64_t serial_calls() const { return serial_calls_; }

 private:
  void worker();
  void take_items(const std::function<void(uint32_t, uint32_t)>& fn);
  void run_pooled(uint32_t n, const std::function<void(uint32_t, uint32_t)>& fn);

  // The adaptive choice (only the calling thread touches these).
  // Per mode ([0]: caller alone, [1]: pool): the seconds per call of its
  // last kRecent blocks, and their minimum, which a stray interrupt or page
  // fault in one block does not move. A probe restarts its mode's record.
  static constexpr int kRecent = 4;
  double recent_[2][kRecent] = {};
  int recent_count_[2] = {0, 0}, recent_next_[2] = {0, 0};
  double seconds_per_call_[2] = {0, 0};
  int block_mode_ = 0;
  bool probing_ = false;
  uint32_t block_calls_ = 0;
  uint32_t blocks_since_probe_ = 0, probe_interval_ = 8;
  std::chrono::steady_clock::time_point block_start_;
  uint64_t pooled_calls_ = 0, serial_calls_ = 0;

  uint32_t num_threads_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;  // workers wait for a job
  std::condition_variable done_;  // the caller waits for the last slice
  std::atomic<uint64_t> generation_{0};
  std::atomic<uint32_t> pending_{0};  // workers still in the current job
  std::atomic<uint32_t> next_{0};     // next unclaimed item
  const std::function<void(uint32_t, uint32_t)>* job_ = nullptr;
  uint32_t n_ = 0;
  bool stop_ = false;
};

class VecEnv {
 public:
  // envs: all with the same spec (checked). num_threads: 1..envs.size().
  VecEnv(std::vector<std::unique_ptr<Env>> envs, uint32_t num_threads);

  uint32_t size() const { return static_cast<uint32_t>(envs_.size()); }
  uint32_t num_threads() const { return pool_.num_threads(); }
  const EnvSpec& spec() const { return envs_[0]->spec(); }

  // Starts episode 0 of every env; obs: size() * obs_dim floats.
  void reset(uint64_t seed, float* obs);
  // act: size() * act_dim; writes obs, reward, flags (size() each for the
  // last two), and final_obs rows of ended envs (final_obs may be NULL).
  // Every action is validated before any env steps. On an env error the
  // first failing env's error (lowest index) is thrown and the vector env
  // must be reset.
  void step(const float* act, float* obs, float* reward, uint32_t* end_flags, float* final_obs);

  // The env objects, e.g. for state access by a learner.
  Env& env(uint32_t i) { return *envs_[i]; }

 private:
  // Runs fn(i) for every env on the pool; rethrows the lowest-index error.
  void for_each_env(const std::function<void(uint32_t)>& fn);

  std::vector<std::unique_ptr<Env>> envs_;
  ParallelFor pool_;
  std::vector<uint64_t> episodes_;  // episodes started per env
  std::vector<std::exception_ptr> errors_;
  uint64_t seed_ = 0;
  bool ready_ = false;
};

}  // namespace lfd

#endif  // LFD_SDK_ENV_VEC_ENV_H_
