// Deterministic random numbers (xoshiro256**, seeded by splitmix64), the same
// on every platform and standard library, so training is bit-reproducible.
#ifndef LFD_SDK_CORE_RNG_H_
#define LFD_SDK_CORE_RNG_H_

#include <array>
#include <cstdint>
#include <vector>

namespace lfd {

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { seed_with(seed); }
  void seed_with(uint64_t seed);

  uint64_t next_u64();
  // Uniform in [0, 1).
  double uniform();
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (unbiased).
  uint64_t uniform_int(uint64_t n);
  // Fisher-Yates shuffle of v in place, from the end: v[i - 1] swapped with
  // v[uniform_int(i)] for i = size .. 2 (every minibatch order uses it).
  void shuffle(std::vector<uint32_t>& v);
  // Standard normal (Box-Muller; the spare value is part of the state).
  double normal();
  // A new independent stream derived from this one (advances this one).
  Rng split();

  // Complete state, for checkpoints: 4 words + spare flag + spare value bits.
  std::array<uint64_t, 6> state() const;
  void set_state(const std::array<uint64_t, 6>& s);

 private:
  std::array<uint64_t, 4> s_{};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// splitmix64 step, also useful to mix seeds.
uint64_t splitmix64(uint64_t& x);

}  // namespace lfd

#endif  // LFD_SDK_CORE_RNG_H_
