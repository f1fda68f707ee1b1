// Errors and logging: lfd_last_error, lfd_set_error, lfd_set_log_callback.
#include "capi/boundary.h"

using namespace lfd;
using namespace lfd::capi;

extern "C" {

LFD_API const char* lfd_last_error(void) { return lfd::capi::last_error(); }

LFD_API lfd_status lfd_set_error(lfd_status status, const char* message) {
  return set_error(status, message != nullptr ? message : lfd_status_name(status));
}

LFD_API lfd_status lfd_set_log_callback(lfd_log_fn fn, int32_t max_level, void* user) {
  return guard("lfd_set_log_callback", [&] {
    if (max_level < LFD_LOG_ERROR || max_level > LFD_LOG_DEBUG)
      fail(LFD_E_INVALID_ARGUMENT, "max_level is %d; expected LFD_LOG_ERROR..LFD_LOG_DEBUG (0..3)",
           max_level);
    lfd::capi::set_log_callback(fn, max_level, user);
  });
}

}  // extern "C"
