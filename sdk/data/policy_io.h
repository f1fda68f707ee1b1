// Policy snapshot files (.lfdp): an envelope around a FlatBuffer of
// schemas/policy.fbs, verified like datasets (envelope, Verifier, meaning,
// then PolicySnapshot::validate). Every problem is LFD_E_FORMAT.
#ifndef LFD_SDK_DATA_POLICY_IO_H_
#define LFD_SDK_DATA_POLICY_IO_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "data/policy_snapshot.h"

namespace lfd {

// A whole .lfdp file image. LFD_E_INVALID_ARGUMENT when the snapshot fails
// validate(), LFD_E_UNSUPPORTED when it would exceed the 2 GiB file limit.
std::vector<uint8_t> serialize_policy(const PolicySnapshot& snap);
// Parses a whole file image (the bytes are not kept).
PolicySnapshot parse_policy(const uint8_t* data, size_t size);
// Atomic save; LFD_E_IO, LFD_E_INVALID_ARGUMENT.
void save_policy(const PolicySnapshot& snap, const std::string& path);
// LFD_E_IO, LFD_E_FORMAT (messages start with the path).
PolicySnapshot load_policy(const std::string& path);

}  // namespace lfd

#endif  // LFD_SDK_DATA_POLICY_IO_H_
