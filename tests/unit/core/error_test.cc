#include "core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace lfd {
namespace {

TEST(ErrorTest, FailThrowsTheCodeAndTheFormattedMessage) {
  try {
    fail(LFD_E_DIMENSION, "obs has %d values, env '%s' expects %d", 10, "x", 11);
    FAIL() << "fail returned";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_DIMENSION);
    EXPECT_STREQ(e.what(), "obs has 10 values, env 'x' expects 11");
  }
}

TEST(ErrorTest, LongMessagesAreNotTruncated) {
  const std::string big(1000, 'x');
  EXPECT_EQ(strformat("%s!", big.c_str()), big + "!");
}

TEST(ErrorTest, RequireFiniteNamesTheFirstBadIndex) {
  const float v[] = {1, 2, NAN, INFINITY};
  EXPECT_TRUE(all_finite(v, 2));
  EXPECT_FALSE(all_finite(v, 3));
  try {
    require_finite(v, 4, "obs");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_NUMERIC);
    EXPECT_NE(std::string(e.what()).find("obs[2] is NaN"), std::string::npos);
  }
}

}  // namespace
}  // namespace lfd
