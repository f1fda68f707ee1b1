#include "core/space.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <cmath>
#include <functional>

#include "core/error.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

TEST(ActionSpaceTest, BoxClipsIntoBounds) {
  ActionSpace s = ActionSpace::box(2, {-1, 0}, {1, 2});
  EXPECT_TRUE(s.bounded());
  float a[2] = {-3, 5};
  s.clip(a);
  EXPECT_EQ(a[0], -1);
  EXPECT_EQ(a[1], 2);
  EXPECT_FALSE(ActionSpace::box(2).bounded());
  EXPECT_FALSE(ActionSpace::box(1, {-INFINITY}, {1}).bounded());
  EXPECT_EQ(s.describe(), "box(2)");
}

TEST(ActionSpaceTest, DiscreteActionsMustBeIntegerIndices) {
  ActionSpace s = ActionSpace::discrete(3);
  EXPECT_EQ(s.dim, 1u);
  const float ok = 2, frac = 1.5f, neg = -1, big = 3, nan = NAN;
  EXPECT_EQ(code_of([&] { s.validate_action(&ok, "act"); }), LFD_OK);
  EXPECT_EQ(code_of([&] { s.validate_action(&frac, "act"); }), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(code_of([&] { s.validate_action(&neg, "act"); }), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(code_of([&] { s.validate_action(&big, "act"); }), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(code_of([&] { s.validate_action(&nan, "act"); }), LFD_E_NUMERIC);
  EXPECT_TRUE(s.compatible(ActionSpace::discrete(3)));
  EXPECT_FALSE(s.compatible(ActionSpace::discrete(4)));
  EXPECT_FALSE(s.compatible(ActionSpace::box(1)));
}

TEST(FieldsTest, FieldsMustFitAndBeNamedOnce) {
  EXPECT_EQ(code_of([] { validate_fields({{"a", 0, 2}, {"b", 2, 1}}, 3); }), LFD_OK);
  EXPECT_EQ(code_of([] { validate_fields({{"a", 2, 2}}, 3); }), LFD_E_DIMENSION);
  EXPECT_EQ(code_of([] { validate_fields({{"a", 0, 0}}, 3); }), LFD_E_DIMENSION);
  EXPECT_EQ(code_of([] { validate_fields({{"a", 0, 1}, {"a", 1, 1}}, 3); }),
            LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(code_of([] { validate_fields({{"", 0, 1}}, 3); }), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(find_field({{"a", 0, 1}, {"goal", 1, 2}}, "goal"), 1);
  EXPECT_EQ(find_field({{"a", 0, 1}}, "goal"), -1);
}

// Issue 18, finding 9: field names defined now use a small character set (a
// name with '/' or ';' would collide with paths and config text); names read
// from files of earlier versions are kept as they are.
TEST(FieldsTest, NewFieldNamesUseLettersDigitsAndAFewMarks) {
  EXPECT_EQ(code_of([] { validate_fields({{"joint:0:1.pos", 0, 1}, {"q[2]", 1, 1}}, 2); }),
            LFD_OK);
  for (const char* bad : {"a/b", "a;b", "a b", "a=b", "a&b", "a,b"}) {
    const std::string name = bad;
    EXPECT_EQ(code_of([&] { validate_fields({{name, 0, 1}}, 1); }), LFD_E_INVALID_ARGUMENT)
        << bad;
    EXPECT_EQ(code_of([&] { validate_fields({{name, 0, 1}}, 1, /*strict_names=*/false); }),
              LFD_OK)
        << bad;
  }
}

}  // namespace
}  // namespace lfd
