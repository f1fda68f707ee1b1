// Dataset files (.lfdd): an envelope (data/envelope.h) around a FlatBuffer of
// schemas/dataset.fbs. Parsing never trusts the bytes: envelope and checksums,
// the FlatBuffers Verifier with tight limits, then meaning (required fields,
// counts, enum ranges, finiteness, Dataset::validate). Every problem is
// LFD_E_FORMAT with a message naming it.
#ifndef LFD_SDK_DATA_DATASET_IO_H_
#define LFD_SDK_DATA_DATASET_IO_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "data/dataset.h"

namespace lfd {

// Format version written by this lfd; files of versions 1..this load.
// 2 (lfd 1.2): observation bounds and the env spec. Version-1 files load.
constexpr uint32_t kDatasetFormatVersion = 2;
// Datasets above this many payload bytes are split into shards, each a
// complete file: "path", "path.1", "path.2", ...
constexpr uint64_t kDatasetShardBytes = uint64_t{3} << 29;  // 1.5 GiB

// Where shard `index` of the dataset at `path` lives ("path" for 0).
std::string dataset_shard_path(const std::string& path, uint32_t index);

// The whole dataset as one file image. Throws LFD_E_UNSUPPORTED when it
// needs more than one shard, LFD_E_INVALID_ARGUMENT when it fails validate().
std::vector<uint8_t> serialize_dataset(const Dataset& ds);
// The dataset as file images of shards of at most ~shard_bytes payload bytes
// each (at least one episode per shard; one image for an empty dataset).
std::vector<std::vector<uint8_t>> serialize_dataset_shards(const Dataset& ds, uint64_t shard_bytes);

// Parses a single-shard file image (the bytes are not kept).
Dataset parse_dataset(const uint8_t* data, size_t size);

// Which shard a file image holds.
struct DatasetShardInfo {
  uint32_t index = 0, count = 1;
  uint64_t set_id = 0;          // = dataset_hash of the whole dataset
  uint64_t total_episodes = 0;  // over all shards
};
// Parses any one shard's image (its episodes only).
Dataset parse_dataset_shard(const uint8_t* data, size_t size, DatasetShardInfo* info);

// Saves atomically (each shard file is written atomically; shards 1.. are
// written before "path", so an interrupted save never passes for complete).
// Stale shard files of an earlier, larger save are left alone. Errors:
// LFD_E_IO, LFD_E_INVALID_ARGUMENT.
void save_dataset(const Dataset& ds, const std::string& path);
// Loads "path" and, if it says so, its shards "path.1", ...; checks that they
// belong together (same set id, spaces, fields and metadata, indices in
// order, digest of the merged data). Errors: LFD_E_IO, LFD_E_FORMAT; messages
// start with the path.
Dataset load_dataset(const std::string& path);

// 64-bit content hash of the dataset (spaces, fields, metadata, complete
// episodes; not the file layout), and its 16-hex-digit form for snapshot
// metadata ("dataset_digest").
uint64_t dataset_hash(const Dataset& ds);
std::string dataset_digest(const Dataset& ds);

namespace testing {
// Test hook: shard limit used by save_dataset (0 restores kDatasetShardBytes).
void set_dataset_shard_bytes(uint64_t bytes);
}  // namespace testing

}  // namespace lfd

#endif  // LFD_SDK_DATA_DATASET_IO_H_
