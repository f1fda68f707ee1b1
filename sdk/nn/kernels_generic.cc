// The generic kernel variant: whatever the build's flags give Eigen.
#include <Eigen/Core>
#include <cmath>

#include "nn/kernels.h"

#define LFD_KERNEL_NS generic
#define LFD_KERNEL_NAME "generic"
#include "nn/kernels_impl.inc"

namespace lfd::nn::internal {
const Kernels* generic_kernels() { return generic::get(); }
}  // namespace lfd::nn::internal
