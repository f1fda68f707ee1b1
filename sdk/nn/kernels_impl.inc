// Body of the kernels of kernels.h, included by kernels_generic.cc,
// kernels_avx2.cc and kernels_avx512.cc; LFD_KERNEL_NS names the variant.
// Uses only the name Eigen (renamed by the including file for wide variants).

namespace lfd::nn::internal {
namespace LFD_KERNEL_NS {
namespace {

using MapM = Eigen::Map<Eigen::MatrixXf>;
using MapCM = Eigen::Map<const Eigen::MatrixXf>;
using MapV = Eigen::Map<Eigen::VectorXf>;
using MapCV = Eigen::Map<const Eigen::VectorXf>;

void gemm_nn(Index m, Index n, Index k, const float* a, const float* b, float* c) {
  MapM(c, m, n).noalias() = MapCM(a, m, k) * MapCM(b, k, n);
}

void gemm_nt_acc(Index m, Index n, Index k, const float* a, const float* b, float* c) {
  MapM(c, m, n).noalias() += MapCM(a, m, k) * MapCM(b, n, k).transpose();
}

void gemm_tn(Index m, Index n, Index k, const float* a, const float* b, float* c) {
  MapM(c, m, n).noalias() = MapCM(a, k, m).transpose() * MapCM(b, k, n);
}

// Two passes: the bias column by column, then the activation over the whole
// buffer as one array. (Eigen does not vectorise a broadcast inside tanh, and
// per column it would peel up to a packet of scalar tanh calls for alignment.)
void bias_act(Index m, Index n, const float* bias, Activation act, float* x) {
  const MapCV b(bias, m);
  for (Index j = 0; j < n; ++j) MapV(x + j * m, m) += b;
  Eigen::Map<Eigen::ArrayXf> all(x, m * n);
  switch (act) {
    case Activation::kTanh: all = all.tanh(); break;
    case Activation::kRelu: all = all.max(0.0f); break;
    case Activation::kIdentity: break;
  }
}

void act_backward(Index m, Index n, const float* out, Activation act, float* g) {
  MapM gm(g, m, n);
  const MapCM o(out, m, n);
  switch (act) {
    case Activation::kTanh: gm.array() *= 1.0f - o.array().square(); break;
    case Activation::kRelu: gm.array() = (o.array() > 0.0f).select(gm.array(), 0.0f); break;
    case Activation::kIdentity: break;
  }
}

void row_sum_acc(Index m, Index n, const float* g, float* acc) {
  MapV a(acc, m);
  for (Index j = 0; j < n; ++j) a += MapCV(g + j * m, m);
}

void gemv_bias(Index m, Index k, const float* w, const float* x, const float* bias, float* y) {
  MapV out(y, m);
  out.noalias() = MapCM(w, m, k) * MapCV(x, k);
  out += MapCV(bias, m);
}

void adam(Index n, float* p, const float* g, float* m, float* v, float b1, float b2,
          float step_size, float inv_sqrt_bc2, float eps, float l2, float shrink) {
  // Eigen arrays, not a scalar loop: std::sqrt with errno semantics keeps GCC
  // from vectorising a loop. Blocks of 1024 keep the four streams in L1.
  using MapA = Eigen::Map<Eigen::ArrayXf>;
  using MapCA = Eigen::Map<const Eigen::ArrayXf>;
  constexpr Index kBlock = 1024;
  for (Index i0 = 0; i0 < n; i0 += kBlock) {
    const Index len = std::min(kBlock, n - i0);
    MapA pp(p + i0, len), mm(m + i0, len), vv(v + i0, len);
    const MapCA gg(g + i0, len);
    if (l2 != 0.0f) {
      mm = b1 * mm + (1.0f - b1) * (gg + l2 * pp);
      vv = b2 * vv + (1.0f - b2) * (gg + l2 * pp).square();
    } else {
      mm = b1 * mm + (1.0f - b1) * gg;
      vv = b2 * vv + (1.0f - b2) * gg.square();
    }
    pp = pp * shrink - step_size * mm / (vv.sqrt() * inv_sqrt_bc2 + eps);
  }
}

}  // namespace

const Kernels* get() {
  static const Kernels k = {LFD_KERNEL_NAME, gemm_nn, gemm_nt_acc, gemm_tn, bias_act,
                            act_backward, row_sum_acc, gemv_bias, adam};
  return &k;
}

}  // namespace LFD_KERNEL_NS
}  // namespace lfd::nn::internal
