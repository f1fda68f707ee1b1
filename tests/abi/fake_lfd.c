/* fake_lfd.c -- impostor libraries for the dlopen_host refusal tests.
 *
 * Built as loadable modules with FAKE_VERSION (what version() returns) and FAKE_TABLE_SIZE
 * (the struct_size of the table), or with FAKE_NO_GET_API for a library without the entry
 * point. Only version and abi_version_fn are filled: a host that
 * checks versions before calling anything else never touches the NULL slots.
 */
#include <stddef.h>

#include "lfd/lfd.h"

#ifdef FAKE_NO_GET_API
/* A library that looks like lfd but has no lfd_get_api. */
LFD_API uint32_t lfd_version(void) { return LFD_VERSION_NUMBER; }
#else
static uint32_t fake_version(void) { return FAKE_VERSION; }
static uint32_t fake_abi_version(void) { return LFD_ABI_VERSION; }

LFD_API const lfd_api* lfd_get_api(uint32_t abi_version) {
  static lfd_api table;
  if (abi_version < 1 || abi_version > LFD_ABI_VERSION) return NULL;
  table.struct_size = FAKE_TABLE_SIZE;
  table.abi_version = abi_version;
  table.version = fake_version;
  table.abi_version_fn = fake_abi_version;
  return &table;
}
#endif
