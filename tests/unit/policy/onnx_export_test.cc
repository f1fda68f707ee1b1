#include "policy/onnx_export.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "nn/mlp.h"

namespace lfd {
namespace {

// A reader of the protobuf wire format, for the test only: the fields of one
// message in order (varints as values, length-delimited fields as bytes).
struct Field {
  uint32_t number = 0;
  uint32_t wire = 0;
  uint64_t value = 0;
  std::string bytes;
};

uint64_t read_varint(const std::string& m, size_t& pos) {
  uint64_t v = 0;
  for (int shift = 0; pos < m.size() && shift < 64; shift += 7) {
    const uint8_t b = static_cast<uint8_t>(m[pos++]);
    v |= static_cast<uint64_t>(b & 0x7F) << shift;
    if (!(b & 0x80)) return v;
  }
  ADD_FAILURE() << "truncated varint";
  return v;
}

std::vector<Field> fields(const std::string& m) {
  std::vector<Field> out;
  size_t pos = 0;
  while (pos < m.size()) {
    Field f;
    const uint64_t tag = read_varint(m, pos);
    f.number = static_cast<uint32_t>(tag >> 3);
    f.wire = static_cast<uint32_t>(tag & 7);
    if (f.wire == 0) {
      f.value = read_varint(m, pos);
    } else if (f.wire == 2) {
      const uint64_t n = read_varint(m, pos);
      if (n > m.size() - pos) {
        ADD_FAILURE() << "field " << f.number << " runs past the message";
        return out;
      }
      f.bytes = m.substr(pos, n);
      pos += n;
    } else {
      ADD_FAILURE() << "unexpected wire type " << f.wire;
      return out;
    }
    out.push_back(f);
  }
  return out;
}

std::vector<std::string> strings(const std::string& m, uint32_t number) {
  std::vector<std::string> out;
  for (const Field& f : fields(m))
    if (f.number == number && f.wire == 2) out.push_back(f.bytes);
  return out;
}

std::string one(const std::string& m, uint32_t number) {
  const auto all = strings(m, number);
  EXPECT_EQ(all.size(), 1u) << "field " << number;
  return all.empty() ? std::string() : all.front();
}

uint64_t value(const std::string& m, uint32_t number) {
  for (const Field& f : fields(m))
    if (f.number == number && f.wire == 0) return f.value;
  ADD_FAILURE() << "no varint field " << number;
  return 0;
}

std::string model_bytes(const PolicySnapshot& s) {
  const std::vector<uint8_t> b = policy_to_onnx(s);
  return std::string(b.begin(), b.end());
}

// The graph of a model (ModelProto.graph = 7).
std::string graph_of(const std::string& model) { return one(model, 7); }

std::vector<std::string> op_types(const std::string& graph) {
  std::vector<std::string> ops;
  for (const std::string& node : strings(graph, 1)) ops.push_back(one(node, 4));
  return ops;
}

PolicySnapshot snapshot(HeadKind head, Squash squash, ActionSpace as, bool layer_norm = false) {
  PolicySnapshot s;
  s.algorithm = "test";
  s.obs_dim = 3;
  s.act_space = as;
  Rng rng(7);
  nn::MlpSpec spec;
  spec.input_dim = 3;
  spec.hidden = {5};
  spec.layer_norm = layer_norm;
  spec.output_dim = head == HeadKind::kCategorical        ? as.n
                    : head == HeadKind::kGaussianStateStd ? 2 * as.dim
                                                          : as.dim;
  s.networks.push_back(nn::Mlp(spec, rng).to_data("pi"));
  s.head = head;
  s.squash = squash;
  if (head == HeadKind::kGaussian) s.log_std.assign(as.dim, -1.0f);
  s.act_kind = head == HeadKind::kCategorical ? LFD_ACT_ARGMAX : LFD_ACT_MEAN;
  return s;
}

PolicySnapshot vins_snapshot() {
  PolicySnapshot s =
      snapshot(HeadKind::kDeterministic, Squash::kNone, ActionSpace::box(2, {-1, -1}, {1, 1}));
  s.algorithm = "vins";
  s.act_kind = LFD_ACT_PROCEDURE;
  s.procedure = "vins_shoot";
  return s;
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "lfd_onnx_" + std::to_string(::getpid()) + "_" + name;
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(OnnxExport, ModelHeaderNamesTheOpsetAndTheProducer) {
  const std::string m =
      model_bytes(snapshot(HeadKind::kDeterministic, Squash::kNone, ActionSpace::box(2)));
  EXPECT_EQ(value(m, 1), static_cast<uint64_t>(kOnnxIrVersion));  // ir_version
  EXPECT_EQ(one(m, 2), "lfd");                                    // producer_name
  const std::string opset = one(m, 8);                            // opset_import
  EXPECT_EQ(one(opset, 1), "");                                   // the default domain
  EXPECT_EQ(value(opset, 2), static_cast<uint64_t>(kOnnxOpset));
  EXPECT_EQ(kOnnxOpset, 13);
  bool algorithm = false;
  for (const std::string& e : strings(m, 14))  // metadata_props
    if (one(e, 1) == "lfd.algorithm") algorithm = one(e, 2) == "test";
  EXPECT_TRUE(algorithm);
}

TEST(OnnxExport, InputAndOutputAreFloatBatchesWithASymbolicN) {
  const std::string g =
      graph_of(model_bytes(snapshot(HeadKind::kDeterministic, Squash::kNone, ActionSpace::box(2))));
  const std::string in = one(g, 11), out = one(g, 12);
  EXPECT_EQ(one(in, 1), "obs");
  EXPECT_EQ(one(out, 1), "action");
  for (const auto& [vi, width] : {std::make_pair(in, 3u), std::make_pair(out, 2u)}) {
    const std::string tensor = one(one(vi, 2), 1);  // TypeProto.tensor_type
    EXPECT_EQ(value(tensor, 1), 1u);                // elem_type FLOAT
    const auto dims = strings(one(tensor, 2), 1);   // shape.dim
    ASSERT_EQ(dims.size(), 2u);
    EXPECT_EQ(one(dims[0], 2), "N");  // dim_param
    EXPECT_EQ(value(dims[1], 1), width);
  }
}

// Every node reads the input, an initializer or an earlier node's output;
// the last node writes "action"; names are unique.
void expect_well_formed(const std::string& g) {
  std::set<std::string> known = {"obs"};
  for (const std::string& t : strings(g, 5)) EXPECT_TRUE(known.insert(one(t, 8)).second);
  const auto nodes = strings(g, 1);
  ASSERT_FALSE(nodes.empty());
  for (const std::string& n : nodes) {
    for (const std::string& in : strings(n, 1)) EXPECT_TRUE(known.count(in)) << in;
    EXPECT_TRUE(known.insert(one(n, 2)).second);
  }
  EXPECT_EQ(one(nodes.back(), 2), "action");
}

TEST(OnnxExport, NormalizerNetworkTanhSquashAndClipAreNodes) {
  PolicySnapshot s =
      snapshot(HeadKind::kGaussian, Squash::kTanh, ActionSpace::box(2, {-2, 0}, {2, 10}));
  s.obs_shift = {1, 2, 3};
  s.obs_scale = {0.5f, 1, 2};
  const std::string g = graph_of(model_bytes(s));
  expect_well_formed(g);
  const std::vector<std::string> want = {
      "Sub",  "Mul",  "Sub",  "Add", "Max", "Add", "Min",  // normalize and clip to +-obs_clip
      "Gemm", "Tanh", "Gemm",                              // pi: 3 -> 5 (tanh) -> 2
      "Tanh", "Add",  "Mul",  "Add",                       // squash into the bounds
      "Sub",  "Add",  "Max",  "Add", "Min"};               // clip to the bounds
  EXPECT_EQ(op_types(g), want);
}

TEST(OnnxExport, UnboundedDeterministicPolicyIsTheNetworkAlone) {
  const std::string g =
      graph_of(model_bytes(snapshot(HeadKind::kDeterministic, Squash::kNone, ActionSpace::box(2))));
  expect_well_formed(g);
  EXPECT_EQ(op_types(g), (std::vector<std::string>{"Gemm", "Tanh", "Gemm"}));
}

TEST(OnnxExport, GemmWeightsAreTheNetworksRowMajorWeights) {
  const PolicySnapshot s = snapshot(HeadKind::kDeterministic, Squash::kNone, ActionSpace::box(2));
  const std::string g = graph_of(model_bytes(s));
  const LayerData& l0 = s.networks[0].layers[0];
  const std::string first_gemm = strings(g, 1)[0];
  const std::string w_name = strings(first_gemm, 1)[1];
  bool found = false;
  for (const std::string& t : strings(g, 5)) {
    if (one(t, 8) != w_name) continue;
    found = true;
    std::vector<uint64_t> dims;
    for (const Field& f : fields(t))
      if (f.number == 1) dims.push_back(f.value);
    EXPECT_EQ(dims, (std::vector<uint64_t>{l0.out, l0.in}));
    EXPECT_EQ(value(t, 2), 1u);  // FLOAT
    const std::string raw = one(t, 9);
    ASSERT_EQ(raw.size(), l0.weight.size() * 4);
    EXPECT_EQ(std::memcmp(raw.data(), l0.weight.data(), raw.size()), 0);  // x86: little-endian
  }
  EXPECT_TRUE(found);
  // transB = 1: B is [out, in].
  const std::string attr = one(first_gemm, 5);
  EXPECT_EQ(one(attr, 1), "transB");
  EXPECT_EQ(value(attr, 20), 2u);  // INT
  EXPECT_EQ(value(attr, 3), 1u);
}

TEST(OnnxExport, StateStdHeadKeepsTheMeanAndLayerNormIsSpelledOut) {
  const std::string g = graph_of(model_bytes(snapshot(HeadKind::kGaussianStateStd, Squash::kNone,
                                                      ActionSpace::box(2), /*layer_norm=*/true)));
  expect_well_formed(g);
  const std::vector<std::string> want = {"Gemm", "MatMul", "Sub",  "Mul", "MatMul",
                                         "Add",  "Sqrt",   "Div",  "Mul", "Add",  // LN
                                         "Tanh", "Gemm",   "Slice"};
  EXPECT_EQ(op_types(g), want);
}

TEST(OnnxExport, CategoricalPolicyEndsInArgmaxCastToFloat) {
  const std::string g = graph_of(
      model_bytes(snapshot(HeadKind::kCategorical, Squash::kNone, ActionSpace::discrete(4))));
  expect_well_formed(g);
  EXPECT_EQ(op_types(g), (std::vector<std::string>{"Gemm", "Tanh", "Gemm", "ArgMax", "Cast"}));
  const std::string out_dims = one(one(one(one(g, 12), 2), 1), 2);
  EXPECT_EQ(value(strings(out_dims, 1)[1], 1), 1u);  // action [N, 1]
}

TEST(OnnxExport, ExportIsDeterministic) {
  const PolicySnapshot s =
      snapshot(HeadKind::kGaussian, Squash::kTanh, ActionSpace::box(2, {-1, -1}, {1, 1}), true);
  EXPECT_EQ(policy_to_onnx(s), policy_to_onnx(s));
}

TEST(OnnxExport, VinsShootingIsRefusedByName) {
  try {
    policy_to_onnx(vins_snapshot());
    FAIL() << "a vins_shoot policy was exported";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_UNSUPPORTED);
    const std::string msg = e.what();
    EXPECT_NE(msg.find("policy kind 'vins_shoot'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("algorithm 'vins'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("hash of the observation"), std::string::npos) << msg;
  }
}

TEST(OnnxExport, AnyOtherProcedureIsRefusedByName) {
  PolicySnapshot s = vins_snapshot();
  s.algorithm = "planner";
  s.procedure = "mpc_search";
  try {
    policy_to_onnx(s);
    FAIL() << "a procedure policy was exported";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_UNSUPPORTED);
    EXPECT_NE(std::string(e.what()).find("policy kind 'mpc_search' (algorithm 'planner'"),
              std::string::npos)
        << e.what();
  }
}

TEST(OnnxExport, InvalidSnapshotIsAFormatError) {
  PolicySnapshot s = snapshot(HeadKind::kDeterministic, Squash::kNone, ActionSpace::box(2));
  s.networks[0].name = "not_pi";
  try {
    policy_to_onnx(s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_FORMAT);
    EXPECT_NE(std::string(e.what()).find("'pi'"), std::string::npos) << e.what();
  }
}

TEST(OnnxExport, SaveWritesTheModelAndARefusalWritesNothing) {
  const std::string path = temp_path("save.onnx");
  std::remove(path.c_str());
  const PolicySnapshot s = snapshot(HeadKind::kDeterministic, Squash::kNone, ActionSpace::box(2));
  save_policy_onnx(s, path);
  const std::vector<uint8_t> want = policy_to_onnx(s);
  EXPECT_EQ(slurp(path), std::string(want.begin(), want.end()));

  // A refused policy leaves the existing file byte for byte.
  EXPECT_THROW(save_policy_onnx(vins_snapshot(), path), Error);
  EXPECT_EQ(slurp(path), std::string(want.begin(), want.end()));
  std::remove(path.c_str());
  EXPECT_THROW(save_policy_onnx(vins_snapshot(), path), Error);
  EXPECT_FALSE(exists(path));
}

TEST(OnnxExport, UnwritablePathIsAnIoErrorNamingIt) {
  const std::string path = temp_path("no_such_dir") + "/model.onnx";
  try {
    save_policy_onnx(snapshot(HeadKind::kDeterministic, Squash::kNone, ActionSpace::box(2)), path);
    FAIL() << "wrote into a missing directory";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_IO);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(exists(path));
}

}  // namespace
}  // namespace lfd
