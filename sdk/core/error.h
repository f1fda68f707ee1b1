// Internal error type: code throws lfd::Error; the C boundary turns it into a
// status and a last-error message.
#ifndef LFD_SDK_CORE_ERROR_H_
#define LFD_SDK_CORE_ERROR_H_

#include <cstddef>
#include <stdexcept>
#include <string>

#include "lfd/lfd.h"

namespace lfd {

class Error : public std::runtime_error {
 public:
  Error(lfd_status code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  lfd_status code() const { return code_; }

 private:
  lfd_status code_;
};

// printf-style formatting into a std::string.
std::string strformat(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// Throws Error(code, formatted message).
[[noreturn]] void fail(lfd_status code, const char* fmt, ...)
    __attribute__((format(printf, 2, 3)));

// True when all n values are finite.
bool all_finite(const float* values, size_t n);
bool all_finite(const double* values, size_t n);

// Throws LFD_E_NUMERIC naming `what` and the first bad index when a value is
// NaN or infinite.
void require_finite(const float* values, size_t n, const char* what);

}  // namespace lfd

#endif  // LFD_SDK_CORE_ERROR_H_
