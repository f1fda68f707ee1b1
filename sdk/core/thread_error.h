// This thread's last error message: the storage behind lfd_last_error() and
// lfd_set_error(), kept in core so that code below the C boundary (the
// callback env) can pick up a message a callback left with lfd_set_error.
#ifndef LFD_SDK_CORE_THREAD_ERROR_H_
#define LFD_SDK_CORE_THREAD_ERROR_H_

namespace lfd {

// Copies message (truncated to 1023 bytes; NULL = empty).
void set_thread_error(const char* message) noexcept;
void clear_thread_error() noexcept;
// Never NULL; "" when there is none.
const char* thread_error() noexcept;

}  // namespace lfd

#endif  // LFD_SDK_CORE_THREAD_ERROR_H_
