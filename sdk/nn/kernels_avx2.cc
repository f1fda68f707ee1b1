// AVX2 + FMA kernel variant (see kernels.h for how it is kept apart from the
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
#pragma GCC target("avx,avx2,fma,f16c")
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
#define Eigen EigenAvx2
#include <Eigen/Core>
#pragma GCC diagnostic pop

#define LFD_KERNEL_NS avx2
#define LFD_KERNEL_NAME "avx2"
#include "nn/kernels_impl.inc"
#undef Eigen
#pragma GCC pop_options

namespace lfd::nn::internal {
const Kernels* avx2_kernels() {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) return nullptr;
  return avx2::get();
}
}  // namespace lfd::nn::internal

#else
namespace lfd::nn::internal {
const Kernels* avx2_kernels() { return nullptr; }
}  // namespace lfd::nn::internal
#endif
