/* api_table_test.c -- the function table returned by lfd_get_api points at exactly the
 * exported functions, slot by slot, in the frozen order of abi_layout.h.
 *
 * A host that dlopens the library calls through the table; one that links normally calls
 * the exported functions. Both must reach the same code, so every version-1 slot must be
 * non-NULL and equal to the address of the function of the same name.
 */
#include <stdio.h>
#include <string.h>

#include "abi_layout.h"
#include "lfd/lfd.h"

int main(void) {
  int failures = 0;
  int slots = 0;
  const lfd_api* api = lfd_get_api(LFD_ABI_VERSION);
  if (api == NULL) {
    printf("FAIL: lfd_get_api(LFD_ABI_VERSION) returned NULL: %s\n", lfd_last_error());
    return 1;
  }
  if (api->struct_size < LFD_ABI_V3_TABLE_SIZE) {
    printf("FAIL: version-3 table has struct_size %lu, expected at least %d\n",
           (unsigned long)api->struct_size, LFD_ABI_V3_TABLE_SIZE);
    return 1;
  }
  if (lfd_get_api(2) == NULL || lfd_get_api(2)->struct_size != LFD_ABI_V2_TABLE_SIZE ||
      lfd_get_api(2)->abi_version != 2) {
    printf("FAIL: lfd_get_api(2) must serve the version-2 table of %d bytes\n",
           LFD_ABI_V2_TABLE_SIZE);
    return 1;
  }
  if (lfd_get_api(1) == NULL || lfd_get_api(1)->struct_size != LFD_ABI_V1_TABLE_SIZE) {
    printf("FAIL: lfd_get_api(1) must serve the version-1 table of %d bytes\n",
           LFD_ABI_V1_TABLE_SIZE);
    return 1;
  }
#define LFD_SLOT_CHECK(member, fn, offset)                                            \
  ++slots;                                                                            \
  if (api->member == NULL) {                                                          \
    printf("FAIL: slot %s (offset %d) is NULL\n", #member, offset);                   \
    ++failures;                                                                       \
  } else if (api->member != &fn) {                                                    \
    printf("FAIL: slot %s (offset %d) does not point at %s\n", #member, offset, #fn); \
    ++failures;                                                                       \
  }
  LFD_ABI_API_SLOTS(LFD_SLOT_CHECK)

  /* The table works: a call through it behaves like the direct call. */
  if (strcmp(api->status_name(LFD_E_FORMAT), "LFD_E_FORMAT") != 0) {
    printf("FAIL: api->status_name(LFD_E_FORMAT)\n");
    ++failures;
  }
  {
    lfd_config* cfg = NULL;
    char buf[16];
    size_t len = 0;
    lfd_status s = api->config_create(&cfg);
    if (s != LFD_OK || cfg == NULL) {
      printf("FAIL: api->config_create: %s %s\n", lfd_status_name(s), api->last_error());
      ++failures;
    } else {
      if (api->config_set(cfg, "seed", "7") != LFD_OK ||
          lfd_config_get(cfg, "seed", buf, sizeof buf, &len) != LFD_OK || len != 1 ||
          strcmp(buf, "7") != 0) {
        printf("FAIL: a value set through the table is not read back directly\n");
        ++failures;
      }
      if (api->config_destroy(cfg) != LFD_OK) {
        printf("FAIL: api->config_destroy: %s\n", api->last_error());
        ++failures;
      }
      /* A destroyed handle is refused through the table too. */
      if (api->config_set(cfg, "seed", "8") != LFD_E_INVALID_HANDLE) {
        printf("FAIL: a destroyed config is not LFD_E_INVALID_HANDLE through the table\n");
        ++failures;
      }
    }
  }
  printf("%s: %d version-1 slots checked, %d failure(s)\n", failures ? "FAIL" : "OK", slots,
         failures);
  return failures ? 1 : 0;
}
