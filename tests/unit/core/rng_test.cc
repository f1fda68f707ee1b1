#include "core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lfd {
namespace {

TEST(RngTest, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    EXPECT_NE(x, c.next_u64());
  }
}

TEST(RngTest, KnownFirstValuesPinTheAlgorithm) {
  // Changing the generator changes every recorded dataset and trained policy:
  // these values must stay.
  Rng r(0);
  EXPECT_EQ(r.next_u64(), 11091344671253066420ull);
  EXPECT_EQ(r.next_u64(), 13793997310169335082ull);
  Rng q(12345);
  EXPECT_EQ(q.normal(), 0.52651577353249635);
}

TEST(RngTest, UniformAndNormalHaveTheRightMoments) {
  Rng r(7);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12.0, 0.003);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
}

TEST(RngTest, UniformIntCoversTheRangeEvenly) {
  Rng r(3);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const uint64_t k = r.uniform_int(7);
    ASSERT_LT(k, 7u);
    counts[k]++;
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(RngTest, StateRoundTripResumesExactlyIncludingTheSpareNormal) {
  Rng r(11);
  r.normal();  // leaves a spare
  const auto s = r.state();
  std::vector<double> expected;
  for (int i = 0; i < 5; ++i) expected.push_back(r.normal());
  Rng q(999);
  q.set_state(s);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(q.normal(), expected[i]);
}

TEST(RngTest, SplitGivesAnIndependentStream) {
  Rng r(5);
  Rng child = r.split();
  EXPECT_NE(child.next_u64(), r.next_u64());
}

}  // namespace
}  // namespace lfd
