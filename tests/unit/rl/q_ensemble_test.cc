// Tests of the Q ensemble and the CQL log-sum-exp (sdk/rl/q_ensemble.h).
#include "rl/q_ensemble.h"

#include <gtest/gtest.h>

#include <cmath>

#include "unit/archive_util.h"
#include "unit/nn/fd_check.h"

namespace lfd::rl {
namespace {

using nn::testing::fd_rel_error;
using nn::testing::kFdTol;
using nn::testing::random_matrix;

TEST(QEnsembleTest, CqlLogSumExpEqualsAHandComputedExample) {
  // Two states, three entries each, temperature 0.5:
  //   state 0: entries 1, 2, 3 -> 0.5 * log(e^2 + e^4 + e^6)
  //   state 1: entries 0, 0, 0 -> 0.5 * log(3)
  nn::Matrix e(3, 2);
  e << 1, 0, 2, 0, 3, 0;
  const double want =
      0.5 * (0.5 * std::log(std::exp(2.0) + std::exp(4.0) + std::exp(6.0)) + 0.5 * std::log(3.0));
  nn::Matrix g;
  EXPECT_NEAR(cql_logsumexp(e, 0.5f, &g), want, 1e-6);
  // The gradient: softmax(entries / T) / B, each column summing to 1 / B.
  EXPECT_NEAR(g.col(0).sum(), 0.5, 1e-6);
  EXPECT_NEAR(g(0, 1), 1.0 / 6.0, 1e-6);
  EXPECT_NEAR(g(2, 0), 0.5 * std::exp(6.0) / (std::exp(2.0) + std::exp(4.0) + std::exp(6.0)),
              1e-6);
  // Large entries do not overflow.
  nn::Matrix big = nn::Matrix::Constant(2, 1, 500.0f);
  EXPECT_NEAR(cql_logsumexp(big, 0.01f, nullptr), 500.0 + 0.01 * std::log(2.0), 1e-3);
}

TEST(QEnsembleTest, CqlGradientMatchesFiniteDifferences) {
  Rng rng(3);
  nn::Matrix e = random_matrix(6, 4, rng, -2, 2);
  nn::Matrix g;
  cql_logsumexp(e, 0.7f, &g);
  auto f = [&] { return cql_logsumexp(e, 0.7f, nullptr); };
  EXPECT_LT(fd_rel_error(e.data(), e.size(), f, g.data()), kFdTol);
}

TEST(QEnsembleTest, TargetsStartEqualAndFollowByPolyak) {
  QEnsembleSpec s;
  s.obs_dim = 2;
  s.act_dim = 1;
  s.hidden = {4};
  Rng rng(1);
  QEnsemble q(s, rng);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q.head(0).params(), q.target(0).params());
  EXPECT_NE(q.head(0).params(), q.head(1).params());  // independent heads
  const nn::Vector before = q.target(1).params();
  q.head(1).params().array() += 1.0f;
  q.polyak(0.25f);
  EXPECT_TRUE(q.target(1).params().isApprox((before.array() + 0.25f).matrix()));
  // min over heads.
  const nn::Matrix sa = random_matrix(3, 5, rng);
  nn::RowVector m;
  q.online_min(sa, &m);
  nn::Matrix y0, y1;
  q.head(0).infer_batch(sa, y0);
  q.head(1).infer_batch(sa, y1);
  for (Eigen::Index j = 0; j < 5; ++j) EXPECT_EQ(m[j], std::min(y0(0, j), y1(0, j)));
  // State round trip.
  LearnerState st;
  testing::save_described(q, &st, "");
  QEnsemble other(s, rng);
  testing::load_described(other, st, "");
  EXPECT_EQ(other.target(1).params(), q.target(1).params());
}

}  // namespace
}  // namespace lfd::rl
