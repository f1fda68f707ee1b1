// libFuzzer target: the policy loader. Whatever it accepts must serialize
// again to an image that parses.
#include <cstddef>
#include <cstdint>

#include "data/file_info.h"
#include "data/policy_io.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lfd::fuzz::run_both(data, size, lfd::kKindPolicy, lfd::PolicySnapshot::kFormatVersion,
                      [](const uint8_t* d, size_t n) {
                        const lfd::PolicySnapshot p = lfd::parse_policy(d, n);
                        const auto img = lfd::serialize_policy(p);
                        const lfd::PolicySnapshot back = lfd::parse_policy(img.data(), img.size());
                        lfd::fuzz::check(back.networks.size() == p.networks.size());
                        lfd::fuzz::check(lfd::serialize_policy(back) == img);
                        lfd::fuzz::check(!lfd::describe_bytes(d, n).empty());
                      });
  return 0;
}
