// liblfd_mpi: an lfd_collective over MPI_COMM_WORLD (include/lfd/lfd_mpi.h).
// A host of the public API like the adapters: lfd.h's types, lfd_set_error
// for messages, and MPI.
#define LFD_EXPERIMENTAL_API
#include "lfd/lfd_mpi.h"

#include <mpi.h>

#include <climits>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>

namespace lfd_mpi {
namespace {

struct World {
  bool active = false;        // comm is ours
  bool initialized_by_us = false;
  MPI_Comm comm = MPI_COMM_NULL;
  int rank = 0, size = 1;
};
World g_world;

// The largest element count one MPI call takes (its count is an int).
constexpr size_t kChunk = static_cast<size_t>(INT_MAX) / 2;

lfd_status mpi_failed(const char* call, int code) {
  char text[MPI_MAX_ERROR_STRING] = {0};
  int len = 0;
  if (MPI_Error_string(code, text, &len) != MPI_SUCCESS) std::snprintf(text, sizeof text, "?");
  const std::string msg = std::string(call) + " failed on MPI rank " +
                          std::to_string(g_world.rank) + " of " + std::to_string(g_world.size) +
                          ": " + text;
  lfd_set_error(LFD_E_CALLBACK, msg.c_str());
  return LFD_E_CALLBACK;
}

// Sum to rank 0, then broadcast: every rank gets rank 0's bits (an
// MPI_Allreduce may combine in a different order on different ranks).
template <typename T>
lfd_status sum(T* values, size_t n, MPI_Datatype type) {
  World& w = g_world;
  for (size_t at = 0; at < n; at += kChunk) {
    const int count = static_cast<int>(n - at < kChunk ? n - at : kChunk);
    T* p = values + at;
    int rc = w.rank == 0 ? MPI_Reduce(MPI_IN_PLACE, p, count, type, MPI_SUM, 0, w.comm)
                         : MPI_Reduce(p, nullptr, count, type, MPI_SUM, 0, w.comm);
    if (rc != MPI_SUCCESS) return mpi_failed("MPI_Reduce", rc);
    rc = MPI_Bcast(p, count, type, 0, w.comm);
    if (rc != MPI_SUCCESS) return mpi_failed("MPI_Bcast", rc);
  }
  return LFD_OK;
}

lfd_status sum_f32(float* values, size_t n, void*) { return sum(values, n, MPI_FLOAT); }
lfd_status sum_f64(double* values, size_t n, void*) { return sum(values, n, MPI_DOUBLE); }

lfd_status broadcast(void* bytes, size_t n, uint32_t root, void*) {
  World& w = g_world;
  if (root >= static_cast<uint32_t>(w.size)) {
    lfd_set_error(LFD_E_INVALID_ARGUMENT, "MPI broadcast: root is not a rank");
    return LFD_E_INVALID_ARGUMENT;
  }
  unsigned char* b = static_cast<unsigned char*>(bytes);
  for (size_t at = 0; at < n; at += kChunk) {
    const int count = static_cast<int>(n - at < kChunk ? n - at : kChunk);
    const int rc = MPI_Bcast(b + at, count, MPI_BYTE, static_cast<int>(root), w.comm);
    if (rc != MPI_SUCCESS) return mpi_failed("MPI_Bcast", rc);
  }
  return LFD_OK;
}

lfd_status barrier(void*) {
  const int rc = MPI_Barrier(g_world.comm);
  return rc == MPI_SUCCESS ? LFD_OK : mpi_failed("MPI_Barrier", rc);
}

lfd_status start() {
  World& w = g_world;
  if (w.active) return LFD_OK;
  int init = 0, fin = 0;
  MPI_Finalized(&fin);
  if (fin) {
    lfd_set_error(LFD_E_STATE, "lfd_mpi_collective_world: MPI has been finalized");
    return LFD_E_STATE;
  }
  MPI_Initialized(&init);
  if (!init) {
    int provided = 0;
    const int rc = MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    if (rc != MPI_SUCCESS) return mpi_failed("MPI_Init_thread", rc);
    w.initialized_by_us = true;
  }
  // Failures return (MPI's default handler aborts the whole job).
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  int rc = MPI_Comm_dup(MPI_COMM_WORLD, &w.comm);
  if (rc != MPI_SUCCESS) return mpi_failed("MPI_Comm_dup", rc);
  MPI_Comm_set_errhandler(w.comm, MPI_ERRORS_RETURN);
  if ((rc = MPI_Comm_rank(w.comm, &w.rank)) != MPI_SUCCESS) return mpi_failed("MPI_Comm_rank", rc);
  if ((rc = MPI_Comm_size(w.comm, &w.size)) != MPI_SUCCESS) return mpi_failed("MPI_Comm_size", rc);
  w.active = true;
  return LFD_OK;
}

}  // namespace
}  // namespace lfd_mpi

extern "C" {

LFD_API lfd_status lfd_mpi_collective_world(lfd_collective* out) {
  using namespace lfd_mpi;
  constexpr size_t need = offsetof(lfd_collective, barrier) + sizeof(void*);
  if (out == nullptr || out->struct_size < need) {
    lfd_set_error(LFD_E_INVALID_ARGUMENT,
                  "lfd_mpi_collective_world: 'out' is NULL or its struct_size is below "
                  "sizeof(lfd_collective) (use LFD_COLLECTIVE_INIT)");
    return LFD_E_INVALID_ARGUMENT;
  }
  const lfd_status st = start();
  if (st != LFD_OK) return st;
  const uint32_t size = out->struct_size;
  std::memset(out, 0, need);
  out->struct_size = size;
  out->rank = static_cast<uint32_t>(g_world.rank);
  out->size = static_cast<uint32_t>(g_world.size);
  out->user = &g_world;
  out->allreduce_sum_f32 = sum_f32;
  out->allreduce_sum_f64 = sum_f64;
  out->broadcast = broadcast;
  out->barrier = barrier;
  return LFD_OK;
}

LFD_API lfd_status lfd_mpi_finalize(void) {
  using namespace lfd_mpi;
  World& w = g_world;
  if (!w.active) return LFD_OK;
  int rc = MPI_Comm_free(&w.comm);
  w.active = false;
  if (rc != MPI_SUCCESS) return mpi_failed("MPI_Comm_free", rc);
  if (w.initialized_by_us) {
    w.initialized_by_us = false;
    rc = MPI_Finalize();
    if (rc != MPI_SUCCESS) return mpi_failed("MPI_Finalize", rc);
  }
  return LFD_OK;
}

}  // extern "C"
