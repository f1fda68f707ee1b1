// A host's own collective for tests: N replicas as N threads of one process
// sharing memory, behind lfd_collective (lfd.h). The sums add the ranks'
// values in rank order on rank 0 and hand everyone rank 0's result, as
// liblfd_mpi's reduce-then-broadcast does, so two threads give the same bits
// as two MPI ranks. Every wait gives up after `timeout_s` (the group is then
// broken and every later call fails): a protocol bug fails a test, it does
// not hang it.
#ifndef LFD_TESTS_MPI_THREAD_COLLECTIVE_H_
#define LFD_TESTS_MPI_THREAD_COLLECTIVE_H_

#ifndef LFD_EXPERIMENTAL_API
#define LFD_EXPERIMENTAL_API
#endif
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <vector>

#include "lfd/lfd.h"

namespace lfd_test {

class ThreadCollective {
 public:
  explicit ThreadCollective(uint32_t size, double timeout_s = 60.0)
      : size_(size), timeout_(timeout_s), ptrs_(size, nullptr), slots_(size) {
    for (uint32_t r = 0; r < size; ++r) slots_[r] = {this, r};
  }
  ThreadCollective(const ThreadCollective&) = delete;
  ThreadCollective& operator=(const ThreadCollective&) = delete;

  // Rank r's struct (valid while this object lives).
  lfd_collective collective(uint32_t rank) {
    lfd_collective c = LFD_COLLECTIVE_INIT;
    c.rank = rank;
    c.size = size_;
    c.user = &slots_[rank];
    c.allreduce_sum_f32 = [](float* v, size_t n, void* u) { return sum(v, n, u); };
    c.allreduce_sum_f64 = [](double* v, size_t n, void* u) { return sum(v, n, u); };
    c.broadcast = [](void* b, size_t n, uint32_t root, void* u) {
      Slot* s = static_cast<Slot*>(u);
      ThreadCollective* g = s->group;
      g->ptrs_[s->rank] = b;
      if (!g->arrive()) return timed_out();
      if (s->rank != root) std::memcpy(b, g->ptrs_[root], n);
      return g->arrive() ? LFD_OK : timed_out();
    };
    c.barrier = [](void* u) {
      return static_cast<Slot*>(u)->group->arrive() ? LFD_OK : timed_out();
    };
    return c;
  }
  // Operations run so far (every rank's calls counted once per rank).
  uint64_t calls() const { return calls_; }

 private:
  struct Slot {
    ThreadCollective* group;
    uint32_t rank;
  };

  static lfd_status timed_out() {
    lfd_set_error(LFD_E_CALLBACK, "thread collective: a peer did not arrive in time");
    return LFD_E_CALLBACK;
  }

  template <typename T>
  static lfd_status sum(T* v, size_t n, void* u) {
    Slot* s = static_cast<Slot*>(u);
    ThreadCollective* g = s->group;
    g->ptrs_[s->rank] = v;
    if (!g->arrive()) return timed_out();
    if (s->rank == 0) {
      g->scratch_.resize(n * sizeof(T));
      T* out = reinterpret_cast<T*>(g->scratch_.data());
      for (size_t i = 0; i < n; ++i) {
        T acc = static_cast<T*>(g->ptrs_[0])[i];
        for (uint32_t r = 1; r < g->size_; ++r) acc += static_cast<T*>(g->ptrs_[r])[i];
        out[i] = acc;
      }
    }
    if (!g->arrive()) return timed_out();
    std::memcpy(v, g->scratch_.data(), n * sizeof(T));
    return g->arrive() ? LFD_OK : timed_out();
  }

  // A barrier of all ranks; false once any wait timed out.
  bool arrive() {
    std::unique_lock<std::mutex> lock(m_);
    if (broken_) return false;
    ++calls_;
    const uint64_t gen = gen_;
    if (++count_ == size_) {
      count_ = 0;
      ++gen_;
      cv_.notify_all();
      return true;
    }
    const bool ok = cv_.wait_for(lock, std::chrono::duration<double>(timeout_),
                                 [&] { return gen_ != gen || broken_; });
    if (!ok || broken_) {
      broken_ = true;
      cv_.notify_all();
      return false;
    }
    return true;
  }

  const uint32_t size_;
  const double timeout_;
  std::vector<void*> ptrs_;
  std::vector<Slot> slots_;
  std::vector<unsigned char> scratch_;
  std::mutex m_;
  std::condition_variable cv_;
  uint32_t count_ = 0;
  uint64_t gen_ = 0, calls_ = 0;
  bool broken_ = false;
};

}  // namespace lfd_test

#endif  // LFD_TESTS_MPI_THREAD_COLLECTIVE_H_
