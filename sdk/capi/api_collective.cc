// lfd_learner_set_collective (experimental): a host's lfd_collective
// callbacks as the core's Collective (core/collective.h).
#define LFD_EXPERIMENTAL_API
#include <cstddef>
#include <cstring>
#include <memory>
#include <string>

#include "capi/objects.h"
#include "core/collective.h"
#include "core/thread_error.h"

using namespace lfd;
using namespace lfd::capi;

namespace {

// The 1.3 layout's size: every field up to barrier.
constexpr size_t kCollectiveV1Size = offsetof(lfd_collective, barrier) + sizeof(void*);

class CallbackCollective : public Collective {
 public:
  explicit CallbackCollective(const lfd_collective& c) : c_(c) {}
  uint32_t rank() const override { return c_.rank; }
  uint32_t size() const override { return c_.size; }
  void sum(float* v, size_t n, const char* what) const override {
    check("allreduce_sum_f32", what, [&] { return c_.allreduce_sum_f32(v, n, c_.user); });
  }
  void sum(double* v, size_t n, const char* what) const override {
    check("allreduce_sum_f64", what, [&] { return c_.allreduce_sum_f64(v, n, c_.user); });
  }
  void broadcast(void* bytes, size_t n, uint32_t root, const char* what) const override {
    check("broadcast", what, [&] { return c_.broadcast(bytes, n, root, c_.user); });
  }
  void barrier(const char* what) const override {
    check("barrier", what, [&] { return c_.barrier(c_.user); });
  }

 private:
  // A non-zero return (or a C++ exception, which a C callback must not
  // throw) is LFD_E_CALLBACK naming the operation, its use and the rank,
  // with the message the callback left through lfd_set_error.
  template <typename F>
  void check(const char* op, const char* what, F&& call) const {
    clear_thread_error();
    lfd_status rc;
    try {
      rc = call();
    } catch (...) {
      fail(LFD_E_CALLBACK,
           "collective callback '%s' (%s, rank %u of %u) threw a C++ exception; callbacks must "
           "return a non-zero status instead",
           op, what, c_.rank, c_.size);
    }
    if (rc == LFD_OK) return;
    const std::string reason = thread_error();
    fail(LFD_E_CALLBACK, "collective callback '%s' (%s, rank %u of %u) returned %d%s%s", op, what,
         c_.rank, c_.size, static_cast<int>(rc), reason.empty() ? "" : ": ", reason.c_str());
  }

  lfd_collective c_;
};

std::shared_ptr<const Collective> collective_from(const lfd_collective* c) {
  if (!c) return nullptr;
  if (c->struct_size < kCollectiveV1Size)
    fail(LFD_E_INVALID_ARGUMENT,
         "argument 'collective' has struct_size %u; set it to sizeof(lfd_collective) = %zu (use "
         "LFD_COLLECTIVE_INIT)",
         c->struct_size, kCollectiveV1Size);
  if (c->size == 0 || c->size > LFD_COLLECTIVE_MAX_SIZE)
    fail(LFD_E_INVALID_ARGUMENT, "collective size is %u; expected 1..%u", c->size,
         static_cast<unsigned>(LFD_COLLECTIVE_MAX_SIZE));
  if (c->rank >= c->size)
    fail(LFD_E_INVALID_ARGUMENT, "collective rank is %u; expected 0..%u (below size %u)", c->rank,
         c->size - 1, c->size);
  if (c->reserved != 0)
    fail(LFD_E_INVALID_ARGUMENT, "collective field 'reserved' is %u; expected 0", c->reserved);
  if (c->size == 1) return nullptr;  // one process: nothing to call
  const struct {
    const char* name;
    bool set;
  } cbs[] = {{"allreduce_sum_f32", c->allreduce_sum_f32 != nullptr},
             {"allreduce_sum_f64", c->allreduce_sum_f64 != nullptr},
             {"broadcast", c->broadcast != nullptr},
             {"barrier", c->barrier != nullptr}};
  for (const auto& cb : cbs)
    if (!cb.set)
      fail(LFD_E_INVALID_ARGUMENT, "collective callback '%s' is NULL; every callback is needed "
           "with size %u", cb.name, c->size);
  lfd_collective copy{};
  std::memcpy(&copy, c, kCollectiveV1Size);
  copy.struct_size = sizeof copy;
  return std::make_shared<CallbackCollective>(copy);
}

}  // namespace

extern "C" {

LFD_API lfd_status lfd_learner_set_collective(lfd_learner* learner,
                                              const lfd_collective* collective) {
  return guard("lfd_learner_set_collective", [&] {
    auto h = lookup<LearnerObject>(learner, Kind::kLearner, Access::kExclusive, "learner");
    h->learner->set_collective(collective_from(collective));
  });
}

}  // extern "C"
