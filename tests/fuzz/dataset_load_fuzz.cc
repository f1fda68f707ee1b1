// libFuzzer target: the dataset loader. Whatever it accepts must serialize
// again and parse back to the same content (same digest).
#include <cstddef>
#include <cstdint>

#include "data/dataset_io.h"
#include "data/file_info.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lfd::fuzz::run_both(data, size, lfd::kKindDataset, lfd::kDatasetFormatVersion,
                      [](const uint8_t* d, size_t n) {
                        lfd::DatasetShardInfo info;
                        const lfd::Dataset ds = lfd::parse_dataset_shard(d, n, &info);
                        const auto img = lfd::serialize_dataset(ds);
                        const lfd::Dataset back = lfd::parse_dataset(img.data(), img.size());
                        lfd::fuzz::check(lfd::dataset_hash(back) == lfd::dataset_hash(ds));
                        lfd::fuzz::check(!lfd::describe_bytes(d, n).empty());
                      });
  return 0;
}
