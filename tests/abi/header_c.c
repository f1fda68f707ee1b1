/* header_c.c -- include/lfd/lfd.h as a C host sees it.
 *
 * Built twice by tests/abi/CMakeLists.txt: as strict C99 (abi_header_c99) and as C11
 * (abi_header_c11), each with -Wall -Wextra -Werror -pedantic, so that a warning in the
 * public header breaks the build. At compile time it asserts every struct size, member
 * offset, lfd_api slot offset and macro value of abi_layout.h (C11: _Static_assert with
 * offsetof; C99, which has no _Static_assert: a negative bit-field width), and that each
 * lfd_api slot has exactly the type of the function it points to. At run time it checks
 * the *_INIT macros and the status names against the library it is linked with.
 */
#include "lfd/lfd.h"
#include "lfd/lfd.h" /* the include guard must make a second inclusion harmless */

#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "abi_layout.h"

#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
#define LFD_CHECK(cond, what) _Static_assert(cond, what)
#else
/* A bit-field width must be an integer constant expression, so a non-constant or false
   condition cannot compile. */
#define LFD_CHECK(cond, what) (void)sizeof(struct { int lfd_check_failed : (cond) ? 1 : -1; })
#endif

typedef struct lfd_abi_fnptr_tag lfd_abi_fnptr; /* marker for function-pointer members */

static void compile_time_checks(void) {
#if LFD_ABI_LAYOUT_KNOWN
#define LFD_SIZE(type, size) LFD_CHECK(sizeof(type) == (size), "sizeof(" #type ") == " #size);
  LFD_ABI_STRUCT_SIZES(LFD_SIZE)
#define LFD_FIELD(type, member, offset, mtype) \
  LFD_CHECK(offsetof(type, member) == (offset), "offsetof(" #type ", " #member ") == " #offset);
  LFD_ABI_STRUCT_FIELDS(LFD_FIELD)
#define LFD_SLOT(member, fn, offset) \
  LFD_CHECK(offsetof(lfd_api, member) == (offset), "offsetof(lfd_api, " #member ") == " #offset);
  LFD_ABI_API_SLOTS(LFD_SLOT)
  /* The last version-1 slot ends the version-1 table. */
  LFD_CHECK(LFD_ABI_V1_TABLE_SIZE == LFD_ABI_FROZEN_V1_TABLE_SIZE, "version 1 never changes");
  LFD_CHECK(LFD_ABI_V2_TABLE_SIZE == LFD_ABI_FROZEN_V2_TABLE_SIZE, "version 2 never changes");
  LFD_CHECK(
      offsetof(lfd_api, LFD_ABI_V1_LAST_SLOT) + sizeof(void (*)(void)) == LFD_ABI_V1_TABLE_SIZE,
      "version-1 table size");
  LFD_CHECK(
      offsetof(lfd_api, LFD_ABI_V2_LAST_SLOT) + sizeof(void (*)(void)) == LFD_ABI_V2_TABLE_SIZE,
      "version-2 table size");
  LFD_CHECK(
      offsetof(lfd_api, LFD_ABI_V3_LAST_SLOT) + sizeof(void (*)(void)) == LFD_ABI_V3_TABLE_SIZE,
      "version-3 table size");
#if LFD_ABI_VERSION == 3
  LFD_CHECK(sizeof(lfd_api) == LFD_ABI_V3_TABLE_SIZE, "sizeof(lfd_api) for version 3");
#endif
#endif
  LFD_CHECK(sizeof(lfd_api) >= LFD_ABI_V1_TABLE_SIZE, "the table only grows");
#define LFD_MACRO(name, value) LFD_CHECK((name) == (value), #name " == " #value);
  LFD_ABI_MACROS(LFD_MACRO)
  LFD_CHECK(LFD_VERSION_MINOR < 1000 && LFD_VERSION_PATCH < 1000,
            "minor and patch fit their three digits of LFD_VERSION_NUMBER");
  LFD_CHECK(LFD_ABI_VERSION >= 1, "LFD_ABI_VERSION starts at 1");
}

/* Each slot must have exactly the type of the function it points to: a conditional
   between incompatible pointer types is a "pointer type mismatch" diagnostic, an error
   under -Werror. sizeof keeps it unevaluated, so no symbol is referenced at link time. */
static void slot_types_match_functions(void) {
  lfd_api table;
  lfd_get_api_fn get_api = NULL;
  memset(&table, 0, sizeof table);
#define LFD_SLOT_TYPE(member, fn, offset) (void)sizeof(1 ? table.member : &fn);
  LFD_ABI_API_SLOTS(LFD_SLOT_TYPE)
  (void)sizeof(1 ? get_api : &lfd_get_api);
  (void)get_api;
}

static int failures = 0;

static void expect(int ok, const char* what) {
  if (!ok) {
    printf("FAIL: %s\n", what);
    ++failures;
  }
}

int main(void) {
  compile_time_checks();
  slot_types_match_functions();

#define LFD_INIT_CHECK(type, init)                                                             \
  {                                                                                            \
    type value = init;                                                                         \
    expect(value.struct_size == sizeof(type), #init " sets struct_size to sizeof(" #type ")"); \
  }
  LFD_ABI_INITS(LFD_INIT_CHECK)

  {
    struct lfd_env_info info = LFD_ENV_INFO_INIT;
    struct lfd_policy_info pinfo = LFD_POLICY_INFO_INIT;
    expect(info.name[0] == '\0' && info.name[LFD_NAME_MAX - 1] == '\0', "env name zeroed");
    expect(pinfo.algorithm[0] == '\0', "policy algorithm zeroed");
  }

#define LFD_STATUS_CHECK(code) \
  expect(strcmp(lfd_status_name(code), #code) == 0, "lfd_status_name(" #code ") == \"" #code "\"");
  LFD_ABI_STATUSES(LFD_STATUS_CHECK)
  expect(strcmp(lfd_status_name(-1), "LFD_E_UNKNOWN") == 0, "lfd_status_name(-1)");
  expect(strcmp(lfd_status_name(18), "LFD_E_UNKNOWN") == 0, "lfd_status_name(18)");
  expect(strcmp(lfd_status_name(INT32_MAX), "LFD_E_UNKNOWN") == 0, "lfd_status_name(INT32_MAX)");

  expect(lfd_version() == LFD_VERSION_NUMBER, "lfd_version() == LFD_VERSION_NUMBER");
  expect(lfd_abi_version() == LFD_ABI_VERSION, "lfd_abi_version() == LFD_ABI_VERSION");

  printf("%s: lfd.h as C (__STDC_VERSION__ %ld), layout %s, %d failure(s)\n",
         failures ? "FAIL" : "OK", (long)__STDC_VERSION__,
         LFD_ABI_LAYOUT_KNOWN ? "checked for x86_64 LP64" : "not checked (not x86_64 LP64)",
         failures);
  return failures ? 1 : 0;
}
