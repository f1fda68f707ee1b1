// The collective operations of a data-parallel job (docs/scaleout.md), as
// the learners see them: rank, size, in-place sums, broadcast, barrier. The
// default is one process (every operation a no-op); the C boundary wraps a
// host's lfd_collective callbacks (capi/api_collective.cc), so the core
// never links an MPI. On top of the four operations, the helpers every
// replicated learner uses: gradient averaging, agreement on failures (a
// rank that fails makes every rank fail at the same collective, never
// leaves them waiting) and the parameter checksum.
#ifndef LFD_SDK_CORE_COLLECTIVE_H_
#define LFD_SDK_CORE_COLLECTIVE_H_

#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <vector>

namespace lfd {

class Collective {
 public:
  virtual ~Collective() = default;
  virtual uint32_t rank() const { return 0; }
  virtual uint32_t size() const { return 1; }
  bool distributed() const { return size() > 1; }

  // values[0..n) <- their sum over the ranks, the same bits on every rank.
  // `what` names the use in messages ("ppo gradients"). Throws the
  // operation's failure (LFD_E_CALLBACK naming it).
  virtual void sum(float* values, size_t n, const char* what) const;
  virtual void sum(double* values, size_t n, const char* what) const;
  // bytes[0..n) of rank `root` onto every rank.
  virtual void broadcast(void* bytes, size_t n, uint32_t root, const char* what) const;
  virtual void barrier(const char* what) const;
  // In place, the mean over the ranks of scalars[0..ns) and values[0..n)
  // (floats, summed as doubles): one sum for both, then 1 / size().
  void mean(float* values, size_t n, double* scalars, size_t ns, const char* what) const;

  // Sums values over the ranks together with each rank's outcome `local`
  // (null: it succeeded) of the work before. When any rank failed, every
  // rank throws: a failed rank its own error, the others an Error with the
  // lowest failed rank's status naming that rank and `stage`. The sum is
  // then not meaningful. Single process: rethrows `local`, if any.
  void sum_agreed(std::vector<double>& values, std::exception_ptr local, const char* stage) const;
  void sum_agreed(std::vector<float>& values, std::exception_ptr local, const char* stage) const;
  // sum_agreed without values.
  void agree(std::exception_ptr local, const char* stage) const;
  // Runs f on every rank and agrees on its outcome.
  template <typename F>
  void agreed(const char* stage, F&& f) const {
    std::exception_ptr err;
    try {
      f();
    } catch (...) {
      err = std::current_exception();
    }
    agree(err, stage);
  }
  // The parameter checksum: a 64-bit hash of values[0..n) (their bits) on
  // every rank against rank 0's, with the agreement on `local`. A rank whose
  // hash differs makes every rank throw LFD_E_STATE ("replicas diverged",
  // naming `what` and the ranks). Single process: rethrows `local`.
  void check_identical(const float* values, size_t n, const char* what,
                       std::exception_ptr local = nullptr) const;
  void check_identical(const double* values, size_t n, const char* what,
                       std::exception_ptr local = nullptr) const;
  void check_identical(const std::string& bytes, const char* what,
                       std::exception_ptr local = nullptr) const;
  // values <- rank 0's values (a start from the same parameters).
  void broadcast_from_root(float* values, size_t n, const char* what) const;
  void broadcast_from_root(std::vector<double>& values, const char* what) const;

 private:
  void check_hash(uint64_t h, const char* what, std::exception_ptr local) const;
};

// The shared single-process collective.
std::shared_ptr<const Collective> single_process_collective();

// Seed of rank `rank`'s own random streams: `seed` itself on rank 0 (a
// one-rank job draws what a single process draws), mixed with the rank on
// the others.
uint64_t rank_seed(uint64_t seed, uint32_t rank);

}  // namespace lfd

#endif  // LFD_SDK_CORE_COLLECTIVE_H_
