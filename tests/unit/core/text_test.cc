#include "core/text.h"

#include <gtest/gtest.h>

namespace lfd {
namespace {

using V = std::vector<std::string>;

TEST(TextTest, SplitKeepsEveryPart) {
  EXPECT_EQ(split("a,,b", ','), (V{"a", "", "b"}));
  EXPECT_EQ(split("", ','), (V{""}));
  EXPECT_EQ(split("a,", ','), (V{"a", ""}));
  EXPECT_EQ(split("x:y", ':'), (V{"x", "y"}));
}

TEST(TextTest, SplitNonemptyDropsEmptyParts) {
  EXPECT_EQ(split_nonempty("a,,b,", ','), (V{"a", "b"}));
  EXPECT_EQ(split_nonempty("", ','), V{});
  EXPECT_EQ(split_nonempty("/a b:/c", ':'), (V{"/a b", "/c"}));  // spaces kept
}

TEST(TextTest, TrimStripsSpacesAndTabsAtTheEnds) {
  EXPECT_EQ(trim("  a b\t"), "a b");
  EXPECT_EQ(trim(" \t "), "");
  EXPECT_EQ(trim("x"), "x");
}

}  // namespace
}  // namespace lfd
