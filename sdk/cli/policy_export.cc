// `lfd export POLICY.lfdp --onnx OUT.onnx`: the policy as an ONNX model
// (lfd_policy_export_onnx, experimental; docs/onnx.md).
#define LFD_EXPERIMENTAL_API
#include <cstdio>

#include "commands.h"
#include "handles.h"

namespace lfd::cli {

int run_export(const ExportOptions& o) {
  check_can_write(o.onnx, o.force);
  Policy policy = load_policy(o.policy);
  const struct lfd_policy_info info = policy_info(policy.get());
  check(lfd_policy_export_onnx(policy.get(), o.onnx.c_str()));
  std::printf(
      "exported %s (%s) to %s: ONNX opset 13, input 'obs' [N, %u] float32, output "
      "'action' [N, %u] float32\n",
      o.policy.c_str(), info.algorithm, o.onnx.c_str(), info.obs_dim, info.act_dim);
  return 0;
}

}  // namespace lfd::cli
