// What a policy handle holds; all that the policy calls need, so that they
// build without learners, datasets or envs (liblfd_runtime).
#ifndef LFD_SDK_CAPI_POLICY_OBJECT_H_
#define LFD_SDK_CAPI_POLICY_OBJECT_H_

#include <memory>

#include "capi/boundary.h"
#include "policy/policy.h"

namespace lfd::capi {

struct PolicyObject {
  std::unique_ptr<const Policy> policy;
};

// Registers a policy handle for a snapshot (lfd_policy_load*, and
// lfd_learner_export_policy).
lfd_policy* wrap_policy(PolicySnapshot snap);

}  // namespace lfd::capi

#endif  // LFD_SDK_CAPI_POLICY_OBJECT_H_
