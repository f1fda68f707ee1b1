// libFuzzer target: the CSV reader on arbitrary text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "formats.h"
#include "interop_fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const lfd_interop::Data d =
        lfd_interop::read_csv_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    lfd_interop::fuzz::check_consistent(d);
  } catch (const lfd_interop::Failure&) {
  }
  return 0;
}
