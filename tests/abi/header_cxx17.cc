// header_cxx17.cc -- include/lfd/lfd.h as a C++17 host sees it.
//
// Built with -std=c++17 -Wall -Wextra -Werror -pedantic (tests/abi/CMakeLists.txt). Asserts
// at compile time, with static_assert, every size, offset, member type, lfd_api slot type
// and macro value of abi_layout.h, and that every public struct is a trivial
// standard-layout type (what C and C++ agree on). At run time it checks the *_INIT macros
// and status names against the linked library. The C++ face (lfd/lfd.hpp) is included
// too, so that it also compiles warning-free under these flags.
#include "lfd/lfd.h"
#include "lfd/lfd.hpp"

#include <cstddef>
#include <cstdio>
#include <cstring>
#include <type_traits>

#include "abi_layout.h"

namespace {

struct lfd_abi_fnptr {};  // marker: function-pointer member, its type is checked below

template <typename Member, typename Expected>
constexpr bool member_type_is() {
  return std::is_same<Expected, lfd_abi_fnptr>::value ? std::is_pointer<Member>::value
                                                      : std::is_same<Member, Expected>::value;
}

#if LFD_ABI_LAYOUT_KNOWN
#define LFD_SIZE(type, size) static_assert(sizeof(type) == (size), "sizeof(" #type ") == " #size);
LFD_ABI_STRUCT_SIZES(LFD_SIZE)
#define LFD_FIELD(type, member, offset, mtype)                                          \
  static_assert(offsetof(type, member) == (offset),                                     \
                "offsetof(" #type ", " #member ") == " #offset);                        \
  static_assert(member_type_is<decltype(static_cast<type*>(nullptr)->member), mtype>(), \
                "type of " #type "::" #member " is " #mtype);
LFD_ABI_STRUCT_FIELDS(LFD_FIELD)
#define LFD_SLOT(member, fn, offset)                   \
  static_assert(offsetof(lfd_api, member) == (offset), \
                "offsetof(lfd_api, " #member ") == " #offset);
LFD_ABI_API_SLOTS(LFD_SLOT)
static_assert(offsetof(lfd_api, LFD_ABI_V1_LAST_SLOT) + sizeof(void (*)()) == LFD_ABI_V1_TABLE_SIZE,
              "version-1 table size");
#if LFD_ABI_VERSION == 1
static_assert(sizeof(lfd_api) == LFD_ABI_V1_TABLE_SIZE, "sizeof(lfd_api) for version 1");
#endif
#endif
static_assert(sizeof(lfd_api) >= LFD_ABI_V1_TABLE_SIZE, "the table only grows");

// Each slot has exactly the type of the function it points to (unevaluated: no link
// reference), and lfd_get_api_fn is the type of &lfd_get_api.
#define LFD_SLOT_TYPE(member, fn, offset)                                      \
  static_assert(std::is_same<decltype(lfd_api::member), decltype(&fn)>::value, \
                "lfd_api::" #member " has the type of &" #fn);
LFD_ABI_API_SLOTS(LFD_SLOT_TYPE)
static_assert(std::is_same<lfd_get_api_fn, decltype(&lfd_get_api)>::value, "lfd_get_api_fn");

// The callback signatures of lfd_env_callbacks, spelled out.
static_assert(
    std::is_same<decltype(lfd_env_callbacks::reset), int32_t (*)(uint64_t, float*, void*)>::value,
    "reset");
static_assert(std::is_same<decltype(lfd_env_callbacks::step),
                           int32_t (*)(const float*, float*, float*, uint32_t*, void*)>::value,
              "step");
static_assert(
    std::is_same<decltype(lfd_env_callbacks::get_state), int32_t (*)(double*, void*)>::value,
    "get_state");
static_assert(std::is_same<decltype(lfd_env_callbacks::set_state),
                           int32_t (*)(const double*, float*, void*)>::value,
              "set_state");
static_assert(std::is_same<decltype(lfd_env_callbacks::destroy), void (*)(void*)>::value,
              "destroy");
static_assert(std::is_same<decltype(lfd_env_callbacks::expert_act),
                           int32_t (*)(const float*, float*, void*)>::value,
              "expert_act");
static_assert(std::is_same<lfd_log_fn, void (*)(int32_t, const char*, void*)>::value, "log");
static_assert(std::is_same<lfd_progress_fn, int32_t (*)(const lfd_progress*, void*)>::value,
              "progress");
static_assert(std::is_same<lfd_status, int32_t>::value, "lfd_status is int32_t");

// What C and C++ agree on: trivial, standard-layout, first member uint32_t struct_size.
#define LFD_POD(type, size)                                                           \
  static_assert(std::is_trivial<type>::value && std::is_standard_layout<type>::value, \
                #type " is a C-compatible POD");
LFD_ABI_STRUCT_SIZES(LFD_POD)

#define LFD_MACRO(name, value) static_assert((name) == (value), #name " == " #value);
LFD_ABI_MACROS(LFD_MACRO)

int failures = 0;

void expect(bool ok, const char* what) {
  if (!ok) {
    std::printf("FAIL: %s\n", what);
    ++failures;
  }
}

}  // namespace

int main() {
#define LFD_INIT_CHECK(type, init)                                                             \
  {                                                                                            \
    type value = init;                                                                         \
    expect(value.struct_size == sizeof(type), #init " sets struct_size to sizeof(" #type ")"); \
  }
  LFD_ABI_INITS(LFD_INIT_CHECK)

#define LFD_STATUS_CHECK(code) \
  expect(std::strcmp(lfd_status_name(code), #code) == 0, "lfd_status_name(" #code ")");
  LFD_ABI_STATUSES(LFD_STATUS_CHECK)
  expect(std::strcmp(lfd_status_name(-1), "LFD_E_UNKNOWN") == 0, "lfd_status_name(-1)");
  expect(lfd_version() == LFD_VERSION_NUMBER, "lfd_version() == LFD_VERSION_NUMBER");
  expect(lfd_abi_version() == LFD_ABI_VERSION, "lfd_abi_version() == LFD_ABI_VERSION");

  std::printf("%s: lfd.h as C++ (__cplusplus %ld), %d failure(s)\n", failures ? "FAIL" : "OK",
              static_cast<long>(__cplusplus), failures);
  return failures ? 1 : 0;
}
