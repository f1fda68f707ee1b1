// Errors inside an adapter library. Adapters use only the public headers, so
// they carry their own small exception type; adapter_glue.h turns it into an
// lfd_status plus a message for lfd_last_error() at every exported call and
// every env callback.
#ifndef LFD_ADAPTERS_COMMON_ADAPTER_ERROR_H_
#define LFD_ADAPTERS_COMMON_ADAPTER_ERROR_H_

#include <stdexcept>
#include <string>

#include "lfd/lfd.h"

namespace lfd_adapter {

class AdapterError : public std::runtime_error {
 public:
  AdapterError(lfd_status code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  lfd_status code() const { return code_; }

 private:
  lfd_status code_;
};

// printf-style formatting into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// Throws AdapterError(code, formatted message).
[[noreturn]] void raise(lfd_status code, const char* fmt, ...)
    __attribute__((format(printf, 2, 3)));

}  // namespace lfd_adapter

#endif  // LFD_ADAPTERS_COMMON_ADAPTER_ERROR_H_
