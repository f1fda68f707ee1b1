// lfd_policy_export_onnx* (experimental): liblfd only; liblfd_runtime, the
// deployment library, runs policies and does not convert them.
#define LFD_EXPERIMENTAL_API
#include "capi/policy_object.h"
#include "policy/onnx_export.h"

using namespace lfd;
using namespace lfd::capi;

extern "C" {

LFD_API lfd_status lfd_policy_export_onnx(const lfd_policy* policy, const char* path) {
  return guard("lfd_policy_export_onnx", [&] {
    auto h = lookup<PolicyObject>(policy, Kind::kPolicy, Access::kShared, "policy");
    require_arg(path, "path");
    if (path[0] == '\0') fail(LFD_E_INVALID_ARGUMENT, "argument 'path' is empty");
    save_policy_onnx(h->policy->snapshot(), path);
  });
}

LFD_API lfd_status lfd_policy_export_onnx_memory(const lfd_policy* policy, void* buf,
                                                 size_t capacity, size_t* size_out) {
  return guard("lfd_policy_export_onnx_memory", [&] {
    auto h = lookup<PolicyObject>(policy, Kind::kPolicy, Access::kShared, "policy");
    require_arg(size_out, "size_out");
    const std::vector<uint8_t> bytes = policy_to_onnx(h->policy->snapshot());
    copy_bytes_out(bytes.data(), bytes.size(), false, buf, capacity, size_out,
                   BufferProtocol::kSince1_2);
  });
}

}  // extern "C"
