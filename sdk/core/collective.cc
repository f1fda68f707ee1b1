#include "core/collective.h"

#include <cstring>
#include <new>
#include <string>

#include "core/error.h"
#include "core/rng.h"

namespace lfd {
namespace {

lfd_status status_of(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const Error& x) {
    return x.code() != LFD_OK ? x.code() : LFD_E_INTERNAL;
  } catch (const std::bad_alloc&) {
    return LFD_E_OUT_OF_MEMORY;
  } catch (...) {
    return LFD_E_INTERNAL;
  }
}

template <typename T>
void sum_agreed_impl(const Collective& c, std::vector<T>& values, std::exception_ptr local,
                     const char* stage) {
  const uint32_t s = c.size();
  if (s == 1) {
    if (local) std::rethrow_exception(local);
    return;
  }
  const size_t n = values.size();
  values.resize(n + s, T(0));
  values[n + c.rank()] = local ? static_cast<T>(status_of(local)) : T(0);
  try {
    c.sum(values.data(), values.size(), stage);
  } catch (...) {
    values.resize(n);
    if (local) std::rethrow_exception(local);  // its own error says more
    throw;
  }
  uint32_t failed = s;
  lfd_status code = LFD_OK;
  for (uint32_t r = 0; r < s && failed == s; ++r)
    if (values[n + r] != T(0)) {
      failed = r;
      code = static_cast<lfd_status>(values[n + r]);
    }
  values.resize(n);
  if (local) std::rethrow_exception(local);
  if (failed < s)
    fail(code > 0 ? code : LFD_E_INTERNAL,
         "rank %u of %u failed during %s, so rank %u stops too (rank %u's own error names the "
         "cause)",
         failed, s, stage, c.rank(), failed);
}

uint64_t fnv1a(const void* p, size_t bytes) {
  const unsigned char* b = static_cast<const unsigned char*>(p);
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < bytes; ++i) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

void Collective::sum(float*, size_t, const char*) const {}
void Collective::sum(double*, size_t, const char*) const {}
void Collective::broadcast(void*, size_t, uint32_t, const char*) const {}
void Collective::barrier(const char*) const {}

void Collective::mean(float* values, size_t n, double* scalars, size_t ns,
                      const char* what) const {
  // Local, not a member: nothing of the collective is live across the host's
  // callbacks (sum may reach a host that calls back into lfd).
  std::vector<double> red(ns + n);
  for (size_t i = 0; i < ns; ++i) red[i] = scalars[i];
  for (size_t i = 0; i < n; ++i) red[ns + i] = values[i];
  sum(red.data(), red.size(), what);
  const double inv = 1.0 / size();
  for (size_t i = 0; i < ns; ++i) scalars[i] = red[i] * inv;
  for (size_t i = 0; i < n; ++i) values[i] = static_cast<float>(red[ns + i] * inv);
}

void Collective::sum_agreed(std::vector<double>& values, std::exception_ptr local,
                            const char* stage) const {
  sum_agreed_impl(*this, values, local, stage);
}

void Collective::sum_agreed(std::vector<float>& values, std::exception_ptr local,
                            const char* stage) const {
  sum_agreed_impl(*this, values, local, stage);
}

void Collective::agree(std::exception_ptr local, const char* stage) const {
  std::vector<float> none;
  sum_agreed(none, local, stage);
}

void Collective::check_hash(uint64_t h, const char* what, std::exception_ptr local) const {
  if (!distributed()) {
    if (local) std::rethrow_exception(local);
    return;
  }
  uint64_t h0 = h;
  try {
    broadcast(&h0, sizeof h0, 0, what);
  } catch (...) {
    if (local) std::rethrow_exception(local);
    throw;
  }
  std::vector<double> differs(size(), 0.0);
  differs[rank()] = h0 != h ? 1.0 : 0.0;
  sum_agreed(differs, local, what);
  std::string ranks;
  for (uint32_t r = 0; r < size(); ++r)
    if (differs[r] != 0.0) ranks += (ranks.empty() ? "" : ", ") + std::to_string(r);
  if (!ranks.empty())
    fail(LFD_E_STATE,
         "replicas diverged: %s on rank(s) %s differ from rank 0's (checksum %016llx on rank %u, "
         "%016llx on rank 0); every rank must run the same build, config and calls",
         what, ranks.c_str(), static_cast<unsigned long long>(h), rank(),
         static_cast<unsigned long long>(h0));
}

void Collective::check_identical(const float* values, size_t n, const char* what,
                                 std::exception_ptr local) const {
  check_hash(distributed() ? fnv1a(values, n * sizeof(float)) : 0, what, local);
}

void Collective::check_identical(const double* values, size_t n, const char* what,
                                 std::exception_ptr local) const {
  check_hash(distributed() ? fnv1a(values, n * sizeof(double)) : 0, what, local);
}

void Collective::check_identical(const std::string& bytes, const char* what,
                                 std::exception_ptr local) const {
  check_hash(distributed() ? fnv1a(bytes.data(), bytes.size()) : 0, what, local);
}

void Collective::broadcast_from_root(float* values, size_t n, const char* what) const {
  if (!distributed()) return;
  // The same count everywhere first (another env or dataset gives other
  // shapes): a broadcast of different sizes would not fail cleanly.
  uint64_t n0 = n;
  broadcast(&n0, sizeof n0, 0, what);
  std::exception_ptr err;
  if (n0 != n) {
    try {
      fail(LFD_E_STATE,
           "replicas diverged: %s have %zu values on rank %u and %llu on rank 0 (every rank needs "
           "the same env and demonstrations)",
           what, n, rank(), static_cast<unsigned long long>(n0));
    } catch (...) {
      err = std::current_exception();
    }
  }
  agree(err, what);
  broadcast(values, n * sizeof(float), 0, what);
}

void Collective::broadcast_from_root(std::vector<double>& values, const char* what) const {
  if (!distributed()) return;
  uint64_t n = values.size();
  broadcast(&n, sizeof n, 0, what);
  values.resize(static_cast<size_t>(n));
  broadcast(values.data(), values.size() * sizeof(double), 0, what);
}

std::shared_ptr<const Collective> single_process_collective() {
  static const std::shared_ptr<const Collective> one = std::make_shared<Collective>();
  return one;
}

uint64_t rank_seed(uint64_t seed, uint32_t rank) {
  if (rank == 0) return seed;
  uint64_t x = seed ^ (0xA0761D6478BD642Full * rank);
  return splitmix64(x);
}

}  // namespace lfd
