// The learners this build has, by name, in a fixed order; creating one by
// name and restoring one from a checkpoint's state.
#ifndef LFD_SDK_LEARNERS_LEARNER_REGISTRY_H_
#define LFD_SDK_LEARNERS_LEARNER_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "data/checkpoint.h"
#include "learners/learner.h"

namespace lfd {

struct LearnerInfo {
  std::string name;
  std::string summary;
  std::function<std::unique_ptr<Learner>(const Config&)> create;
};

// All registered learners, in a fixed order.
const std::vector<LearnerInfo>& learner_registry();
// Creates by name (LFD_E_NOT_FOUND listing the names); the learner reads
// and validates cfg (LFD_E_CONFIG).
std::unique_ptr<Learner> make_learner(const std::string& name, const Config& cfg);
// A fresh learner made from the state's algorithm and config, with the state
// loaded into it. LFD_E_NOT_FOUND for an algorithm this build lacks;
// LFD_E_FORMAT naming the learner and the entry for anything else that does
// not fit (missing, mis-sized or undescribed entries, an invalid config).
std::unique_ptr<Learner> restore_learner(const LearnerState& state);

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_LEARNER_REGISTRY_H_
