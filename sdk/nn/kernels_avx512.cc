// AVX-512 (F, DQ, VL, BW) kernel variant (see kernels.h for how it is kept apart from the
// generic one).
#include "nn/kernels.h"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
// Every standard header Eigen/Core pulls in (the direct ones, as listed by
// g++ -H) and the intrinsics, first, so that their inline code stays generic.
#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cfloat>
#include <climits>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iosfwd>
#include <limits>
#include <new>
#include <type_traits>
#include <utility>

#pragma GCC push_options
#pragma GCC target("avx,avx2,fma,f16c,avx512f,avx512dq,avx512vl,avx512bw")
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-variable"
#ifndef __AVX__
#define __AVX__ 1
#endif
#ifndef __AVX2__
#define __AVX2__ 1
#endif
#ifndef __FMA__
#define __FMA__ 1
#endif
#ifndef __AVX512F__
#define __AVX512F__ 1
#endif
#ifndef __AVX512DQ__
#define __AVX512DQ__ 1
#endif
#ifndef __AVX512VL__
#define __AVX512VL__ 1
#endif
#ifndef __AVX512BW__
#define __AVX512BW__ 1
#endif
#define Eigen EigenAvx512
#include <Eigen/Core>
#pragma GCC diagnostic pop

#define LFD_KERNEL_NS avx512
#define LFD_KERNEL_NAME "avx512"
#include "nn/kernels_impl.inc"
#undef Eigen
#pragma GCC pop_options

namespace lfd::nn::internal {
const Kernels* avx512_kernels() {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512dq") ||
      !__builtin_cpu_supports("avx512vl") || !__builtin_cpu_supports("avx512bw") ||
      !__builtin_cpu_supports("fma"))
    return nullptr;
  return avx512::get();
}
}  // namespace lfd::nn::internal

#else
namespace lfd::nn::internal {
const Kernels* avx512_kernels() { return nullptr; }
}  // namespace lfd::nn::internal
#endif
