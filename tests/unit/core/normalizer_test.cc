#include "core/normalizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lfd {
namespace {

TEST(RunningNormalizerTest, BatchedUpdatesMatchDirectMeanAndVariance) {
  std::vector<float> rows;
  for (int i = 0; i < 100; ++i) {
    rows.push_back(static_cast<float>(i));
    rows.push_back(static_cast<float>(3 * i % 7) - 2.0f);
  }
  RunningNormalizer n(2);
  n.update(rows.data(), 30);
  n.update(rows.data() + 60, 70);
  double m0 = 0, m1 = 0;
  for (int i = 0; i < 100; ++i) {
    m0 += rows[2 * i];
    m1 += rows[2 * i + 1];
  }
  m0 /= 100;
  m1 /= 100;
  double v0 = 0, v1 = 0;
  for (int i = 0; i < 100; ++i) {
    v0 += (rows[2 * i] - m0) * (rows[2 * i] - m0);
    v1 += (rows[2 * i + 1] - m1) * (rows[2 * i + 1] - m1);
  }
  EXPECT_NEAR(n.mean()[0], m0, 1e-9);
  EXPECT_NEAR(n.mean()[1], m1, 1e-9);
  EXPECT_NEAR(n.variance()[0], v0 / 100, 1e-7);
  EXPECT_NEAR(n.variance()[1], v1 / 100, 1e-7);
  EXPECT_EQ(n.count(), 100.0);
}

TEST(RunningNormalizerTest, ApplyStandardizesAndClips) {
  RunningNormalizer n(1, /*clip=*/2.0);
  const float rows[] = {-1.0f, 1.0f};
  n.update(rows, 2);  // mean 0, variance 1
  float out;
  const float x = 0.5f;
  n.apply(&x, &out);
  EXPECT_NEAR(out, 0.5f, 1e-6);
  const float far = 100.0f;
  n.apply(&far, &out);
  EXPECT_EQ(out, 2.0f);
}

TEST(RunningNormalizerTest, SetRestoresTheSameTransform) {
  RunningNormalizer a(2);
  const float rows[] = {1, 2, 3, 5, 4, 11};
  a.update(rows, 3);
  RunningNormalizer b;
  b.set(a.mean(), a.variance(), a.count(), a.clip(), a.eps());
  EXPECT_EQ(a.shift(), b.shift());
  EXPECT_EQ(a.scale(), b.scale());
}

}  // namespace
}  // namespace lfd
