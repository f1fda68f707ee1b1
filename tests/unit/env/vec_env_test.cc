#include "env/vec_env.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <thread>
#include <vector>

#include "core/error.h"
#include "env/env.h"

namespace lfd {
namespace {

TEST(ParallelForTest, RunsEveryItemExactlyOnceForAnyThreadCount) {
  for (uint32_t threads : {1u, 2u, 3u, 8u}) {
    ParallelFor pool(threads);
    EXPECT_EQ(pool.num_threads(), threads);
    for (uint32_t n : {0u, 1u, 2u, 7u, 64u}) {
      std::vector<std::atomic<int>> hits(n);
      for (int round = 0; round < 3; ++round) {
        pool.run(n, [&](uint32_t b, uint32_t e) {
          for (uint32_t i = b; i < e; ++i) hits[i].fetch_add(1);
        });
      }
      for (uint32_t i = 0; i < n; ++i)
        EXPECT_EQ(hits[i].load(), 3) << "threads " << threads << " n " << n << " item " << i;
    }
  }
}

TEST(ParallelForTest, WorkersReallyRunItems) {
  // With two threads and items that wait for each other, both threads must
  // take part (a pool that ran everything on the caller would dead-lock
  // here, so the wait is bounded and the flag checked).
  ParallelFor pool(2);
  std::atomic<int> started{0};
  std::atomic<bool> both{false};
  pool.run(2, [&](uint32_t, uint32_t) {
    started.fetch_add(1);
    for (int spin = 0; spin < 200000000 && started.load() < 2; ++spin) {
    }
    if (started.load() == 2) both = true;
  });
  EXPECT_TRUE(both.load());
}

// Issue 18, finding 12: the pool is never much slower than the caller alone.
// Items run by a worker here cost 2 ms and items run by the caller nothing,
// so hand-offs only lose: the pool must settle on the caller alone.
TEST(ParallelForTest, RunsOnTheCallerAloneWhenHandOffsLose) {
  ParallelFor pool(2);
  const std::thread::id caller = std::this_thread::get_id();
  const uint32_t calls = ParallelFor::kBlockCalls * 40;
  for (uint32_t c = 0; c < calls; ++c)
    pool.run(4, [&](uint32_t b, uint32_t e) {
      if (std::this_thread::get_id() != caller)
        std::this_thread::sleep_for(std::chrono::milliseconds(2 * (e - b)));
    });
  EXPECT_EQ(pool.serial_calls() + pool.pooled_calls(), calls);
  EXPECT_GT(pool.serial_calls(), calls * 9 / 10) << pool.pooled_calls() << " pooled";
}

// And when items the caller runs wait 2 ms and a worker's cost nothing, the
// pool halves a call of two items (a late worker only makes it as slow as
// the caller alone, so a busy machine cannot reverse the order): the pool
// must keep its workers, the probes of the caller alone aside.
TEST(ParallelForTest, KeepsThePoolWhenItIsFaster) {
  ParallelFor pool(2);
  const std::thread::id caller = std::this_thread::get_id();
  const uint32_t calls = ParallelFor::kBlockCalls * 20;
  for (uint32_t c = 0; c < calls; ++c)
    pool.run(2, [&](uint32_t b, uint32_t e) {
      if (std::this_thread::get_id() == caller)
        std::this_thread::sleep_for(std::chrono::milliseconds(2 * (e - b)));
    });
  EXPECT_GT(pool.pooled_calls(), calls * 7 / 10) << pool.serial_calls() << " on the caller";
}

TEST(EpisodeSeedTest, DistinctPerEnvAndEpisode) {
  std::set<uint64_t> seen;
  for (uint32_t i = 0; i < 16; ++i)
    for (uint64_t k = 0; k < 16; ++k) seen.insert(episode_seed(7, i, k));
  EXPECT_EQ(seen.size(), 256u);
  EXPECT_EQ(episode_seed(7, 3, 4), episode_seed(7, 3, 4));
  EXPECT_NE(episode_seed(7, 3, 4), episode_seed(8, 3, 4));
}

std::vector<std::unique_ptr<Env>> point_reach(uint32_t n) {
  std::vector<std::unique_ptr<Env>> envs;
  for (uint32_t i = 0; i < n; ++i) envs.push_back(make_env("builtin:point_reach", {}));
  return envs;
}

TEST(VecEnvTest, EnvsOfDifferentSpecsAreRefused) {
  std::vector<std::unique_ptr<Env>> envs = point_reach(1);
  envs.push_back(make_env("builtin:pendulum", {}));
  EXPECT_THROW({ VecEnv v(std::move(envs), 1); }, Error);
  EXPECT_THROW({ VecEnv v({}, 1); }, Error);
}

TEST(VecEnvTest, EnvIsResetWithItsEpisodeSeed) {
  VecEnv v(point_reach(3), 2);
  std::vector<float> obs(3 * 6), single(6);
  v.reset(11, obs.data());
  auto lone = make_env("builtin:point_reach", {});
  for (uint32_t i = 0; i < 3; ++i) {
    lone->reset(episode_seed(11, i, 0), single.data());
    EXPECT_EQ(std::vector<float>(obs.begin() + 6 * i, obs.begin() + 6 * (i + 1)), single);
  }
}

}  // namespace
}  // namespace lfd
