#include "core/normalizer.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace lfd {

RunningNormalizer::RunningNormalizer(uint32_t dim, double clip, double eps)
    : clip_(clip), eps_(eps), mean_(dim, 0.0), m2_(dim, 0.0) {
  refresh();
}

void RunningNormalizer::update(const float* rows, uint64_t n) {
  if (n == 0) return;
  const uint32_t d = dim();
  // Batch statistics, then Chan's parallel combination.
  std::vector<double> bmean(d, 0.0), bm2(d, 0.0);
  for (uint64_t r = 0; r < n; ++r)
    for (uint32_t i = 0; i < d; ++i) bmean[i] += rows[r * d + i];
  for (uint32_t i = 0; i < d; ++i) bmean[i] /= static_cast<double>(n);
  for (uint64_t r = 0; r < n; ++r)
    for (uint32_t i = 0; i < d; ++i) {
      const double dx = rows[r * d + i] - bmean[i];
      bm2[i] += dx * dx;
    }
  const double nb = static_cast<double>(n);
  for (uint32_t i = 0; i < d; ++i) combine(i, nb, bmean[i] - mean_[i], bm2[i]);
  count_ += nb;
  refresh();
}

void RunningNormalizer::combine(uint32_t i, double nb, double delta, double bm2) {
  const double na = count_, nt = na + nb;
  mean_[i] += delta * nb / nt;
  m2_[i] += bm2 + delta * delta * na * nb / nt;
}

void RunningNormalizer::append_sums(const float* rows, uint64_t n,
                                    std::vector<double>* out) const {
  const uint32_t d = dim();
  const size_t at = out->size();
  out->resize(at + 1 + 2 * static_cast<size_t>(d), 0.0);
  double* s = out->data() + at;
  s[0] = static_cast<double>(n);
  for (uint64_t r = 0; r < n; ++r)
    for (uint32_t i = 0; i < d; ++i) {
      const double dx = rows[r * d + i] - mean_[i];
      s[1 + i] += dx;
      s[1 + d + i] += dx * dx;
    }
}

void RunningNormalizer::add_sums(const double* s) {
  const double nb = s[0];
  if (!(nb > 0.0)) return;
  const uint32_t d = dim();
  for (uint32_t i = 0; i < d; ++i) {
    const double delta = s[1 + i] / nb;  // batch mean - mean
    combine(i, nb, delta, std::max(0.0, s[1 + d + i] - s[1 + i] * delta));
  }
  count_ += nb;
  refresh();
}

std::vector<double> RunningNormalizer::variance() const {
  std::vector<double> v(mean_.size());
  for (uint32_t i = 0; i < dim(); ++i) v[i] = variance(i);
  return v;
}

double RunningNormalizer::variance(uint32_t i) const {
  return count_ > 1.0 ? m2_[i] / count_ : 1.0;
}

std::vector<double> RunningNormalizer::state() const {
  std::vector<double> s = {count_, clip_, eps_};
  s.insert(s.end(), mean_.begin(), mean_.end());
  s.insert(s.end(), m2_.begin(), m2_.end());
  return s;
}

void RunningNormalizer::set_state(const std::vector<double>& s) {
  if (s.size() < 3 || (s.size() - 3) % 2 != 0)
    fail(LFD_E_FORMAT, "normalizer state has %zu values; expected 3 + 2 * dim", s.size());
  for (double v : s)
    if (!std::isfinite(v)) fail(LFD_E_FORMAT, "normalizer state holds a non-finite value");
  const size_t d = (s.size() - 3) / 2;
  if (s[0] < 0.0 || !(s[1] > 0.0) || !(s[2] > 0.0))
    fail(LFD_E_FORMAT,
         "normalizer state has count %g, clip %g, eps %g; expected count >= 0 and clip, eps > 0",
         s[0], s[1], s[2]);
  for (size_t i = 0; i < d; ++i)
    if (s[3 + d + i] < 0.0) fail(LFD_E_FORMAT, "normalizer state has a negative m2");
  count_ = s[0];
  clip_ = s[1];
  eps_ = s[2];
  mean_.assign(s.begin() + 3, s.begin() + 3 + static_cast<std::ptrdiff_t>(d));
  m2_.assign(s.begin() + 3 + static_cast<std::ptrdiff_t>(d), s.end());
  refresh();
}

void RunningNormalizer::refresh() {
  const auto var = variance();
  shift_.resize(mean_.size());
  scale_.resize(mean_.size());
  for (size_t i = 0; i < mean_.size(); ++i) {
    shift_[i] = static_cast<float>(mean_[i]);
    scale_[i] = static_cast<float>(1.0 / std::sqrt(var[i] + eps_));
  }
}

void RunningNormalizer::apply(const float* in, float* out) const {
  const float c = static_cast<float>(clip_);
  for (size_t i = 0; i < shift_.size(); ++i) {
    float v = (in[i] - shift_[i]) * scale_[i];
    out[i] = v < -c ? -c : (v > c ? c : v);
  }
}

void RunningNormalizer::set(const std::vector<double>& mean, const std::vector<double>& var,
                            double count, double clip, double eps) {
  mean_ = mean;
  count_ = count;
  clip_ = clip;
  eps_ = eps;
  m2_.assign(mean.size(), 0.0);
  // Store var so that variance() returns it exactly for count > 1.
  const double c = count > 1.0 ? count : 2.0;
  if (count <= 1.0) count_ = 2.0;
  for (size_t i = 0; i < mean.size(); ++i) m2_[i] = var[i] * c;
  refresh();
}

}  // namespace lfd
