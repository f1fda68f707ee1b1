// Human-readable summaries of lfd files, for `lfd info FILE`.
#ifndef LFD_SDK_DATA_FILE_INFO_H_
#define LFD_SDK_DATA_FILE_INFO_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "data/checkpoint.h"
#include "data/dataset.h"
#include "data/policy_snapshot.h"

namespace lfd {

// Multi-line text (ending in '\n'): kind, format version, size, then for a
// dataset its spaces, fields, metadata and per-level episodes, steps, mean
// return (std), success rate and mean length; for a policy its algorithm,
// spaces, normalizer, head, act kind and networks (layer sizes, activations,
// parameter counts); for a checkpoint its algorithm, networks, slots and
// datasets. Loads (and so fully verifies) the file: LFD_E_IO, LFD_E_FORMAT.
std::string describe_file(const std::string& path);
// The same for a file image in memory (a dataset shard is described alone).
std::string describe_bytes(const uint8_t* data, size_t size);

std::string describe_dataset(const Dataset& ds);
std::string describe_policy(const PolicySnapshot& snap);
std::string describe_checkpoint(const LearnerState& state);

}  // namespace lfd

#endif  // LFD_SDK_DATA_FILE_INFO_H_
