#include "core/thread_error.h"

#include <cstring>

namespace lfd {

namespace {
constexpr size_t kMessageMax = 1024;
thread_local char t_message[kMessageMax] = {0};
}  // namespace

void set_thread_error(const char* message) noexcept {
  if (message == nullptr) {
    t_message[0] = '\0';
    return;
  }
  size_t n = std::strlen(message);
  if (n >= kMessageMax) n = kMessageMax - 1;
  std::memmove(t_message, message, n);
  t_message[n] = '\0';
}

void clear_thread_error() noexcept { t_message[0] = '\0'; }

const char* thread_error() noexcept { return t_message; }

}  // namespace lfd
