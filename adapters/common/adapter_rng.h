// Deterministic random numbers for adapter tasks (reset noise, goals): the
// same seed gives the same episode on every platform, so the generator and
// the normal transform are spelled out here rather than taken from
// <random>'s distributions, whose output the standard leaves open.
#ifndef LFD_ADAPTERS_COMMON_ADAPTER_RNG_H_
#define LFD_ADAPTERS_COMMON_ADAPTER_RNG_H_

#include <cmath>
#include <cstdint>

namespace lfd_adapter {

class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed ^ 0x6a09e667f3bcc909ull) {}

  // splitmix64.
  uint64_t next() {
    uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller; one value per call, no cached spare, so
  // the stream position depends only on the number of calls).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint64_t s_;
};

}  // namespace lfd_adapter

#endif  // LFD_ADAPTERS_COMMON_ADAPTER_RNG_H_
