// The extern "C" boundary: every exported body runs inside guard(), which
// turns any C++ exception into a status and a thread-local message, and
// clears the message on success.
#ifndef LFD_SDK_CAPI_BOUNDARY_H_
#define LFD_SDK_CAPI_BOUNDARY_H_

#include <cstddef>
#include <cstring>
#include <iterator>
#include <new>
#include <string>
#include <vector>

#include "capi/handle_registry.h"
#include "core/error.h"
#include "core/space.h"
#include "lfd/lfd.h"

namespace lfd::capi {

// Records a failure for lfd_last_error() on this thread; returns code.
lfd_status set_error(lfd_status code, const char* message) noexcept;
void clear_error() noexcept;
// Logs through the host's callback, if any.
void log(int32_t level, const std::string& message) noexcept;

template <typename F>
lfd_status guard(const char* fn, F&& body) noexcept {
  try {
    clear_error();
    body();
    return LFD_OK;
  } catch (const Error& e) {
    std::string msg;
    try {
      msg = std::string(fn) + ": " + e.what();
    } catch (...) {
      return set_error(e.code(), e.what());
    }
    return set_error(e.code(), msg.c_str());
  } catch (const std::bad_alloc&) {
    return set_error(LFD_E_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return set_error(LFD_E_INTERNAL, e.what());
  } catch (...) {
    return set_error(LFD_E_INTERNAL, "unknown internal error");
  }
}

// Throws LFD_E_INVALID_ARGUMENT when p is NULL.
inline void require_arg(const void* p, const char* name) {
  if (!p) fail(LFD_E_INVALID_ARGUMENT, "argument '%s' is NULL", name);
}

// Checks an output struct's struct_size against the v1 size.
inline void require_struct(const void* p, uint32_t struct_size, size_t v1_size,
                           const char* name) {
  require_arg(p, name);
  if (struct_size < v1_size)
    fail(LFD_E_INVALID_ARGUMENT,
         "argument '%s' has struct_size %u; set it to sizeof(the struct) = %zu (use the *_INIT "
         "macro)",
         name, struct_size, v1_size);
}

// Copies `s` into a caller buffer per the lfd_config_get convention.
void copy_string_out(const std::string& s, char* buf, size_t capacity, size_t* length_out);

// Writes the index-th field per lfd_env_field / lfd_dataset_field (outputs may
// be NULL); `owner` ("env 'x'", "the dataset") names the holder in the error.
void copy_field_out(const std::vector<ObsField>& fields, uint32_t index, const std::string& owner,
                    char* name_out, uint32_t* offset_out, uint32_t* size_out);

// The index-th key of a map (LFD_E_NOT_FOUND past the end).
template <typename Map>
const std::string& nth_key(const Map& m, uint32_t index) {
  if (index >= m.size()) fail(LFD_E_NOT_FOUND, "index %u is past the last of %zu keys", index, m.size());
  auto it = m.begin();
  std::advance(it, index);
  return it->first;
}

// Typed lookups of handles.
template <typename T>
struct Handle {
  Lease lease;
  T* get() const { return static_cast<T*>(lease.get()); }
  T* operator->() const { return get(); }
  T& operator*() const { return *get(); }
};

template <typename T>
Handle<T> lookup(const void* h, Kind kind, Access access, const char* arg) {
  return Handle<T>{acquire(reinterpret_cast<uintptr_t>(h), kind, access, arg)};
}

template <typename T>
uintptr_t register_typed(Kind kind, T* obj) {
  return register_object(kind, obj, [](void* p) { delete static_cast<T*>(p); });
}

}  // namespace lfd::capi

#endif  // LFD_SDK_CAPI_BOUNDARY_H_
