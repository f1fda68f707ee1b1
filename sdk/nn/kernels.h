// The dense kernels under nn::Mlp and nn::Adam, compiled three times (generic
// flags, AVX2+FMA, AVX-512) and chosen once at run time from the CPU, so that
// a default build (no -march=native) still runs at the machine's full vector
// width. All matrices are column-major and contiguous.
//
// How the wide variants are built: kernels_avx2.cc / kernels_avx512.cc enable
// the ISA with `#pragma GCC target` and compile Eigen inside a renamed
// namespace (`#define Eigen EigenAvx2`), so none of their template
// instantiations can be merged by the linker with the generic ones (which
// would be an ODR violation and could run wide code on an older CPU). Standard
// headers are included before the pragma, so shared inline std:: code stays
// generic. With a compiler other than GCC on x86-64 only the generic variant
// exists.
#ifndef LFD_SDK_NN_KERNELS_H_
#define LFD_SDK_NN_KERNELS_H_

#include <cstddef>

#include "nn/network_data.h"

namespace lfd::nn::internal {

using Index = std::ptrdiff_t;

struct Kernels {
  const char* isa;  // "generic", "avx2", "avx512"
  // c (m x n) = a (m x k) * b (k x n)
  void (*gemm_nn)(Index m, Index n, Index k, const float* a, const float* b, float* c);
  // c (m x n) += a (m x k) * b^T, b is n x k
  void (*gemm_nt_acc)(Index m, Index n, Index k, const float* a, const float* b, float* c);
  // c (m x n) = a^T * b, a is k x m, b is k x n
  void (*gemm_tn)(Index m, Index n, Index k, const float* a, const float* b, float* c);
  // x (m x n) <- act(x + bias), bias broadcast over columns
  void (*bias_act)(Index m, Index n, const float* bias, Activation act, float* x);
  // g (m x n) <- g * act'(.), written through the activation output `out`
  void (*act_backward)(Index m, Index n, const float* out, Activation act, float* g);
  // acc (m) += row sums of g (m x n)
  void (*row_sum_acc)(Index m, Index n, const float* g, float* acc);
  // y (m) = w (m x k) * x (k) + bias (m)
  void (*gemv_bias)(Index m, Index k, const float* w, const float* x, const float* bias,
                    float* y);
  // The fused Adam update of adam.h over n values.
  void (*adam)(Index n, float* p, const float* g, float* m, float* v, float b1, float b2,
               float step_size, float inv_sqrt_bc2, float eps, float l2, float shrink);
};

// The variant for this CPU, chosen on first use (thread-safe).
const Kernels& kernels();

// For tests and benchmarks: force a variant ("generic", "avx2", "avx512").
// Returns false (and changes nothing) when the CPU or build lacks it. Not
// thread-safe with concurrent users of kernels().
bool select_kernels(const char* isa);

// Variants compiled into this build, each non-null only when available.
const Kernels* generic_kernels();
const Kernels* avx2_kernels();
const Kernels* avx512_kernels();

}  // namespace lfd::nn::internal

#endif  // LFD_SDK_NN_KERNELS_H_
