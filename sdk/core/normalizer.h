// Running mean/variance of observations (Welford/Chan, in double), applied
// as clip((x - mean) / sqrt(var + eps), -clip, clip). Stored in snapshots.
#ifndef LFD_SDK_CORE_NORMALIZER_H_
#define LFD_SDK_CORE_NORMALIZER_H_

#include <cstdint>
#include <vector>

namespace lfd {

class RunningNormalizer {
 public:
  RunningNormalizer() = default;
  explicit RunningNormalizer(uint32_t dim, double clip = 10.0, double eps = 1e-8);

  uint32_t dim() const { return static_cast<uint32_t>(mean_.size()); }
  double count() const { return count_; }
  // Adds n samples stored row after row (n * dim floats).
  void update(const float* rows, uint64_t n);
  // Data-parallel updates (core/collective.h): appends to *out the sums of
  // n rows about the current mean m, [n, sum(x - m)..., sum((x - m)^2)...]
  // (1 + 2 dim values). Summed over the ranks (whose normalizers are equal)
  // and given to add_sums, they add the union of every rank's rows: the
  // batch mean m + S1/N and M2 = S2 - S1^2/N, combined as update() does.
  void append_sums(const float* rows, uint64_t n, std::vector<double>* out) const;
  void add_sums(const double* sums);
  // out = normalized(in), dim floats. In-place allowed.
  void apply(const float* in, float* out) const;
  // Freezes the float copies used by apply() (called by update()).
  void refresh();

  const std::vector<double>& mean() const { return mean_; }
  std::vector<double> variance() const;
  // Variance of component i (1 until more than one sample was seen).
  double variance(uint32_t i) const;
  double clip() const { return clip_; }
  double eps() const { return eps_; }
  // Exact state for checkpoints: [count, clip, eps, mean..., m2...]
  // (3 + 2 * dim doubles); set_state(state()) restores bit for bit, so a
  // resumed run normalizes exactly as an uninterrupted one.
  std::vector<double> state() const;
  // Throws LFD_E_FORMAT for a wrong size or invalid values.
  void set_state(const std::vector<double>& s);
  // Restores from stored mean and variance (snapshots; not bit-exact for
  // further updates, which need the exact m2 of state()).
  void set(const std::vector<double>& mean, const std::vector<double>& var,
           double count, double clip, double eps);
  // The exact float shift and scale apply() uses.
  const std::vector<float>& shift() const { return shift_; }
  const std::vector<float>& scale() const { return scale_; }

 private:
  // Chan's parallel combination for component i of a batch of nb samples
  // whose mean is mean_[i] + delta and whose squared deviations from it sum
  // to bm2 (count_ still the count before the batch).
  void combine(uint32_t i, double nb, double delta, double bm2);

  double count_ = 0.0;
  double clip_ = 10.0, eps_ = 1e-8;
  std::vector<double> mean_, m2_;
  std::vector<float> shift_, scale_;
};

}  // namespace lfd

#endif  // LFD_SDK_CORE_NORMALIZER_H_
