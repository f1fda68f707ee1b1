// lfd_get_api: the append-only function table for dlopen hosts. The table's
// entries, its per-version sizes and the layout checks are generated from
// include/lfd/lfd.h by scripts/gen_api.py (api_table_generated.inc).
#include <cstddef>

#include "lfd/lfd.h"

#include "capi/api_table_generated.inc"

namespace {

// The whole table (version LFD_ABI_VERSION). Older versions are served by
// copies that differ only in abi_version and struct_size.
const lfd_api kApi = {sizeof(lfd_api), LFD_ABI_VERSION, LFD_API_TABLE_ENTRIES};

static_assert(LFD_ABI_VERSION == lfd::capi::kApiVersions,
              "LFD_ABI_VERSION and the table's versions disagree (run scripts/gen_api.py)");

struct Versions {
  lfd_api table[lfd::capi::kApiVersions + 1];
  Versions() {
    for (uint32_t v = 1; v <= lfd::capi::kApiVersions; ++v) {
      table[v] = kApi;
      table[v].abi_version = v;
      table[v].struct_size = static_cast<uint32_t>(lfd::capi::kApiSize[v]);
    }
  }
};

}  // namespace

extern "C" {

LFD_API const lfd_api* lfd_get_api(uint32_t abi_version) {
  static const Versions versions;
  if (abi_version == 0 || abi_version > lfd::capi::kApiVersions) return nullptr;
  return &versions.table[abi_version];
}

}  // extern "C"
