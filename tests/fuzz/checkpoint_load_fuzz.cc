// libFuzzer target: the checkpoint loader. Whatever it accepts must
// serialize again to an image that parses to the same image.
#include <cstddef>
#include <cstdint>

#include "data/checkpoint_io.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lfd::fuzz::run_both(data, size, lfd::kKindCheckpoint, lfd::LearnerState::kFormatVersion,
                      [](const uint8_t* d, size_t n) {
                        const lfd::LearnerState s = lfd::parse_checkpoint(d, n);
                        const auto img = lfd::serialize_checkpoint(s);
                        const lfd::LearnerState back =
                            lfd::parse_checkpoint(img.data(), img.size());
                        lfd::fuzz::check(lfd::serialize_checkpoint(back) == img);
                      });
  return 0;
}
