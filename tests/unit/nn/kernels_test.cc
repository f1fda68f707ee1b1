#include "nn/kernels.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fd_check.h"

namespace lfd::nn::internal {
namespace {

using Mat = Eigen::MatrixXf;

// Every variant this CPU supports must agree with the generic one (up to
// float rounding: summation orders differ).
TEST(Kernels, WideVariantsAgreeWithGeneric) {
  const Kernels* g = generic_kernels();
  ASSERT_NE(g, nullptr);
  std::vector<const Kernels*> wide;
  if (const Kernels* k = avx2_kernels()) wide.push_back(k);
  if (const Kernels* k = avx512_kernels()) wide.push_back(k);
  Rng rng(3);
  const Index m = 37, n = 19, k = 23;  // odd sizes exercise the tails
  const Mat a = nn::testing::random_matrix(m, k, rng), b = nn::testing::random_matrix(k, n, rng);
  const Mat bt = b.transpose(), at = a.transpose();
  const Mat bias = nn::testing::random_matrix(m, 1, rng);
  const Mat x = nn::testing::random_matrix(m, n, rng);
  for (const Kernels* w : wide) {
    SCOPED_TRACE(w->isa);
    Mat c1(m, n), c2(m, n);
    g->gemm_nn(m, n, k, a.data(), b.data(), c1.data());
    w->gemm_nn(m, n, k, a.data(), b.data(), c2.data());
    EXPECT_LT((c1 - c2).cwiseAbs().maxCoeff(), 1e-5f);
    EXPECT_LT((c1 - a * b).cwiseAbs().maxCoeff(), 1e-5f);
    c1 = x;
    c2 = x;
    g->gemm_nt_acc(m, n, k, a.data(), bt.data(), c1.data());
    w->gemm_nt_acc(m, n, k, a.data(), bt.data(), c2.data());
    EXPECT_LT((c1 - c2).cwiseAbs().maxCoeff(), 1e-5f);
    EXPECT_LT((c1 - (x + a * b)).cwiseAbs().maxCoeff(), 1e-5f);
    g->gemm_tn(m, n, k, at.data(), b.data(), c1.data());
    w->gemm_tn(m, n, k, at.data(), b.data(), c2.data());
    EXPECT_LT((c1 - c2).cwiseAbs().maxCoeff(), 1e-5f);
    for (Activation act : {Activation::kIdentity, Activation::kTanh, Activation::kRelu}) {
      c1 = x;
      c2 = x;
      g->bias_act(m, n, bias.data(), act, c1.data());
      w->bias_act(m, n, bias.data(), act, c2.data());
      EXPECT_LT((c1 - c2).cwiseAbs().maxCoeff(), 1e-5f);
      Mat g1 = x, g2 = x;
      g->act_backward(m, n, c1.data(), act, g1.data());
      w->act_backward(m, n, c1.data(), act, g2.data());
      EXPECT_LT((g1 - g2).cwiseAbs().maxCoeff(), 1e-5f);
    }
    Eigen::VectorXf s1 = Eigen::VectorXf::Ones(m), s2 = s1;
    g->row_sum_acc(m, n, x.data(), s1.data());
    w->row_sum_acc(m, n, x.data(), s2.data());
    EXPECT_LT((s1 - s2).cwiseAbs().maxCoeff(), 1e-5f);
    Eigen::VectorXf y1(m), y2(m);
    g->gemv_bias(m, k, a.data(), b.data(), bias.data(), y1.data());
    w->gemv_bias(m, k, a.data(), b.data(), bias.data(), y2.data());
    EXPECT_LT((y1 - y2).cwiseAbs().maxCoeff(), 1e-5f);
    Eigen::VectorXf p1 = x.col(0), p2 = p1, m1 = Eigen::VectorXf::Zero(m), m2 = m1, v1 = m1,
                    v2 = m1;
    g->adam(m, p1.data(), bias.data(), m1.data(), v1.data(), 0.9f, 0.999f, 0.01f, 30.0f, 1e-8f,
            0.1f, 1.0f);
    w->adam(m, p2.data(), bias.data(), m2.data(), v2.data(), 0.9f, 0.999f, 0.01f, 30.0f, 1e-8f,
            0.1f, 1.0f);
    EXPECT_LT((p1 - p2).cwiseAbs().maxCoeff(), 1e-6f);
  }
}

TEST(Kernels, SelectionPicksTheBestAndCanBeForced) {
  const std::string best = kernels().isa;
  EXPECT_TRUE(best == "generic" || best == "avx2" || best == "avx512");
  if (avx512_kernels()) {
    EXPECT_EQ(best, "avx512");
  }
  EXPECT_TRUE(select_kernels("generic"));
  EXPECT_STREQ(kernels().isa, "generic");
  EXPECT_FALSE(select_kernels("sse1"));
  EXPECT_STREQ(kernels().isa, "generic");
  EXPECT_TRUE(select_kernels(best.c_str()));
  EXPECT_EQ(std::string(kernels().isa), best);
}

}  // namespace
}  // namespace lfd::nn::internal
