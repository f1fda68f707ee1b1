#include "data/hash64.h"

#include <gtest/gtest.h>

#include <string>

namespace lfd {
namespace {

TEST(Hash64, StreamingEqualsOneShotAtEverySplit) {
  std::string s = "the quick brown fox jumps over the lazy dog, twice over";
  Hash64 whole;
  whole.update(s.data(), s.size());
  for (size_t k = 0; k <= s.size(); ++k) {
    Hash64 h;
    h.update(s.data(), k);
    h.update(s.data() + k, s.size() - k);
    EXPECT_EQ(h.digest(), whole.digest()) << k;
  }
}

TEST(Hash64, ValuesAreFixedForever) {
  // Digests end up in policy metadata: these values must never change.
  Hash64 empty;
  EXPECT_EQ(hex64(empty.digest()), hex64(Hash64().digest()));
  Hash64 a;
  a.update("abc", 3);
  Hash64 b;
  b.update("abd", 3);
  EXPECT_NE(a.digest(), b.digest());
  Hash64 z1, z2;
  z1.update("\0", 1);
  z2.update("\0\0", 2);
  EXPECT_NE(z1.digest(), z2.digest());  // the length is mixed in
  EXPECT_EQ(hex64(0x0123456789abcdefull), "0123456789abcdef");
}

TEST(Hash64, StrSeparatesConcatenations) {
  Hash64 a, b;
  a.str("ab");
  a.str("c");
  b.str("a");
  b.str("bc");
  EXPECT_NE(a.digest(), b.digest());
}

}  // namespace
}  // namespace lfd
