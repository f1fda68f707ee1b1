#include "data/checks.h"

#include <gtest/gtest.h>

#include <cmath>

#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;

TEST(Checks, CleanText) {
  EXPECT_TRUE(is_clean_text(""));
  EXPECT_TRUE(is_clean_text("gripper_pos"));
  EXPECT_TRUE(is_clean_text("\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"));
  EXPECT_FALSE(is_clean_text(std::string("a\0b", 3)));
  EXPECT_FALSE(is_clean_text("\xff"));
  EXPECT_FALSE(is_clean_text("\xc3"));              // truncated sequence
  EXPECT_FALSE(is_clean_text("\xc0\xaf"));          // overlong
  EXPECT_FALSE(is_clean_text("\xed\xa0\x80"));      // surrogate
  EXPECT_FALSE(is_clean_text("\xf4\x90\x80\x80"));  // above U+10FFFF
}

TEST(Checks, TextLimits) {
  expect_error(LFD_E_FORMAT, "name has 0 bytes",
               [] { check_text("", "name", 1, 5, LFD_E_FORMAT); });
  expect_error(LFD_E_CONFIG, "has 6 bytes", [] { check_text("abcdef", "x", 0, 5, LFD_E_CONFIG); });
  check_text("abc", "x", 1, 5, LFD_E_FORMAT);
}

TEST(Checks, ActionSpaces) {
  check_action_space(ActionSpace::box(2), "t", LFD_E_FORMAT);
  check_action_space(ActionSpace::box(2, {-1, -INFINITY}, {1, INFINITY}), "t", LFD_E_FORMAT);
  check_action_space(ActionSpace::discrete(3), "t", LFD_E_FORMAT);
  expect_error(LFD_E_FORMAT, "0 dimensions",
               [] { check_action_space(ActionSpace::box(0), "t", LFD_E_FORMAT); });
  expect_error(LFD_E_FORMAT, "lower bounds have 1 values",
               [] { check_action_space(ActionSpace::box(2, {0}, {}), "t", LFD_E_FORMAT); });
  expect_error(LFD_E_FORMAT, "low 2 above high 1",
               [] { check_action_space(ActionSpace::box(1, {2}, {1}), "t", LFD_E_FORMAT); });
  expect_error(LFD_E_FORMAT, "lower bound 0 is nan",
               [] { check_action_space(ActionSpace::box(1, {NAN}, {1}), "t", LFD_E_FORMAT); });
  expect_error(LFD_E_FORMAT, "1 choices",
               [] { check_action_space(ActionSpace::discrete(1), "t", LFD_E_FORMAT); });
  ActionSpace bad = ActionSpace::box(1);
  bad.kind = 9;
  expect_error(LFD_E_FORMAT, "kind 9 is unknown",
               [&] { check_action_space(bad, "t", LFD_E_FORMAT); });
}

TEST(Checks, FieldsAndMaps) {
  check_fields({{"a", 0, 2}}, 2, "t", LFD_E_FORMAT);
  expect_error(LFD_E_FORMAT, "t: field 'a' covers", [] {
    check_fields({{"a", 1, 2}}, 2, "t", LFD_E_FORMAT);
  });
  expect_error(LFD_E_FORMAT, "named twice", [] {
    check_fields({{"a", 0, 1}, {"a", 1, 1}}, 2, "t", LFD_E_FORMAT);
  });
  check_string_map({{"k", "v"}}, "m", LFD_E_FORMAT);
  expect_error(LFD_E_FORMAT, "m has a key", [] {
    check_string_map({{"", "v"}}, "m", LFD_E_FORMAT);
  });
  expect_error(LFD_E_FORMAT, "value of 'k'", [] {
    check_string_map({{"k", std::string("\0", 1)}}, "m", LFD_E_FORMAT);
  });
}

}  // namespace
}  // namespace lfd
