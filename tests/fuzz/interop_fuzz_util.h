// Shared by the interop fuzz targets: a reader may throw only
// lfd_interop::Failure, and what it accepts must be a consistent Data.
#ifndef LFD_TESTS_FUZZ_INTEROP_FUZZ_UTIL_H_
#define LFD_TESTS_FUZZ_INTEROP_FUZZ_UTIL_H_

#include "data.h"

namespace lfd_interop {
namespace fuzz {

inline void check(bool ok) {
  if (!ok) __builtin_trap();
}

inline void check_consistent(const Data& d) {
  check(d.obs_dim > 0 && d.act_dim > 0);
  for (const Episode& e : d.episodes) {
    check(e.obs.size() == (e.steps() + 1) * d.obs_dim);
    check(e.act.size() == e.steps() * d.act_dim);
  }
  for (const Field& f : d.fields) check(f.size > 0);
}

}  // namespace fuzz
}  // namespace lfd_interop

#endif  // LFD_TESTS_FUZZ_INTEROP_FUZZ_UTIL_H_
