// libFuzzer target: the .npz reader (zip directory, deflate, .npy headers,
// D4RL's keys, the lfd record) on arbitrary bytes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "formats.h"
#include "interop_fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const lfd_interop::Data d =
        lfd_interop::read_npz_bytes(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    lfd_interop::fuzz::check_consistent(d);
  } catch (const lfd_interop::Failure&) {
  }
  return 0;
}
