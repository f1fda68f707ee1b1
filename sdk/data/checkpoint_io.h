// Learner checkpoint files (.lfdc): an envelope around a FlatBuffer of
// schemas/checkpoint.fbs holding a LearnerState, verified like datasets.
// A checkpoint is one file (no shards): a state above 2 GiB is refused.
#ifndef LFD_SDK_DATA_CHECKPOINT_IO_H_
#define LFD_SDK_DATA_CHECKPOINT_IO_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "data/checkpoint.h"

namespace lfd {

// A whole .lfdc file image. LFD_E_INVALID_ARGUMENT for an invalid state (bad
// network, dataset or names), LFD_E_UNSUPPORTED above the 2 GiB limit.
std::vector<uint8_t> serialize_checkpoint(const LearnerState& state);
// Parses a whole file image. Networks and datasets are fully validated;
// slot values are stored bit for bit (NaN and Inf allowed: a learner may
// keep e.g. an infinite best loss).
LearnerState parse_checkpoint(const uint8_t* data, size_t size);
void save_checkpoint(const LearnerState& state, const std::string& path);
LearnerState load_checkpoint(const std::string& path);

// Checks a state's meaning (what parse_checkpoint checks); throws `code`.
void validate_learner_state(const LearnerState& state, lfd_status code);

}  // namespace lfd

#endif  // LFD_SDK_DATA_CHECKPOINT_IO_H_
