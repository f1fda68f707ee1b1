// Versions and status names.
#include "lfd/lfd.h"

extern "C" {

LFD_API uint32_t lfd_version(void) { return LFD_VERSION_NUMBER; }
LFD_API uint32_t lfd_abi_version(void) { return LFD_ABI_VERSION; }

LFD_API const char* lfd_status_name(lfd_status status) {
  switch (status) {
    case LFD_OK: return "LFD_OK";
    case LFD_E_INVALID_ARGUMENT: return "LFD_E_INVALID_ARGUMENT";
    case LFD_E_INVALID_HANDLE: return "LFD_E_INVALID_HANDLE";
    case LFD_E_DIMENSION: return "LFD_E_DIMENSION";
    case LFD_E_NUMERIC: return "LFD_E_NUMERIC";
    case LFD_E_FORMAT: return "LFD_E_FORMAT";
    case LFD_E_IO: return "LFD_E_IO";
    case LFD_E_CALLBACK: return "LFD_E_CALLBACK";
    case LFD_E_BUSY: return "LFD_E_BUSY";
    case LFD_E_CANCELLED: return "LFD_E_CANCELLED";
    case LFD_E_UNSUPPORTED: return "LFD_E_UNSUPPORTED";
    case LFD_E_OUT_OF_MEMORY: return "LFD_E_OUT_OF_MEMORY";
    case LFD_E_STATE: return "LFD_E_STATE";
    case LFD_E_CONFIG: return "LFD_E_CONFIG";
    case LFD_E_NOT_FOUND: return "LFD_E_NOT_FOUND";
    case LFD_E_INTERNAL: return "LFD_E_INTERNAL";
    case LFD_E_BUFFER_TOO_SMALL: return "LFD_E_BUFFER_TOO_SMALL";
    case LFD_LIST_END: return "LFD_LIST_END";
    default: return "LFD_E_UNKNOWN";
  }
}

}  // extern "C"
