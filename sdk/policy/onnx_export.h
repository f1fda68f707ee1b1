// ONNX export of a policy snapshot (docs/onnx.md): one graph that maps a raw
// observation batch "obs" [N, obs_dim] (float32) to exactly what
// lfd_policy_act returns, "action" [N, act_dim] (float32; a discrete
// policy's index as a float, act_dim 1). The observation normalizer, the
// network "pi" (Gemm, layer norm spelled out, Tanh/Relu), the Gaussian
// heads' mean, the tanh squash into the bounds, the clip to the bounds and
// the categorical argmax are all nodes of the graph, at opset 13 with
// operators OpenCV's DNN importer reads.
//
// Policies that choose actions by a procedure (LFD_ACT_PROCEDURE, e.g. VINS's
// value-guided shooting) are refused with LFD_E_UNSUPPORTED: their candidates
// come from a random generator seeded by a hash of the observation's bytes,
// which no ONNX operator computes, so no graph would act as lfd does.
#ifndef LFD_SDK_POLICY_ONNX_EXPORT_H_
#define LFD_SDK_POLICY_ONNX_EXPORT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "data/policy_snapshot.h"

namespace lfd {

constexpr int64_t kOnnxOpset = 13;     // the default ("ai.onnx") operator set
constexpr int64_t kOnnxIrVersion = 7;  // the IR version of ONNX 1.8, which brought opset 13
constexpr const char* kOnnxInputName = "obs";
constexpr const char* kOnnxOutputName = "action";

// The serialized onnx.ModelProto of a validated snapshot. LFD_E_UNSUPPORTED
// (naming the procedure and the algorithm) for a procedure policy.
std::vector<uint8_t> policy_to_onnx(const PolicySnapshot& snap);

// policy_to_onnx written atomically to `path` (data/atomic_file.h): on any
// failure the file is as it was. LFD_E_UNSUPPORTED before anything is
// written; LFD_E_IO with the path and strerror.
void save_policy_onnx(const PolicySnapshot& snap, const std::string& path);

}  // namespace lfd

#endif  // LFD_SDK_POLICY_ONNX_EXPORT_H_
