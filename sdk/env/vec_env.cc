#include "env/vec_env.h"

#include <algorithm>
#include <chrono>

#include "core/error.h"
#include "core/rng.h"

namespace lfd {

uint64_t episode_seed(uint64_t seed, uint32_t index, uint64_t episode) {
  // splitmix64 (core/rng.h) as a mixing function over the three values.
  auto mix = [](uint64_t z) { return splitmix64(z); };
  return mix(mix(mix(seed) ^ (uint64_t{index} + 1)) ^ episode);
}

// ---- ParallelFor

ParallelFor::ParallelFor(uint32_t num_threads) : num_threads_(std::max(1u, num_threads)) {
  for (uint32_t t = 1; t < num_threads_; ++t) threads_.emplace_back([this] { worker(); });
}

ParallelFor::~ParallelFor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

namespace {
// How long an idle worker spins before it sleeps.
constexpr std::chrono::microseconds kSpin{300};

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

void ParallelFor::run(uint32_t n, const std::function<void(uint32_t, uint32_t)>& fn) {
  if (num_threads_ == 1 || n <= 1) {  // no hand-off
    fn(0, n);
    return;
  }
  if (block_calls_ == 0) {
    // A new block: time each mode once, then use the faster, probing the
    // other after probe_interval_ blocks.
    const int best = seconds_per_call_[1] < seconds_per_call_[0] ? 1 : 0;
    probing_ = false;
    if (recent_count_[1] == 0) {
      block_mode_ = 1;
    } else if (recent_count_[0] == 0) {
      block_mode_ = 0;
    } else if (blocks_since_probe_ >= probe_interval_) {
      block_mode_ = 1 - best;
      probing_ = true;
    } else {
      block_mode_ = best;
    }
    block_start_ = std::chrono::steady_clock::now();
  }
  if (block_mode_ == 1) {
    run_pooled(n, fn);
    ++pooled_calls_;
  } else {
    fn(0, n);
    ++serial_calls_;
  }
  ++block_calls_;
  const int m = block_mode_;
  const int other = 1 - m;
  double elapsed = -1;
  if (probing_) {
    // A probe of the slower mode stops as soon as it has cost four blocks of
    // the faster one: on a busy machine a single pooled call can wait a whole
    // time slice for a descheduled worker.
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - block_start_).count();
    if (block_calls_ < kBlockCalls && elapsed < 4.0 * kBlockCalls * seconds_per_call_[other])
      return;
  } else if (block_calls_ < kBlockCalls) {
    return;
  }
  if (elapsed < 0)
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - block_start_).count();
  const double per_call = elapsed / block_calls_;
  block_calls_ = 0;
  const int best_before = seconds_per_call_[1] < seconds_per_call_[0] ? 1 : 0;
  if (probing_) recent_count_[m] = recent_next_[m] = 0;
  recent_[m][recent_next_[m]] = per_call;
  recent_next_[m] = (recent_next_[m] + 1) % kRecent;
  recent_count_[m] = std::min(recent_count_[m] + 1, kRecent);
  seconds_per_call_[m] = *std::min_element(recent_[m], recent_[m] + recent_count_[m]);
  if (probing_) {
    const int best_after = seconds_per_call_[1] < seconds_per_call_[0] ? 1 : 0;
    if (best_after != best_before) {
      probe_interval_ = 8;
    } else {
      // The choice holds: probe again after twice as many blocks, and at
      // least after enough that probes cost under 2% of the time.
      const double block_time = kBlockCalls * seconds_per_call_[best_after];
      const double needed = block_time > 0 ? elapsed / (0.02 * block_time) : 0;
      probe_interval_ = static_cast<uint32_t>(std::min<double>(
          kMaxProbeInterval, std::max<double>(2.0 * probe_interval_, needed)));
    }
    blocks_since_probe_ = 0;
  } else if (recent_count_[0] > 0 && recent_count_[1] > 0) {
    ++blocks_since_probe_;
  }
}

void ParallelFor::run_pooled(uint32_t n, const std::function<void(uint32_t, uint32_t)>& fn) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    n_ = n;
    next_.store(0, std::memory_order_relaxed);
    pending_.store(num_threads_ - 1, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  take_items(fn);
  // The workers' last items take about as long as ours: spin briefly, then sleep.
  const auto spin_end = std::chrono::steady_clock::now() + kSpin;
  for (uint32_t spins = 1; pending_.load(std::memory_order_acquire) != 0; ++spins) {
    cpu_relax();
    if ((spins & 255) == 0 && std::chrono::steady_clock::now() > spin_end) {
      // A loaded machine may have descheduled a worker: sleep instead.
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [&] { return pending_.load(std::memory_order_acquire) == 0; });
      break;
    }
  }
}

void ParallelFor::take_items(const std::function<void(uint32_t, uint32_t)>& fn) {
  // Items are claimed one at a time, so a thread that drew cheap ones takes
  // more: envs whose steps cost more (contacts, resets) do not hold the others.
  for (;;) {
    const uint32_t i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= n_) return;
    fn(i, i + 1);
  }
}

void ParallelFor::worker() {
  uint64_t seen = 0;
  for (;;) {
    // Steps come back to back: spin up to kSpin for the next job (a futex
    // wake-up costs several microseconds), then sleep.
    const auto spin_end = std::chrono::steady_clock::now() + kSpin;
    for (uint32_t spins = 1; generation_.load(std::memory_order_acquire) == seen; ++spins) {
      cpu_relax();
      if ((spins & 255) == 0 && std::chrono::steady_clock::now() > spin_end) break;
    }
    const std::function<void(uint32_t, uint32_t)>* job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_.load() != seen; });
      if (stop_) return;
      seen = generation_.load();
      job = job_;
    }
    take_items(*job);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> lock(mutex_);  // pairs with the caller's wait
      done_.notify_one();
    }
  }
}

// ---- VecEnv

VecEnv::VecEnv(std::vector<std::unique_ptr<Env>> envs, uint32_t num_threads)
    : envs_(std::move(envs)),
      pool_(std::min<uint32_t>(std::max(1u, num_threads),
                               std::max<uint32_t>(1, static_cast<uint32_t>(envs_.size())))) {
  if (envs_.empty()) fail(LFD_E_INVALID_ARGUMENT, "a vector env needs at least one env");
  const EnvSpec& s = envs_[0]->spec();
  for (const auto& e : envs_)
    if (e->spec().obs_dim != s.obs_dim || e->spec().act_space.dim != s.act_space.dim ||
        e->spec().act_space.kind != s.act_space.kind)
      fail(LFD_E_INVALID_ARGUMENT, "the envs of a vector env must share one spec ('%s' vs '%s')",
           s.name.c_str(), e->spec().name.c_str());
  episodes_.assign(envs_.size(), 0);
  errors_.resize(envs_.size());
}

void VecEnv::for_each_env(const std::function<void(uint32_t)>& fn) {
  std::fill(errors_.begin(), errors_.end(), nullptr);
  pool_.run(size(), [&](uint32_t b, uint32_t e) {
    for (uint32_t i = b; i < e; ++i) {
      try {
        fn(i);
      } catch (...) {
        errors_[i] = std::current_exception();
      }
    }
  });
  for (const auto& err : errors_)
    if (err) {
      ready_ = false;
      std::rethrow_exception(err);
    }
}

void VecEnv::reset(uint64_t seed, float* obs) {
  if (obs == nullptr) fail(LFD_E_INVALID_ARGUMENT, "obs is NULL");
  ready_ = false;
  seed_ = seed;
  const uint32_t od = spec().obs_dim;
  std::fill(episodes_.begin(), episodes_.end(), 0);
  for_each_env([&](uint32_t i) {
    envs_[i]->reset(episode_seed(seed_, i, 0), obs + size_t{i} * od);
    episodes_[i] = 1;
  });
  ready_ = true;
}

void VecEnv::step(const float* act, float* obs, float* reward, uint32_t* end_flags,
                  float* final_obs) {
  if (act == nullptr || obs == nullptr || reward == nullptr || end_flags == nullptr)
    fail(LFD_E_INVALID_ARGUMENT, "act, obs, reward and end_flags must not be NULL");
  if (!ready_) fail(LFD_E_STATE, "vector env of '%s' must be reset before step", spec().name.c_str());
  const uint32_t od = spec().obs_dim;
  const uint32_t ad = spec().act_space.dim;
  for (uint32_t i = 0; i < size(); ++i) {
    try {
      spec().act_space.validate_action(act + size_t{i} * ad, "act");
    } catch (const Error& e) {
      fail(e.code(), "env %u of the vector env: %s", i, e.what());
    }
  }
  for_each_env([&](uint32_t i) {
    Env& env = *envs_[i];
    float* o = obs + size_t{i} * od;
    const StepResult r = env.step(act + size_t{i} * ad, o);
    reward[i] = r.reward;
    end_flags[i] = r.end_flags;
    if (r.end_flags & (LFD_END_TERMINATED | LFD_END_TRUNCATED)) {
      if (final_obs != nullptr) std::copy(o, o + od, final_obs + size_t{i} * od);
      env.reset(episode_seed(seed_, i, episodes_[i]), o);
      ++episodes_[i];
    }
  });
}

}  // namespace lfd
