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

namespace lfd {
namespace {

TEST(TextTest, IndefiniteArticleFollowsTheFirstLetter) {
  EXPECT_STREQ(indefinite_article("env"), "an");
  EXPECT_STREQ(indefinite_article("unknown"), "an");
  EXPECT_STREQ(indefinite_article("Object"), "an");
  EXPECT_STREQ(indefinite_article("dataset"), "a");
  EXPECT_STREQ(indefinite_article("vector env"), "a");
  EXPECT_STREQ(indefinite_article(""), "a");
  EXPECT_STREQ(indefinite_article(nullptr), "a");
}

}  // namespace
}  // namespace lfd
