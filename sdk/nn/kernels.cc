#include "nn/kernels.h"

#include <atomic>
#include <cstring>

namespace lfd::nn::internal {
namespace {

const Kernels* best() {
  if (const Kernels* k = avx512_kernels()) return k;
  if (const Kernels* k = avx2_kernels()) return k;
  return generic_kernels();
}

std::atomic<const Kernels*> g_selected{nullptr};

}  // namespace

const Kernels& kernels() {
  const Kernels* k = g_selected.load(std::memory_order_acquire);
  if (!k) {
    k = best();
    g_selected.store(k, std::memory_order_release);
  }
  return *k;
}

bool select_kernels(const char* isa) {
  const Kernels* k = nullptr;
  if (std::strcmp(isa, "generic") == 0) k = generic_kernels();
  else if (std::strcmp(isa, "avx2") == 0) k = avx2_kernels();
  else if (std::strcmp(isa, "avx512") == 0) k = avx512_kernels();
  if (!k) return false;
  g_selected.store(k, std::memory_order_release);
  return true;
}

}  // namespace lfd::nn::internal
