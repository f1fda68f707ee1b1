// The metadata every exported policy snapshot carries, written in one place.
#ifndef LFD_SDK_LEARNERS_SNAPSHOT_METADATA_H_
#define LFD_SDK_LEARNERS_SNAPSHOT_METADATA_H_

#include <string>
#include <vector>

#include "core/config.h"
#include "data/dataset.h"
#include "data/policy_snapshot.h"

namespace lfd {

// "config" (the resolved config as text) and "sdk_version".
void set_common_metadata(const Config& resolved, PolicySnapshot* s);
// The dataset digests of the demonstrations, comma-joined.
std::string demos_digest(const std::vector<Dataset>& demos);
// "N episodes (S steps) in D dataset(s); episodes per level 0: a, 1: b".
std::string demos_summary(const std::vector<Dataset>& demos);
// "dataset_digest", "train_data" (demos_summary) and, when the
// demonstrations name the env they were recorded on (all the same), "env".
void set_demos_metadata(const std::vector<Dataset>& demos, PolicySnapshot* s);

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_SNAPSHOT_METADATA_H_
