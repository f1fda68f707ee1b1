#include "learners/snapshot_metadata.h"

#include "core/error.h"
#include "data/dataset_io.h"

namespace lfd {

void set_common_metadata(const Config& resolved, PolicySnapshot* s) {
  s->metadata["config"] = config_to_text(resolved);
  s->metadata["sdk_version"] =
      strformat("%d.%d.%d", LFD_VERSION_MAJOR, LFD_VERSION_MINOR, LFD_VERSION_PATCH);
}

std::string demos_digest(const std::vector<Dataset>& demos) {
  std::string digest;
  for (const Dataset& d : demos) digest += (digest.empty() ? "" : ",") + dataset_digest(d);
  return digest;
}

void set_demos_metadata(const std::vector<Dataset>& demos, PolicySnapshot* s) {
  s->metadata["dataset_digest"] = demos_digest(demos);
  if (demos.empty() || demos.front().env().empty()) return;
  for (const Dataset& d : demos)
    if (d.env() != demos.front().env()) return;
  s->metadata["env"] = demos.front().env();
}

}  // namespace lfd
