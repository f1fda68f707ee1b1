// The action procedures a policy snapshot may name (LFD_ACT_PROCEDURE): a
// table fixed at build time, so every library that runs policies (liblfd and
// liblfd_runtime) knows the same ones and loading a policy touches nothing
// but sdk/policy. A learner whose snapshots choose actions by a procedure
// adds its entry here; the procedure's code lives in sdk/policy beside it.
#ifndef LFD_SDK_POLICY_ACT_PROCEDURES_H_
#define LFD_SDK_POLICY_ACT_PROCEDURES_H_

#include <memory>
#include <string>
#include <vector>

#include "policy/policy.h"

namespace lfd {

using ActProcedureFactory = std::unique_ptr<ActProcedure> (*)(const PolicySnapshot&,
                                                              const Policy&);
struct ActProcedureEntry {
  const char* name;
  ActProcedureFactory make;
};

// The entry named `name`, or nullptr.
const ActProcedureEntry* find_act_procedure(const std::string& name);
// Every procedure's name, in table order.
std::vector<std::string> act_procedure_names();

}  // namespace lfd

#endif  // LFD_SDK_POLICY_ACT_PROCEDURES_H_
