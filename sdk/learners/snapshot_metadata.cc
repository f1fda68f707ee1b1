#include "learners/snapshot_metadata.h"

#include <map>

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

std::string demos_summary(const std::vector<Dataset>& demos) {
  uint64_t episodes = 0, steps = 0;
  std::map<int32_t, uint64_t> per_level;
  for (const Dataset& d : demos) {
    episodes += d.episodes().size();
    steps += d.total_steps();
    for (const Episode& e : d.episodes()) ++per_level[e.quality_level];
  }
  std::string levels;
  for (const auto& [level, n] : per_level)
    levels += strformat("%s%d: %llu", levels.empty() ? "" : ", ", level,
                        static_cast<unsigned long long>(n));
  return strformat("%llu episodes (%llu steps) in %zu dataset(s); episodes per level %s",
                   static_cast<unsigned long long>(episodes),
                   static_cast<unsigned long long>(steps), demos.size(), levels.c_str());
}

void set_demos_metadata(const std::vector<Dataset>& demos, PolicySnapshot* s) {
  s->metadata["dataset_digest"] = demos_digest(demos);
  if (!demos.empty()) s->metadata["train_data"] = demos_summary(demos);
  if (demos.empty() || demos.front().env().empty()) return;
  for (const Dataset& d : demos)
    if (d.env() != demos.front().env()) return;
  s->metadata["env"] = demos.front().env();
}

}  // namespace lfd
