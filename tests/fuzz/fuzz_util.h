// Shared by the libFuzzer targets: lfd::Error is the only exception a parser
// may throw; anything else escapes and libFuzzer reports it as a crash.
#ifndef LFD_TESTS_FUZZ_FUZZ_UTIL_H_
#define LFD_TESTS_FUZZ_FUZZ_UTIL_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "data/envelope.h"

namespace lfd {
namespace fuzz {

// The checksums stop nearly every mutation at the envelope, so each input is
// tried twice: as a whole file image, and as a payload behind a valid
// envelope of `kind` (which exercises the Verifier and the meaning checks).
template <typename Parse>
void run_both(const uint8_t* data, size_t size, const char* kind, uint32_t version, Parse parse) {
  try {
    parse(data, size);
  } catch (const Error&) {
  }
  try {
    const std::vector<uint8_t> img = seal_envelope(kind, version, data, size);
    parse(img.data(), img.size());
  } catch (const Error&) {
  }
}

// A property that must hold; a violation is a crash for libFuzzer.
inline void check(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace fuzz
}  // namespace lfd

#endif  // LFD_TESTS_FUZZ_FUZZ_UTIL_H_
