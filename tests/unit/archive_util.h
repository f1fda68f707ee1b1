// Test helpers: a component's state (anything with describe(StateArchive&))
// saved into, or loaded from, a LearnerState under a prefix.
#ifndef LFD_TESTS_UNIT_ARCHIVE_UTIL_H_
#define LFD_TESTS_UNIT_ARCHIVE_UTIL_H_

#include <string>

#include "data/state_archive.h"

namespace lfd::testing {

// Components whose describe takes a prefix of their own (describe(ar, prefix)).
template <class T>
auto describe_into(T& c, StateArchive& a, int) -> decltype(c.describe(a, std::string()), void()) {
  c.describe(a, std::string());
}
template <class T>
void describe_into(T& c, StateArchive& a, long) {
  c.describe(a);
}

template <class T>
void save_described(T& component, LearnerState* st, const std::string& prefix) {
  StateArchive ar = StateArchive::saving(st);
  ar.nested(prefix, [&](StateArchive& a) { describe_into(component, a, 0); });
}

// Loads without the root's finish() (other entries may be present).
template <class T>
void load_described(T& component, const LearnerState& st, const std::string& prefix) {
  StateArchive ar = StateArchive::loading(st, "test");
  ar.nested(prefix, [&](StateArchive& a) { describe_into(component, a, 0); });
}

}  // namespace lfd::testing

#endif  // LFD_TESTS_UNIT_ARCHIVE_UTIL_H_
