#include "core/collective.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"

namespace lfd {
namespace {

// Rank 0 of 2 whose peer's contribution to every sum is `peer` (as many
// values as the sum, zero-padded) and whose broadcasts come from `root`.
class FakePeer : public Collective {
 public:
  uint32_t rank() const override { return 0; }
  uint32_t size() const override { return 2; }
  void sum(float* v, size_t n, const char*) const override {
    for (size_t i = 0; i < n; ++i) v[i] += i < peer.size() ? static_cast<float>(peer[i]) : 0.0f;
  }
  void sum(double* v, size_t n, const char*) const override {
    for (size_t i = 0; i < n; ++i) v[i] += i < peer.size() ? peer[i] : 0.0;
  }
  void broadcast(void*, size_t, uint32_t, const char*) const override {}
  std::vector<double> peer;
};

std::exception_ptr error_of(lfd_status code, const char* msg) {
  try {
    fail(code, "%s", msg);
  } catch (...) {
    return std::current_exception();
  }
  return nullptr;
}

TEST(CollectiveTest, TheSingleProcessDoesNothingAndRethrows) {
  const auto one = single_process_collective();
  EXPECT_EQ(one->rank(), 0u);
  EXPECT_EQ(one->size(), 1u);
  EXPECT_FALSE(one->distributed());
  std::vector<float> v = {1.5f, 2.0f};
  one->sum_agreed(v, nullptr, "x");
  EXPECT_EQ(v, (std::vector<float>{1.5f, 2.0f}));
  try {
    one->agree(error_of(LFD_E_NUMERIC, "mine"), "x");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_NUMERIC);
    EXPECT_STREQ(e.what(), "mine");
  }
  EXPECT_EQ(rank_seed(42, 0), 42u);
  EXPECT_NE(rank_seed(42, 1), rank_seed(42, 2));
}

TEST(CollectiveTest, APeersFailureStopsThisRankWithItsStatusAndRank) {
  FakePeer c;
  c.peer = {0.0, 0.0, 0.0, LFD_E_CANCELLED};  // values 0..1, then the rank slots 0 and 1
  std::vector<double> v = {1.0, 2.0};
  try {
    c.sum_agreed(v, nullptr, "rollout 3");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_CANCELLED);
    EXPECT_NE(std::string(e.what()).find("rank 1 of 2 failed during rollout 3"),
              std::string::npos)
        << e.what();
  }
  // Its own failure comes first.
  try {
    c.sum_agreed(v, error_of(LFD_E_CALLBACK, "my env"), "rollout 3");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_CALLBACK);
    EXPECT_STREQ(e.what(), "my env");
  }
  // No failure: the sums, without the rank slots.
  c.peer = {10.0, 20.0, 0.0, 0.0};
  c.sum_agreed(v, nullptr, "rollout 3");
  EXPECT_EQ(v, (std::vector<double>{11.0, 22.0}));
}

TEST(CollectiveTest, AChecksumThatDiffersFromRank0sIsADivergence) {
  FakePeer c;
  const float p[3] = {1, 2, 3};
  c.peer = {0.0, 0.0};
  EXPECT_NO_THROW(c.check_identical(p, 3, "the parameters"));
  c.peer = {0.0, 1.0};  // rank 1 says its hash differs
  try {
    c.check_identical(p, 3, "the parameters");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_STATE);
    EXPECT_NE(std::string(e.what()).find("replicas diverged: the parameters on rank(s) 1"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lfd
