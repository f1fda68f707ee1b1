// The extern "C" boundary: every exported body runs inside guard(), which
// turns any C++ exception into a status and a thread-local message, and
// clears the message on success.
#ifndef LFD_SDK_CAPI_BOUNDARY_H_
#define LFD_SDK_CAPI_BOUNDARY_H_

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <iterator>
#include <new>
#include <string>
#include <vector>

#include "capi/handle_registry.h"
#include "core/error.h"
#include "core/space.h"
#include "core/versioned_struct.h"
#include "lfd/lfd.h"

namespace lfd::capi {

// Records a failure for lfd_last_error() on this thread; returns code.
lfd_status set_error(lfd_status code, const char* message) noexcept;
// The same with the message "fn: message", formatted without allocating.
lfd_status set_error_in(const char* fn, lfd_status code, const char* message) noexcept;
void clear_error() noexcept;
// Logs through the host's callback, if any.
void log(int32_t level, const std::string& message) noexcept;
// The state behind lfd_last_error and lfd_set_log_callback.
const char* last_error() noexcept;
lfd_status set_log_callback(lfd_log_fn fn, int32_t max_level, void* user) noexcept;

template <typename F>
lfd_status guard(const char* fn, F&& body) noexcept {
  // The message is cleared before the body (so that a callback's
  // lfd_set_error is the only one the callback env can quote) and again after
  // a success: calls the body made from inside a host callback may have left
  // theirs, and lfd_last_error() describes this call's outcome only.
  try {
    clear_error();
    body();
    clear_error();
    return LFD_OK;
  } catch (const Error& e) {
    clear_error();
    if (e.code() == LFD_LIST_END) return LFD_LIST_END;  // not an error: no message
    return set_error_in(fn, e.code(), e.what());
  } catch (const std::bad_alloc&) {
    return set_error_in(fn, LFD_E_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return set_error_in(fn, LFD_E_INTERNAL, e.what());
  } catch (...) {
    return set_error_in(fn, LFD_E_INTERNAL, "unknown internal error");
  }
}

// Throws LFD_E_INVALID_ARGUMENT when p is NULL.
inline void require_arg(const void* p, const char* name) {
  if (!p) fail(LFD_E_INVALID_ARGUMENT, "argument '%s' is NULL", name);
}

// Checks an input struct's struct_size against its 1.0 size.
inline void require_struct(const void* p, uint32_t struct_size, size_t v1_size,
                           const char* name) {
  require_arg(p, name);
  if (struct_size < v1_size)
    fail(LFD_E_INVALID_ARGUMENT,
         "argument '%s' has struct_size %u; set it to sizeof(the struct) = %zu (use the *_INIT "
         "macro)",
         name, struct_size, v1_size);
}

// Output structs grow by appending fields. Each one's size at 1.0 (its last
// 1.0 field's end): every caller since 1.0 passes at least this much.
// (inline: without it each explicit specialization is a definition in every
// file that includes this header, which a static link of several such files
// refuses.)
template <typename T>
inline constexpr size_t kOutStructV1Size = 0;
#define LFD_OUT_STRUCT_V1(T, last) \
  template <>                      \
  inline constexpr size_t kOutStructV1Size<T> =                                                  \
      offsetof(T, last) + sizeof(static_cast<T*>(nullptr)->last)
LFD_OUT_STRUCT_V1(struct lfd_dataset_info, success_rate);
LFD_OUT_STRUCT_V1(lfd_level_info, mean_length);
LFD_OUT_STRUCT_V1(lfd_episode_info, episode_return);
LFD_OUT_STRUCT_V1(struct lfd_env_info, name);
LFD_OUT_STRUCT_V1(lfd_train_report, elapsed_seconds);
LFD_OUT_STRUCT_V1(struct lfd_policy_info, algorithm);
LFD_OUT_STRUCT_V1(lfd_eval_result, mean_length);
#ifdef LFD_EXPERIMENTAL_API
LFD_OUT_STRUCT_V1(lfd_boost_result, rejected);
#endif
#undef LFD_OUT_STRUCT_V1

// Checks an output struct before the work: not NULL, and struct_size at
// least the 1.0 size (a larger size, from a newer header, is fine).
template <typename T>
void require_out(const T* out, const char* name) {
  static_assert(kOutStructV1Size<T> > 0, "list the struct in boundary.h");
  require_arg(out, name);
  require_struct(out, out->struct_size, kOutStructV1Size<T>, name);
}

// Writes an output struct checked by require_out (see write_versioned).
template <typename T>
void write_out(T* out, T value) {
  static_assert(kOutStructV1Size<T> > 0, "list the struct in boundary.h");
  write_versioned(out, value);
}

// The two buffer protocols of lfd.h ("Strings and bytes out"): a buffer too
// small is LFD_E_BUFFER_TOO_SMALL since 1.2, LFD_E_INVALID_ARGUMENT in the
// calls of 1.0 and 1.1.
enum class BufferProtocol { kSince1_2, kLegacy };

// Copies `n` bytes into a caller buffer of `capacity`; *size_out (if not
// NULL) receives n either way. `nul` adds a terminating NUL (strings). Since
// 1.2, buf NULL with capacity 0 is a query of the size (LFD_OK).
void copy_bytes_out(const void* data, size_t n, bool nul, void* buf, size_t capacity,
                    size_t* size_out, BufferProtocol protocol);

// Copies `s` NUL-terminated into a caller buffer.
inline void copy_string_out(const std::string& s, char* buf, size_t capacity, size_t* length_out,
                            BufferProtocol protocol = BufferProtocol::kSince1_2) {
  copy_bytes_out(s.data(), s.size(), true, buf, capacity, length_out, protocol);
}

// The list protocol of lfd.h ("Lists"): throws what guard() turns into
// LFD_LIST_END when index is past the last of `count` items.
inline void require_list_index(uint64_t index, size_t count) {
  if (index >= count) fail(LFD_LIST_END, "index %llu is past the last of %zu items",
                           static_cast<unsigned long long>(index), count);
}

// Writes the index-th field per lfd_env_field / lfd_dataset_field (outputs may
// be NULL); `owner` ("env 'x'", "the dataset") names the holder in the error.
void copy_field_out(const std::vector<ObsField>& fields, uint32_t index, const std::string& owner,
                    char* name_out, uint32_t* offset_out, uint32_t* size_out);
// The same per lfd_env_field_at / lfd_dataset_field_at.
void copy_field_at(const std::vector<ObsField>& fields, uint32_t index, char* name,
                   size_t capacity, size_t* length_out, uint32_t* offset_out, uint32_t* size_out);

// The index-th key of a map: LFD_E_NOT_FOUND past the end (the 1.0 calls).
template <typename Map>
const std::string& nth_key(const Map& m, uint32_t index) {
  if (index >= m.size()) fail(LFD_E_NOT_FOUND, "index %u is past the last of %zu keys", index, m.size());
  auto it = m.begin();
  std::advance(it, index);
  return it->first;
}

// The index-th key of a map per the list protocol.
template <typename Map>
const std::string& key_at(const Map& m, uint32_t index) {
  require_list_index(index, m.size());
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
