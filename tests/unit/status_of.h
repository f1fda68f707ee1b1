// The lfd status a statement throws (LFD_OK when it returns), with its
// message: for unit tests that compare error codes of internal calls.
#ifndef LFD_TESTS_UNIT_STATUS_OF_H_
#define LFD_TESTS_UNIT_STATUS_OF_H_

#include <functional>
#include <string>

#include "core/error.h"

namespace lfd::testing {

inline lfd_status code_of(const std::function<void()>& f, std::string* msg = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (msg) *msg = e.what();
    return e.code();
  }
  return LFD_OK;
}

}  // namespace lfd::testing

#endif  // LFD_TESTS_UNIT_STATUS_OF_H_
