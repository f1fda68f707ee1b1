#include "core/config.h"

#include <gtest/gtest.h>

#include "unit/status_of.h"

#include <cmath>
#include <cstdlib>
#include <functional>

#include "core/error.h"

namespace lfd {
namespace {

using lfd::testing::code_of;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigTest, ParsesPairsWithEverySeparatorAllOrNothing) {
  Config c;
  parse_config_text("a=1; b=two&c=3\nd=", c);
  EXPECT_EQ(c.size(), 4u);
  EXPECT_EQ(c["b"], "two");
  EXPECT_EQ(c["d"], "");
  const Config before = c;
  EXPECT_EQ(code_of([&] { parse_config_text("e=5;oops", c); }), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(c, before);
  EXPECT_EQ(code_of([&] { parse_config_text("Bad=1", c); }), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(config_to_text(c), "a=1;b=two;c=3;d=");
}

TEST(ConfigTest, KeysAreLowercaseWordsUpTo64Bytes) {
  EXPECT_TRUE(valid_config_key("lr"));
  EXPECT_TRUE(valid_config_key("net.hidden_2"));
  EXPECT_FALSE(valid_config_key(""));
  EXPECT_FALSE(valid_config_key("LR"));
  EXPECT_FALSE(valid_config_key("a b"));
  EXPECT_FALSE(valid_config_key(std::string(65, 'a')));
}

TEST(ConfigReaderTest, TypedValuesDefaultsAndRanges) {
  Config c{{"lr", "0.5"}, {"n", "1000"}, {"on", "yes"}, {"mode", "b"}, {"w", "1,2,3"},
           {"x", "0.25,1"}};
  ConfigReader r(c, "thing");
  EXPECT_EQ(r.get_double("lr", 1.0, 0.0, 1.0), 0.5);
  EXPECT_EQ(r.get_int("n", 0, 0, 5000), 1000);
  EXPECT_TRUE(r.get_bool("on", false));
  EXPECT_EQ(r.get_choice("mode", "a", {"a", "b"}), "b");
  EXPECT_EQ(r.get_int_list("w", {}, 0, 9), (std::vector<int64_t>{1, 2, 3}));
  EXPECT_EQ(r.get_double_list("x", {}), (std::vector<double>{0.25, 1.0}));
  EXPECT_EQ(r.get_double("absent", 7.0, 0.0, 10.0), 7.0);
  EXPECT_NO_THROW(r.finish());
  EXPECT_EQ(r.resolved().at("absent"), "7");
  EXPECT_EQ(r.resolved().at("lr"), "0.5");
}

TEST(ConfigReaderTest, BadValuesNameTheKeyAndTheRange) {
  Config c{{"lr", "2"}, {"n", "x"}, {"b", "maybe"}, {"m", "z"}};
  ConfigReader r(c, "learner 'bc'");
  EXPECT_NE(message_of([&] { r.get_double("lr", 1, 0, 1); }).find("'lr' = 2 is outside [0, 1]"),
            std::string::npos);
  EXPECT_EQ(code_of([&] { r.get_int("n", 0, 0, 1); }), LFD_E_CONFIG);
  EXPECT_EQ(code_of([&] { r.get_bool("b", true); }), LFD_E_CONFIG);
  EXPECT_NE(message_of([&] { r.get_choice("m", "a", {"a", "b"}); }).find("not one of: a, b"),
            std::string::npos);
}

// Issue 18, finding 9: numbers are strict, and the message says what is allowed.
TEST(ConfigReaderTest, NumbersFollowOneStrictGrammar) {
  for (const char* bad : {" 1", "1 ", "0x1p-7", "0x10", "inf", "nan", "1e", ".", "+", "1.2.3",
                          "1,5", "--1", ""}) {
    Config c{{"lr", bad}};
    ConfigReader r(c, "thing");
    EXPECT_EQ(code_of([&] { r.get_double("lr", 0.5, -1e30, 1e30); }), LFD_E_CONFIG) << bad;
  }
  for (const char* bad : {"1e3", "1.0", " 5", "5 ", "0x10", "1000000000000000000000", ""}) {
    Config c{{"n", bad}};
    ConfigReader r(c, "thing");
    EXPECT_EQ(code_of([&] { r.get_int("n", 1, -100, 1000000); }), LFD_E_CONFIG) << bad;
  }
  Config c{{"a", "3e-4"}, {"b", "-.5"}, {"c", "+2."}, {"n", "-12"}, {"m", "+7"}};
  ConfigReader r(c, "thing");
  EXPECT_EQ(r.get_double("a", 0, -1, 1), 3e-4);
  EXPECT_EQ(r.get_double("b", 0, -1, 1), -0.5);
  EXPECT_EQ(r.get_double("c", 0, -5, 5), 2.0);
  EXPECT_EQ(r.get_int("n", 0, -100, 100), -12);
  EXPECT_EQ(r.get_int("m", 0, -100, 100), 7);
  Config e{{"n", "1e3"}};
  ConfigReader re(e, "thing");
  EXPECT_NE(message_of([&] { re.get_int("n", 0, 0, 5000); }).find("no exponent"),
            std::string::npos);
  Config none{{"hidden", "none"}};
  ConfigReader rn(none, "learner 'bc'");
  EXPECT_TRUE(rn.get_int_list("hidden", {64}, 1, 4096).empty());
}

TEST(ConfigReaderTest, UnknownKeysAreReportedWithTheValidOnes) {
  Config c{{"lr", "0.1"}, {"learning_rate", "0.1"}};
  ConfigReader r(c, "learner 'bc'");
  r.get_double("lr", 1, 0, 1);
  r.get_int("steps", 1, 1, 10);
  const std::string m = message_of([&] { r.finish(); });
  EXPECT_NE(m.find("unknown config key 'learning_rate'"), std::string::npos) << m;
  EXPECT_NE(m.find("valid keys: lr, steps"), std::string::npos) << m;
}

TEST(ConfigTest, ShortestDoubleTextRoundTrips) {
  EXPECT_EQ(shortest_double_text(0.1), "0.1");
  EXPECT_EQ(shortest_double_text(50.0), "50");
  EXPECT_EQ(shortest_double_text(0.05), "0.05");
  const double third = 1.0 / 3.0;
  EXPECT_EQ(std::strtod(shortest_double_text(third).c_str(), nullptr), third);
}

}  // namespace
}  // namespace lfd

namespace lfd {
namespace {

TEST(OptionCatalogTest, RecordsEveryOptionAskedWhileAlive) {
  Config empty;
  {
    OptionCatalog catalog;
    ConfigReader r(empty, "test");
    r.get_double("rate", 0.5, 0, 1);
    r.get_int("horizon", 50, 1, 100);
    r.get_bool("fast", false);
    r.get_choice("reward", "dense", {"dense", "sparse"});
    r.get_double("rate", 0.7, 0, 1);  // asked again: the first ask wins
    EXPECT_EQ(catalog.text(),
              "rate=0.5 [0..1]; horizon=50 [1..100]; fast=false (true|false); "
              "reward=dense (dense|sparse)");
  }
  // Without a catalog nothing is recorded (and nothing breaks).
  ConfigReader r(empty, "test");
  EXPECT_EQ(r.get_int("horizon", 5, 1, 10), 5);
}

}  // namespace
}  // namespace lfd
