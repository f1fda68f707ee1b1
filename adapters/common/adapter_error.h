// Errors inside an adapter library. Adapters use only the public headers, so
// their exception type is the C++ face's (lfd.hpp), which is also what a
// failed liblfd call throws through lfd::cpp::check; the adapter glue turns
// it into an lfd_status plus a message for lfd_last_error() at every exported
// call and every env callback.
#ifndef LFD_ADAPTERS_COMMON_ADAPTER_ERROR_H_
#define LFD_ADAPTERS_COMMON_ADAPTER_ERROR_H_

#include <stdexcept>
#include <string>

#include "lfd/lfd.hpp"

namespace lfd_adapter {

using AdapterError = lfd::cpp::Error;
using lfd::cpp::check;

// printf-style formatting into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// Throws AdapterError(code, formatted message).
[[noreturn]] void raise(lfd_status code, const char* fmt, ...)
    __attribute__((format(printf, 2, 3)));

}  // namespace lfd_adapter

#endif  // LFD_ADAPTERS_COMMON_ADAPTER_ERROR_H_
