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
  // out = normalized(in), dim floats. In-place allowed.
  void apply(const float* in, float* out) const;
  // Freezes the float copies used by apply() (called by update()).
  void refresh();

  const std::vector<double>& mean() const { return mean_; }
  std::vector<double> variance() const;
  double clip() const { return clip_; }
  double eps() const { return eps_; }
  // Restores from stored statistics (snapshot/checkpoint).
  void set(const std::vector<double>& mean, const std::vector<double>& var,
           double count, double clip, double eps);
  // The exact float shift and scale apply() uses.
  const std::vector<float>& shift() const { return shift_; }
  const std::vector<float>& scale() const { return scale_; }

 private:
  double count_ = 0.0;
  double clip_ = 10.0, eps_ = 1e-8;
  std::vector<double> mean_, m2_;
  std::vector<float> shift_, scale_;
};

}  // namespace lfd

#endif  // LFD_SDK_CORE_NORMALIZER_H_
