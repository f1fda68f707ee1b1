#include "data/policy_io.h"

#include "data/fb.h"  // first: disables FlatBuffers' asserts

#include "core/error.h"
#include "data/atomic_file.h"
#include "data/checks.h"
#include "data/envelope.h"
#include "data/fb_convert.h"
#include "schemas/policy_generated.h"

namespace lfd {

std::vector<uint8_t> serialize_policy(const PolicySnapshot& snap) {
  try {
    snap.validate();
  } catch (const Error& e) {
    fail(LFD_E_INVALID_ARGUMENT, "cannot save an invalid policy: %s", e.what());
  }
  const uint64_t estimate =
      4096 + internal::estimate_bytes(snap.networks) + internal::estimate_bytes(snap.metadata) +
      4 * (snap.obs_shift.size() + snap.obs_scale.size()) + 64 * snap.procedure_params.size();
  if (estimate > kMaxPayloadBytes - (uint64_t{64} << 20))
    fail(LFD_E_UNSUPPORTED, "policy takes about %llu bytes, more than one file holds (2 GiB)",
         static_cast<unsigned long long>(estimate));
  using namespace internal;
  FlatBufferBuilder b(4096);
  const auto algorithm = b.CreateString(snap.algorithm);
  const auto space = write_action_space(b, snap.act_space);
  const auto fields = write_fields(b, snap.fields);
  const auto shift =
      snap.obs_shift.empty() ? Offset<Vector<float>>() : b.CreateVector(snap.obs_shift);
  const auto scale =
      snap.obs_scale.empty() ? Offset<Vector<float>>() : b.CreateVector(snap.obs_scale);
  const auto networks = write_networks(b, snap.networks);
  const auto log_std =
      snap.log_std.empty() ? Offset<Vector<float>>() : b.CreateVector(snap.log_std);
  const auto procedure = b.CreateString(snap.procedure);
  std::vector<Offset<fb::NamedDouble>> params;
  for (const auto& kv : snap.procedure_params)
    params.push_back(fb::CreateNamedDouble(b, b.CreateString(kv.first), kv.second));
  const auto params_v = b.CreateVector(params);
  const auto metadata = write_key_values(b, snap.metadata);
  fb::PolicyBuilder t(b);
  t.add_format_version(PolicySnapshot::kFormatVersion);
  t.add_algorithm(algorithm);
  t.add_obs_dim(snap.obs_dim);
  t.add_action_space(space);
  t.add_fields(fields);
  t.add_obs_shift(shift);
  t.add_obs_scale(scale);
  t.add_obs_clip(snap.obs_clip);
  t.add_networks(networks);
  t.add_head(static_cast<fb::HeadKind>(snap.head));
  t.add_squash(static_cast<fb::Squash>(snap.squash));
  t.add_log_std(log_std);
  t.add_act_kind(snap.act_kind);
  t.add_procedure(procedure);
  t.add_procedure_params(params_v);
  t.add_metadata(metadata);
  b.Finish(t.Finish(), fb::PolicyIdentifier());
  return seal_envelope(kKindPolicy, PolicySnapshot::kFormatVersion, b.GetBufferPointer(),
                       b.GetSize());
}

PolicySnapshot parse_policy(const uint8_t* data, size_t size) {
  const char* what = "policy";
  const AlignedBuffer buf = open_envelope(data, size, kKindPolicy, PolicySnapshot::kFormatVersion);
  const fb::Policy* p = internal::verify_root<fb::Policy>(buf, fb::PolicyIdentifier(), what);
  PolicySnapshot s;
  s.format_version = p->format_version();
  if (s.format_version == 0)
    fail(LFD_E_FORMAT, "policy: required field 'format_version' is missing");
  if (s.format_version > PolicySnapshot::kFormatVersion)
    fail(LFD_E_FORMAT, "policy: format_version %u is newer than this lfd reads (%u)",
         s.format_version, PolicySnapshot::kFormatVersion);
  s.algorithm = internal::read_string(p->algorithm(), "policy 'algorithm'", true, kMaxNameBytes);
  s.obs_dim = p->obs_dim();
  if (s.obs_dim == 0) fail(LFD_E_FORMAT, "policy: required field 'obs_dim' is missing");
  s.act_space = internal::read_action_space(p->action_space(), what);
  s.fields = internal::read_fields(p->fields(), what);
  s.obs_shift = internal::read_vector(p->obs_shift());
  s.obs_scale = internal::read_vector(p->obs_scale());
  s.obs_clip = p->obs_clip();
  if (p->networks() == nullptr) fail(LFD_E_FORMAT, "policy: required field 'networks' is missing");
  s.networks = internal::read_networks(p->networks(), what);
  s.head = static_cast<HeadKind>(static_cast<uint8_t>(p->head()));
  s.squash = static_cast<Squash>(static_cast<uint8_t>(p->squash()));
  s.log_std = internal::read_vector(p->log_std());
  s.act_kind = p->act_kind();
  s.procedure = internal::read_string(p->procedure(), "policy 'procedure'", false, kMaxNameBytes);
  if (p->procedure_params() != nullptr) {
    for (flatbuffers::uoffset_t i = 0; i < p->procedure_params()->size(); ++i) {
      const fb::NamedDouble* nd = p->procedure_params()->Get(i);
      std::string key =
          internal::read_string(nd->key(), strformat("policy procedure parameter %u 'key'", i).c_str(),
                            true, kMaxKeyBytes);
      if (!s.procedure_params.emplace(key, nd->value()).second)
        fail(LFD_E_FORMAT, "policy procedure parameter '%s' is given twice", key.c_str());
    }
  }
  s.metadata = internal::read_key_values(p->metadata(), "policy metadata");
  s.validate();
  return s;
}

void save_policy(const PolicySnapshot& snap, const std::string& path) {
  const auto img = serialize_policy(snap);
  write_file_atomic(path, img.data(), img.size());
}

PolicySnapshot load_policy(const std::string& path) {
  const auto bytes = read_file(path);
  try {
    return parse_policy(bytes.data(), bytes.size());
  } catch (const Error& e) {
    throw Error(e.code(), "'" + path + "': " + e.what());
  }
}

}  // namespace lfd
