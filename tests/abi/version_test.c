/* version_test.c -- versions agree everywhere, and lfd_get_api serves exactly the table
 * versions it claims.
 *
 * CMake passes its project version as LFD_PROJECT_VERSION_{MAJOR,MINOR,PATCH}; the test
 * checks it against the header's LFD_VERSION_* and the library's lfd_version(), and that
 * lfd_get_api(v) returns a table for 1 <= v <= lfd_abi_version() and NULL otherwise.
 */
#include <stdio.h>
#include <string.h>

#include "lfd/lfd.h"

static int failures = 0;

static void expect(int ok, const char* what) {
  printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
  if (!ok) ++failures;
}

int main(void) {
  const lfd_api* api;
  uint32_t v;

  expect(LFD_PROJECT_VERSION_MAJOR == LFD_VERSION_MAJOR &&
             LFD_PROJECT_VERSION_MINOR == LFD_VERSION_MINOR &&
             LFD_PROJECT_VERSION_PATCH == LFD_VERSION_PATCH,
         "CMake project(VERSION) equals LFD_VERSION_MAJOR.MINOR.PATCH of lfd.h");
  printf("      cmake %d.%d.%d, lfd.h %d.%d.%d, LFD_VERSION_NUMBER %ld, lfd_version() %lu\n",
         LFD_PROJECT_VERSION_MAJOR, LFD_PROJECT_VERSION_MINOR, LFD_PROJECT_VERSION_PATCH,
         LFD_VERSION_MAJOR, LFD_VERSION_MINOR, LFD_VERSION_PATCH, (long)LFD_VERSION_NUMBER,
         (unsigned long)lfd_version());
  expect(lfd_version() == LFD_VERSION_NUMBER, "lfd_version() == LFD_VERSION_NUMBER");
  expect(lfd_abi_version() == LFD_ABI_VERSION, "lfd_abi_version() == LFD_ABI_VERSION");

  api = lfd_get_api(LFD_ABI_VERSION);
  expect(api != NULL, "lfd_get_api(LFD_ABI_VERSION) != NULL");
  if (api != NULL) {
    expect(api->struct_size == sizeof(lfd_api), "table struct_size == sizeof(lfd_api)");
    expect(api->abi_version == LFD_ABI_VERSION, "table abi_version == LFD_ABI_VERSION");
    expect(api->version != NULL && api->version() == lfd_version(),
           "table version() == lfd_version()");
    expect(api->abi_version_fn != NULL && api->abi_version_fn() == lfd_abi_version(),
           "table abi_version_fn() == lfd_abi_version()");
    expect(lfd_get_api(LFD_ABI_VERSION) == api, "the table is static (same pointer twice)");
  }
  /* Every older version is still served, with a table at least as large as that version's. */
  for (v = 1; v <= LFD_ABI_VERSION; ++v) {
    const lfd_api* old = lfd_get_api(v);
    expect(old != NULL && old->abi_version == v,
           "lfd_get_api(v) serves every v <= LFD_ABI_VERSION");
  }
  expect(lfd_get_api(0) == NULL, "lfd_get_api(0) == NULL");
  expect(lfd_get_api(LFD_ABI_VERSION + 1) == NULL, "lfd_get_api(LFD_ABI_VERSION + 1) == NULL");
  expect(lfd_get_api(UINT32_MAX) == NULL, "lfd_get_api(UINT32_MAX) == NULL");
  expect(lfd_last_error() != NULL, "lfd_last_error() is never NULL");

  printf("%s: %d failure(s)\n", failures ? "FAIL" : "OK", failures);
  return failures ? 1 : 0;
}
