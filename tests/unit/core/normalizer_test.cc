#include "core/normalizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/rng.h"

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

// Replicas: the sums of two ranks' rows about the shared mean, added,
// give the statistics of one update with every row.
TEST(RunningNormalizerTest, SummedShardsMatchOneUpdateOfTheirUnion) {
  Rng rng(7);
  std::vector<float> a(3 * 40), b(3 * 25), seed(3 * 10);
  for (float& v : a) v = static_cast<float>(5.0 + 2.0 * rng.normal());
  for (float& v : b) v = static_cast<float>(-1.0 + 0.5 * rng.normal());
  for (float& v : seed) v = static_cast<float>(rng.normal());
  RunningNormalizer one(3), merged(3);
  one.update(seed.data(), 10);
  merged.update(seed.data(), 10);
  std::vector<float> all = a;
  all.insert(all.end(), b.begin(), b.end());
  one.update(all.data(), 65);
  std::vector<double> sa, sb;
  merged.append_sums(a.data(), 40, &sa);
  merged.append_sums(b.data(), 25, &sb);
  ASSERT_EQ(sa.size(), 7u);
  for (size_t i = 0; i < sa.size(); ++i) sa[i] += sb[i];
  merged.add_sums(sa.data());
  EXPECT_EQ(merged.count(), 75.0);
  for (uint32_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(merged.mean()[i], one.mean()[i], 1e-12);
    EXPECT_NEAR(merged.variance(i), one.variance(i), 1e-10 * one.variance(i));
  }
  // No rows anywhere: nothing changes.
  std::vector<double> none;
  merged.append_sums(nullptr, 0, &none);
  const auto before = merged.state();
  merged.add_sums(none.data());
  EXPECT_EQ(merged.state(), before);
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

namespace lfd {
namespace {

std::vector<float> state_test_rows(uint64_t seed, size_t n, uint32_t d) {
  Rng rng(seed);
  std::vector<float> v(n * d);
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = static_cast<float>(3.0 * rng.normal() + (i % d == 0 ? 5.0 : -1.0));
  return v;
}

TEST(RunningNormalizerTest, ExactStateRoundTripContinuesBitForBit) {
  const uint32_t d = 3;
  const auto rows = state_test_rows(2, 400, d);
  RunningNormalizer a(d, 5.0);
  a.update(rows.data(), 123);
  RunningNormalizer b;
  b.set_state(a.state());
  a.update(rows.data() + 123 * d, 277);
  b.update(rows.data() + 123 * d, 277);
  EXPECT_EQ(a.state(), b.state());
  EXPECT_EQ(a.shift(), b.shift());
  EXPECT_EQ(a.scale(), b.scale());
  EXPECT_EQ(b.clip(), 5.0);
  EXPECT_EQ(a.variance(1), a.variance()[1]);
}

TEST(RunningNormalizerTest, RejectsBadState) {
  RunningNormalizer s;
  EXPECT_THROW(s.set_state({1.0, 10.0}), Error);
  EXPECT_THROW(s.set_state({1.0, 10.0, 1e-8, 0.0}), Error);        // odd size
  EXPECT_THROW(s.set_state({1.0, 10.0, 1e-8, 0.0, -1.0}), Error);  // negative m2
  EXPECT_THROW(s.set_state({1.0, 10.0, 1e-8, NAN, 1.0}), Error);
  try {
    s.set_state({-1.0, 10.0, 1e-8});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_FORMAT);
  }
}

}  // namespace
}  // namespace lfd
