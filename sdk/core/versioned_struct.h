// The structs of the C API grow by appending fields: each begins with
// `uint32_t struct_size`, which says how much of it the caller's header knew.
// These helpers read and write them so that a caller built against any
// version since 1.0 works with this library and the next.
#ifndef LFD_SDK_CORE_VERSIONED_STRUCT_H_
#define LFD_SDK_CORE_VERSIONED_STRUCT_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/error.h"

namespace lfd {

// An input struct: the caller's fields over `defaults` (fields appended after
// the caller's version keep their defaults; fields of a newer caller that this
// library does not know are ignored). LFD_E_INVALID_ARGUMENT when struct_size
// is below `min_size`, the struct's size in the version that introduced it.
template <typename T>
T read_versioned(const T& in, size_t min_size, T defaults, const char* name) {
  if (in.struct_size < min_size)
    fail(LFD_E_INVALID_ARGUMENT,
         "%s->struct_size is %u; expected at least %zu (set it to sizeof the struct, or use "
         "its *_INIT macro)",
         name, in.struct_size, min_size);
  std::memcpy(static_cast<void*>(&defaults), &in, std::min<size_t>(in.struct_size, sizeof(T)));
  return defaults;
}

// An output struct: writes min(caller's struct_size, sizeof(T)) bytes of
// `value`, leaving the caller's bytes past them untouched, and sets
// struct_size to the bytes written.
template <typename T>
void write_versioned(T* out, T value) {
  const size_t n = std::min<size_t>(out->struct_size, sizeof(T));
  value.struct_size = static_cast<uint32_t>(n);
  std::memcpy(static_cast<void*>(out), &value, n);
}

// lfd_*_options_init: `size` bytes of *out hold the defaults (bytes past this
// library's sizeof(T), from a newer header, are zeroed) and struct_size = size.
template <typename T>
void init_versioned(T* out, size_t size, const T& defaults, size_t min_size, const char* name) {
  if (out == nullptr) fail(LFD_E_INVALID_ARGUMENT, "argument '%s' is NULL", name);
  if (size < min_size || size > UINT32_MAX)
    fail(LFD_E_INVALID_ARGUMENT, "size is %zu; expected sizeof the struct (at least %zu)", size,
         min_size);
  std::memset(static_cast<void*>(out), 0, size);
  std::memcpy(static_cast<void*>(out), &defaults, std::min(size, sizeof(T)));
  out->struct_size = static_cast<uint32_t>(size);
}

}  // namespace lfd

#endif  // LFD_SDK_CORE_VERSIONED_STRUCT_H_
