#include "policy/onnx_export.h"

#include <map>
#include <utility>

#include "core/error.h"
#include "data/atomic_file.h"
#include "data/protobuf_wire.h"
#include "nn/mlp.h"

namespace lfd {
namespace {

// Field numbers and enum values of onnx/onnx.proto (ONNX 1.12; they never
// change, fields are only added).
// ModelProto
constexpr uint32_t kModelIrVersion = 1, kModelProducerName = 2, kModelProducerVersion = 3,
                   kModelDocString = 6, kModelGraph = 7, kModelOpsetImport = 8,
                   kModelMetadataProps = 14;
// OperatorSetIdProto
constexpr uint32_t kOpsetDomain = 1, kOpsetVersion = 2;
// StringStringEntryProto
constexpr uint32_t kEntryKey = 1, kEntryValue = 2;
// GraphProto
constexpr uint32_t kGraphNode = 1, kGraphName = 2, kGraphInitializer = 5, kGraphDocString = 10,
                   kGraphInput = 11, kGraphOutput = 12;
// NodeProto
constexpr uint32_t kNodeInput = 1, kNodeOutput = 2, kNodeName = 3, kNodeOpType = 4,
                   kNodeAttribute = 5;
// AttributeProto and its AttributeType
constexpr uint32_t kAttrName = 1, kAttrI = 3, kAttrType = 20;
constexpr uint64_t kAttrInt = 2;
// TensorProto and its DataType
constexpr uint32_t kTensorDims = 1, kTensorDataType = 2, kTensorName = 8, kTensorRawData = 9;
constexpr uint64_t kDataFloat = 1, kDataInt64 = 7;
// ValueInfoProto, TypeProto, TypeProto.Tensor, TensorShapeProto(.Dimension)
constexpr uint32_t kValueName = 1, kValueType = 2;
constexpr uint32_t kTypeTensorType = 1;
constexpr uint32_t kTensorTypeElem = 1, kTensorTypeShape = 2;
constexpr uint32_t kShapeDim = 1;
constexpr uint32_t kDimValue = 1, kDimParam = 2;

// Every attribute lfd writes is one int (transB, axis, keepdims, to).
struct Attribute {
  std::string name;
  int64_t i = 0;
};

Attribute attr_int(const char* name, int64_t v) { return Attribute{name, v}; }

struct Node {
  std::string op;
  std::vector<std::string> inputs;
  std::string output;
  std::vector<Attribute> attributes;
};

// The graph being built: nodes in execution order, initializers already
// encoded. Every value gets a unique name "<hint>_<k>".
class GraphBuilder {
 public:
  // Float initializers: a tensor of shape `dims` holding n values, a vector,
  // a scalar (rank 0). Each returns the initializer's name.
  std::string constant(const std::string& hint, const std::vector<int64_t>& dims, const float* data,
                       size_t n) {
    std::vector<uint8_t> raw;
    raw.reserve(4 * n);
    for (size_t i = 0; i < n; ++i) append_float32_le(raw, data[i]);
    return initializer(hint, dims, kDataFloat, raw);
  }
  std::string constant(const std::string& hint, const std::vector<float>& v) {
    return constant(hint, {static_cast<int64_t>(v.size())}, v.data(), v.size());
  }
  std::string scalar(const std::string& hint, float v) { return constant(hint, {}, &v, 1); }
  // An int64 vector (Slice's starts, ends, axes).
  std::string constant_int64(const std::string& hint, const std::vector<int64_t>& v) {
    std::vector<uint8_t> raw;
    for (int64_t x : v)
      for (int b = 0; b < 8; ++b)
        raw.push_back(static_cast<uint8_t>(static_cast<uint64_t>(x) >> (8 * b)));
    return initializer(hint, {static_cast<int64_t>(v.size())}, kDataInt64, raw);
  }

  // Adds a node; returns the name of its one output.
  std::string node(const std::string& op, std::vector<std::string> inputs,
                   std::vector<Attribute> attributes = {}) {
    Node n;
    n.op = op;
    n.inputs = std::move(inputs);
    n.output = fresh(op);
    n.attributes = std::move(attributes);
    nodes_.push_back(std::move(n));
    return nodes_.back().output;
  }

  // The GraphProto: input `input` [N, in_dim], the last node's output
  // renamed `output` [N, out_dim].
  ProtoWriter encode(const std::string& input, int64_t in_dim, const std::string& output,
                     int64_t out_dim, const std::string& doc) {
    if (nodes_.empty()) fail(LFD_E_INTERNAL, "ONNX export built an empty graph");
    nodes_.back().output = output;
    ProtoWriter g;
    for (size_t k = 0; k < nodes_.size(); ++k) g.message(kGraphNode, encode_node(nodes_[k], k));
    g.string(kGraphName, "lfd_policy");
    g.append(initializers_);
    g.string(kGraphDocString, doc);
    g.message(kGraphInput, value_info(input, in_dim));
    g.message(kGraphOutput, value_info(output, out_dim));
    return g;
  }

 private:
  std::string fresh(const std::string& hint) { return hint + "_" + std::to_string(counter_++); }

  // A TensorProto with its little-endian values as raw_data.
  std::string initializer(const std::string& hint, const std::vector<int64_t>& dims,
                          uint64_t data_type, const std::vector<uint8_t>& raw) {
    const std::string name = fresh(hint);
    ProtoWriter t;
    for (int64_t d : dims) t.int64(kTensorDims, d);
    t.varint(kTensorDataType, data_type);
    t.string(kTensorName, name);
    t.bytes(kTensorRawData, raw.data(), raw.size());
    initializers_.message(kGraphInitializer, t);
    return name;
  }

  static ProtoWriter encode_node(const Node& n, size_t index) {
    ProtoWriter w;
    for (const std::string& in : n.inputs) w.string(kNodeInput, in);
    w.string(kNodeOutput, n.output);
    w.string(kNodeName, n.op + "_node_" + std::to_string(index));
    w.string(kNodeOpType, n.op);
    for (const Attribute& a : n.attributes) {
      ProtoWriter aw;
      aw.string(kAttrName, a.name);
      aw.varint(kAttrType, kAttrInt);
      aw.int64(kAttrI, a.i);
      w.message(kNodeAttribute, aw);
    }
    return w;
  }

  // A float tensor [N, dim], N a symbolic batch size.
  static ProtoWriter value_info(const std::string& name, int64_t dim) {
    ProtoWriter batch, width, shape, tensor, type, v;
    batch.string(kDimParam, "N");
    width.int64(kDimValue, dim);
    shape.message(kShapeDim, batch);
    shape.message(kShapeDim, width);
    tensor.varint(kTensorTypeElem, kDataFloat);
    tensor.message(kTensorTypeShape, shape);
    type.message(kTypeTensorType, tensor);
    v.string(kValueName, name);
    v.message(kValueType, type);
    return v;
  }

  std::vector<Node> nodes_;
  ProtoWriter initializers_;
  uint64_t counter_ = 0;
};

// No node below broadcasts one computed tensor against another of another
// shape ([N, k] against [N, 1]), and bounds are never constant inputs of
// Max/Min or Clip: OpenCV 4.6's importer refuses both. A row's mean is
// therefore a MatMul by the constant averaging matrix (every entry 1/k),
// which gives [N, k] directly, and a bound is first made a computed tensor
// (x - x) + bound of x's shape.

// Layer norm at opset 13 (LayerNormalization is opset 17), over each row as
// nn::Mlp does: (z - mean) / sqrt(var + eps) * gain + bias, var the biased
// variance.
std::string layer_norm(GraphBuilder& g, const std::string& z, const LayerData& l) {
  const std::vector<float> average(static_cast<size_t>(l.out) * l.out,
                                   1.0f / static_cast<float>(l.out));
  const std::string avg = g.constant("ln_average", {l.out, l.out}, average.data(), average.size());
  const std::string centered = g.node("Sub", {z, g.node("MatMul", {z, avg})});
  const std::string var = g.node("MatMul", {g.node("Mul", {centered, centered}), avg});
  const std::string sd =
      g.node("Sqrt", {g.node("Add", {var, g.scalar("ln_eps", nn::kLayerNormEps)})});
  const std::string normed = g.node("Div", {centered, sd});
  const std::string scaled = g.node("Mul", {normed, g.constant("ln_gain", l.ln_gain)});
  return g.node("Add", {scaled, g.constant("ln_bias", l.ln_bias)});
}

// min(max(x, low), high) per column, exactly (infinite bounds allowed).
std::string clip(GraphBuilder& g, const std::string& x, const std::string& low,
                 const std::string& high) {
  const std::string zero = g.node("Sub", {x, x});
  const std::string above = g.node("Max", {x, g.node("Add", {zero, low})});
  return g.node("Min", {above, g.node("Add", {zero, high})});
}

// The network as Gemm (+ layer norm) + activation per layer.
std::string network(GraphBuilder& g, std::string x, const NetworkData& net) {
  for (const LayerData& l : net.layers) {
    // NetworkData's W is row-major out x in: Gemm's B with transB = 1.
    const std::string w =
        g.constant(net.name + "_w", {l.out, l.in}, l.weight.data(), l.weight.size());
    x = g.node("Gemm", {x, w, g.constant(net.name + "_b", l.bias)}, {attr_int("transB", 1)});
    if (l.layer_norm) x = layer_norm(g, x, l);
    switch (l.activation) {
      case Activation::kIdentity:
        break;
      case Activation::kTanh:
        x = g.node("Tanh", {x});
        break;
      case Activation::kRelu:
        x = g.node("Relu", {x});
        break;
    }
  }
  return x;
}

std::string procedure_refusal(const PolicySnapshot& snap) {
  if (snap.procedure == "vins_shoot")
    return strformat(
        "policy kind 'vins_shoot' (algorithm '%s', VINS's value-guided shooting) cannot be "
        "exported to ONNX: its candidate actions are drawn from a random generator seeded by a "
        "hash of the observation's bytes, which no ONNX operator computes, so no graph would "
        "choose the actions lfd_policy_act chooses (docs/onnx.md)",
        snap.algorithm.c_str());
  return strformat(
      "policy kind '%s' (algorithm '%s', an action procedure) cannot be exported to ONNX: only "
      "policies that act by their network's mean or argmax can (docs/onnx.md)",
      snap.procedure.c_str(), snap.algorithm.c_str());
}

std::string describe(const PolicySnapshot& snap) {
  const char* head = "deterministic";
  switch (snap.head) {
    case HeadKind::kDeterministic:
      break;
    case HeadKind::kGaussian:
      head = "gaussian mean";
      break;
    case HeadKind::kGaussianStateStd:
      head = "gaussian mean (state-dependent std)";
      break;
    case HeadKind::kCategorical:
      head = "categorical argmax";
      break;
  }
  return strformat("lfd policy '%s': obs [N, %u] -> action [N, %u]; %s, %s head%s%s",
                   snap.algorithm.c_str(), snap.obs_dim, snap.act_space.dim,
                   snap.act_space.describe().c_str(), head,
                   snap.obs_shift.empty() ? "" : ", observation normalizer",
                   snap.squash == Squash::kTanh ? ", tanh squash into the bounds" : "");
}

}  // namespace

std::vector<uint8_t> policy_to_onnx(const PolicySnapshot& snap) {
  snap.validate();
  if (snap.act_kind == LFD_ACT_PROCEDURE)
    fail(LFD_E_UNSUPPORTED, "%s", procedure_refusal(snap).c_str());
  const ActionSpace& as = snap.act_space;
  const int64_t act_dim = as.dim;
  GraphBuilder g;
  std::string x = kOnnxInputName;

  // Policy::normalize: clip((obs - shift) * scale, +-clip).
  if (!snap.obs_shift.empty()) {
    x = g.node("Sub", {x, g.constant("obs_shift", snap.obs_shift)});
    x = g.node("Mul", {x, g.constant("obs_scale", snap.obs_scale)});
    x = clip(g, x, g.constant("obs_clip_low", std::vector<float>(snap.obs_dim, -snap.obs_clip)),
             g.constant("obs_clip_high", std::vector<float>(snap.obs_dim, snap.obs_clip)));
  }
  x = network(g, x, *snap.find_network("pi"));

  // Policy::output_to_action.
  if (snap.head == HeadKind::kCategorical) {
    // The first largest logit, as a float index [N, 1].
    x = g.node("ArgMax", {x}, {attr_int("axis", 1), attr_int("keepdims", 1)});
    x = g.node("Cast", {x}, {attr_int("to", static_cast<int64_t>(kDataFloat))});
  } else {
    std::string low_name;
    auto low = [&] {
      if (low_name.empty()) low_name = g.constant("action_low", as.low);
      return low_name;
    };
    if (snap.head == HeadKind::kGaussianStateStd)  // [mean, log_std]: the mean
      x = g.node("Slice",
                 {x, g.constant_int64("mean_start", {0}), g.constant_int64("mean_end", {act_dim}),
                  g.constant_int64("mean_axis", {1})});
    if (snap.squash == Squash::kTanh) {
      // low + (tanh(m) + 1) * (0.5 * (high - low)): the same float operations
      // as the runtime's low + 0.5 * (tanh(m) + 1) * (high - low), since
      // halving is exact.
      std::vector<float> half_range(act_dim);
      for (int64_t i = 0; i < act_dim; ++i) half_range[i] = 0.5f * (as.high[i] - as.low[i]);
      x = g.node("Add", {g.node("Tanh", {x}), g.scalar("one", 1.0f)});
      x = g.node("Mul", {x, g.constant("half_range", half_range)});
      x = g.node("Add", {x, low()});
    }
    if (as.low.size() == as.dim && as.high.size() == as.dim) {  // ActionSpace::clip
      x = clip(g, x, low(), g.constant("action_high", as.high));
    }
  }

  ProtoWriter graph =
      g.encode(kOnnxInputName, snap.obs_dim, kOnnxOutputName, act_dim, describe(snap));
  ProtoWriter model, opset;
  model.int64(kModelIrVersion, kOnnxIrVersion);
  model.string(kModelProducerName, "lfd");
  model.string(kModelProducerVersion,
               strformat("%d.%d.%d", LFD_VERSION_MAJOR, LFD_VERSION_MINOR, LFD_VERSION_PATCH));
  model.string(kModelDocString, describe(snap));
  model.message(kModelGraph, graph);
  opset.string(kOpsetDomain, "");
  opset.int64(kOpsetVersion, kOnnxOpset);
  model.message(kModelOpsetImport, opset);
  std::map<std::string, std::string> props = snap.metadata;
  props["algorithm"] = snap.algorithm;
  for (const auto& kv : props) {
    ProtoWriter e;
    e.string(kEntryKey, "lfd." + kv.first);
    e.string(kEntryValue, kv.second);
    model.message(kModelMetadataProps, e);
  }
  return model.release();
}

void save_policy_onnx(const PolicySnapshot& snap, const std::string& path) {
  const std::vector<uint8_t> bytes = policy_to_onnx(snap);
  write_file_atomic(path, bytes.data(), bytes.size());
}

}  // namespace lfd
