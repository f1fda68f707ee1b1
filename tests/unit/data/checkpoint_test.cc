#include "data/checkpoint.h"

#include <gtest/gtest.h>

namespace lfd {
namespace {

TEST(CheckpointTest, NestedStateComesBackUnderItsPrefixOnly) {
  LearnerState inner;
  inner.algorithm = "bc";
  inner.u64s["counters"] = {1, 2};
  inner.floats["adam_m"] = {0.5f};
  inner.doubles["loss"] = {3.0};
  inner.strings["note"] = "x";
  NetworkData nd;
  nd.name = "pi";
  inner.networks.push_back(nd);

  LearnerState outer;
  outer.algorithm = "vins";
  outer.u64s["counters"] = {9};
  nd.name = "value";
  outer.networks.push_back(nd);
  nest_state(inner, "bc.", &outer);
  EXPECT_EQ(outer.u64s.at("counters"), std::vector<uint64_t>{9});
  EXPECT_EQ(outer.u64s.at("bc.counters"), (std::vector<uint64_t>{1, 2}));
  ASSERT_EQ(outer.networks.size(), 2u);
  EXPECT_EQ(outer.networks[1].name, "bc.pi");

  const LearnerState back = unnest_state(outer, "bc.", "bc", {{"k", "v"}}, {});
  EXPECT_EQ(back.algorithm, "bc");
  EXPECT_EQ(back.config.at("k"), "v");
  EXPECT_EQ(back.u64s, inner.u64s);
  EXPECT_EQ(back.floats, inner.floats);
  EXPECT_EQ(back.doubles, inner.doubles);
  EXPECT_EQ(back.strings, inner.strings);
  ASSERT_EQ(back.networks.size(), 1u);
  EXPECT_EQ(back.networks[0].name, "pi");
  EXPECT_TRUE(unnest_state(outer, "vins.", "vins", {}, {}).u64s.empty());
}

}  // namespace
}  // namespace lfd
