#include "data/fb_convert.h"

#include <cmath>

#include "data/checks.h"
#include "data/dataset_io.h"

namespace lfd {
namespace internal {
namespace {

Offset<Vector<float>> maybe_floats(FlatBufferBuilder& b, const std::vector<float>& v) {
  return v.empty() ? Offset<Vector<float>>() : b.CreateVector(v);
}

// Rethrows any lfd::Error as LFD_E_FORMAT with a prefix, for checks written
// for callers (INVALID_ARGUMENT, DIMENSION, NUMERIC) applied to a file.
template <typename F>
void as_format(const char* prefix, F&& f) {
  try {
    f();
  } catch (const Error& e) {
    if (e.code() == LFD_E_FORMAT) throw;
    throw Error(LFD_E_FORMAT, std::string(prefix) + ": " + e.what());
  }
}

}  // namespace

std::string read_string(const flatbuffers::String* s, const char* what, bool required,
                        size_t max_bytes) {
  if (s == nullptr) {
    if (required) fail(LFD_E_FORMAT, "required field %s is missing", what);
    return std::string();
  }
  std::string out(s->data(), s->size());
  check_text(out, what, required ? 1 : 0, max_bytes, LFD_E_FORMAT);
  return out;
}

ActionSpace read_action_space(const fb::ActionSpace* s, const char* what) {
  if (s == nullptr) fail(LFD_E_FORMAT, "%s: required field 'action_space' is missing", what);
  ActionSpace out;
  out.kind = static_cast<uint32_t>(s->kind());
  out.dim = s->dim();
  out.n = s->n();
  out.low = read_vector(s->low());
  out.high = read_vector(s->high());
  check_action_space(out, what, LFD_E_FORMAT);
  return out;
}

std::vector<ObsField> read_fields(const Vector<Offset<fb::ObsField>>* v, const char* what) {
  std::vector<ObsField> out;
  if (v == nullptr) return out;
  for (flatbuffers::uoffset_t i = 0; i < v->size(); ++i) {
    const fb::ObsField* f = v->Get(i);
    ObsField o;
    o.name = read_string(f->name(), strformat("%s field %u 'name'", what, i).c_str(), true,
                         kMaxNameBytes);
    o.offset = f->offset();
    o.size = f->size();
    out.push_back(std::move(o));
  }
  return out;
}

std::map<std::string, std::string> read_key_values(const Vector<Offset<fb::KeyValue>>* v,
                                                   const char* what) {
  std::map<std::string, std::string> out;
  if (v == nullptr) return out;
  for (flatbuffers::uoffset_t i = 0; i < v->size(); ++i) {
    const fb::KeyValue* kv = v->Get(i);
    std::string key =
        read_string(kv->key(), strformat("%s entry %u 'key'", what, i).c_str(), true, kMaxKeyBytes);
    std::string value = read_string(
        kv->value(), strformat("%s '%s' value", what, key.c_str()).c_str(), false, kMaxValueBytes);
    if (!out.emplace(key, std::move(value)).second)
      fail(LFD_E_FORMAT, "%s has the key '%s' twice", what, key.c_str());
  }
  return out;
}

NetworkData read_network(const fb::Network* n, const char* what) {
  NetworkData out;
  out.name =
      read_string(n->name(), strformat("%s network 'name'", what).c_str(), true, kMaxNameBytes);
  if (n->layers() == nullptr || n->layers()->size() == 0)
    fail(LFD_E_FORMAT, "%s: network '%s' has no 'layers'", what, out.name.c_str());
  for (flatbuffers::uoffset_t k = 0; k < n->layers()->size(); ++k) {
    const fb::Layer* l = n->layers()->Get(k);
    LayerData d;
    d.in = l->in_dim();
    d.out = l->out_dim();
    d.activation = static_cast<Activation>(static_cast<uint8_t>(l->activation()));
    d.layer_norm = l->layer_norm();
    if (l->weight() == nullptr || l->bias() == nullptr)
      fail(LFD_E_FORMAT, "%s: network '%s' layer %u: required field '%s' is missing", what,
           out.name.c_str(), k, l->weight() == nullptr ? "weight" : "bias");
    d.weight = read_vector(l->weight());
    d.bias = read_vector(l->bias());
    d.ln_gain = read_vector(l->ln_gain());
    d.ln_bias = read_vector(l->ln_bias());
    out.layers.push_back(std::move(d));
  }
  out.validate(what);
  return out;
}

std::vector<NetworkData> read_networks(const Vector<Offset<fb::Network>>* v, const char* what) {
  std::vector<NetworkData> out;
  if (v == nullptr) return out;
  for (flatbuffers::uoffset_t i = 0; i < v->size(); ++i)
    out.push_back(read_network(v->Get(i), what));
  return out;
}

Offset<fb::ActionSpace> write_action_space(FlatBufferBuilder& b, const ActionSpace& s) {
  const auto low = maybe_floats(b, s.low);
  const auto high = maybe_floats(b, s.high);
  return fb::CreateActionSpace(b, static_cast<fb::SpaceKind>(s.kind), s.dim, s.n, low, high);
}

Offset<Vector<Offset<fb::ObsField>>> write_fields(FlatBufferBuilder& b,
                                                  const std::vector<ObsField>& fields) {
  std::vector<Offset<fb::ObsField>> v;
  for (const auto& f : fields)
    v.push_back(fb::CreateObsField(b, b.CreateString(f.name), f.offset, f.size));
  return b.CreateVector(v);
}

Offset<Vector<Offset<fb::KeyValue>>> write_key_values(FlatBufferBuilder& b,
                                                      const std::map<std::string, std::string>& m) {
  std::vector<Offset<fb::KeyValue>> v;
  for (const auto& kv : m) {
    const auto key = b.CreateString(kv.first);
    const auto value = b.CreateString(kv.second);
    v.push_back(fb::CreateKeyValue(b, key, value));
  }
  return b.CreateVector(v);
}

Offset<Vector<Offset<fb::Network>>> write_networks(FlatBufferBuilder& b,
                                                   const std::vector<NetworkData>& nets) {
  std::vector<Offset<fb::Network>> nv;
  for (const auto& n : nets) {
    std::vector<Offset<fb::Layer>> lv;
    for (const auto& l : n.layers) {
      const auto w = b.CreateVector(l.weight);
      const auto bias = b.CreateVector(l.bias);
      const auto g = maybe_floats(b, l.ln_gain);
      const auto lb = maybe_floats(b, l.ln_bias);
      lv.push_back(fb::CreateLayer(b, l.in, l.out, static_cast<fb::Activation>(l.activation),
                                   l.layer_norm, w, bias, g, lb));
    }
    const auto name = b.CreateString(n.name);
    const auto layers = b.CreateVector(lv);
    nv.push_back(fb::CreateNetwork(b, name, layers));
  }
  return b.CreateVector(nv);
}

uint64_t estimate_bytes(const std::vector<NetworkData>& nets) {
  uint64_t n = 64;
  for (const auto& net : nets) {
    n += 64 + net.name.size() + 4 * net.num_parameters() + 128 * net.layers.size();
  }
  return n;
}

uint64_t estimate_bytes(const std::map<std::string, std::string>& m) {
  uint64_t n = 64;
  for (const auto& kv : m) n += 48 + kv.first.size() + kv.second.size();
  return n;
}

uint64_t estimate_episode_bytes(const Episode& ep) {
  return 128 + ep.source.size() + 4 * (ep.obs.size() + ep.act.size() + ep.rew.size());
}

uint64_t estimate_header_bytes(const Dataset& ds) {
  uint64_t n = 1024 + estimate_bytes(ds.metadata()) +
               8 * (ds.action_space().low.size() + ds.action_space().high.size()) +
               8 * (ds.obs_low().size() + ds.obs_high().size()) + ds.env().size();
  for (const auto& f : ds.fields()) n += 48 + f.name.size();
  return n;
}

Offset<fb::Dataset> write_dataset(FlatBufferBuilder& b, const Dataset& ds, size_t first,
                                  size_t last, const ShardInfo& shard) {
  std::vector<Offset<fb::Episode>> eps;
  eps.reserve(last - first);
  for (size_t i = first; i < last; ++i) {
    const Episode& ep = ds.episodes()[i];
    const auto obs = b.CreateVector(ep.obs);
    const auto act = b.CreateVector(ep.act);
    const auto rew = b.CreateVector(ep.rew);
    const auto source = b.CreateString(ep.source);
    eps.push_back(fb::CreateEpisode(b, ep.quality_level, obs, act, rew, ep.end_flags, ep.success(),
                                    ep.episode_return(), source));
  }
  const auto episodes = b.CreateVector(eps);
  const auto fields = write_fields(b, ds.fields());
  const auto metadata = write_key_values(b, ds.metadata());
  const auto space = write_action_space(b, ds.action_space());
  Offset<fb::ObservationSpace> obs_space;
  if (!ds.obs_low().empty())
    obs_space = fb::CreateObservationSpace(b, maybe_floats(b, ds.obs_low()),
                                           maybe_floats(b, ds.obs_high()));
  const auto env = ds.env().empty() ? Offset<flatbuffers::String>() : b.CreateString(ds.env());
  fb::DatasetBuilder t(b);
  t.add_format_version(kDatasetFormatVersion);
  t.add_obs_dim(ds.obs_dim());
  t.add_action_space(space);
  t.add_fields(fields);
  t.add_episodes(episodes);
  t.add_metadata(metadata);
  t.add_shard_index(shard.index);
  t.add_shard_count(shard.count);
  t.add_shard_set_id(shard.set_id);
  t.add_total_episodes(shard.total_episodes);
  if (!obs_space.IsNull()) t.add_observation_space(obs_space);
  if (!env.IsNull()) t.add_env(env);
  return t.Finish();
}

Dataset read_dataset(const fb::Dataset* t, ShardInfo* shard, const char* what) {
  const uint32_t version = t->format_version();
  if (version == 0) fail(LFD_E_FORMAT, "%s: required field 'format_version' is missing", what);
  if (version > kDatasetFormatVersion)
    fail(LFD_E_FORMAT, "%s: format_version %u is newer than this lfd reads (%u)", what, version,
         kDatasetFormatVersion);
  const uint32_t obs_dim = t->obs_dim();
  if (obs_dim == 0) fail(LFD_E_FORMAT, "%s: required field 'obs_dim' is missing", what);
  if (obs_dim > kMaxDim)
    fail(LFD_E_FORMAT, "%s: obs_dim is %u, expected 1..%u", what, obs_dim, kMaxDim);
  const ActionSpace space = read_action_space(t->action_space(), what);
  Dataset ds(obs_dim, space);
  ds.fields() = read_fields(t->fields(), what);
  if (const fb::ObservationSpace* os = t->observation_space()) {
    std::vector<float> low = read_vector(os->low()), high = read_vector(os->high());
    check_bounds(low, high, obs_dim, strformat("%s observation", what).c_str(), LFD_E_FORMAT);
    ds.set_observation_bounds(std::move(low), std::move(high));
  }
  ds.set_env(read_string(t->env(), "dataset 'env'", false, kMaxSourceBytes));
  ds.metadata() = read_key_values(t->metadata(), strformat("%s metadata", what).c_str());
  if (t->episodes() != nullptr) {
    for (flatbuffers::uoffset_t i = 0; i < t->episodes()->size(); ++i) {
      const fb::Episode* e = t->episodes()->Get(i);
      const char* missing = e->obs() == nullptr   ? "obs"
                            : e->act() == nullptr ? "act"
                            : e->rew() == nullptr ? "rew"
                                                  : nullptr;
      if (missing)
        fail(LFD_E_FORMAT, "%s: episode %u: required field '%s' is missing", what, i, missing);
      Episode ep;
      ep.quality_level = e->quality_level();
      ep.obs = read_vector(e->obs());
      ep.act = read_vector(e->act());
      ep.rew = read_vector(e->rew());
      ep.end_flags = e->end_flags();
      ep.source = read_string(e->source(), "episode 'source'", false, kMaxSourceBytes);
      // The episode's own checks first (dims, finiteness), then the
      // redundant fields against it.
      as_format(what, [&] { ds.add_episode(std::move(ep)); });
      const Episode& got = ds.episodes().back();
      if (e->success() != got.success())
        fail(LFD_E_FORMAT, "%s: episode %u: 'success' is %d but end_flags 0x%x say %d", what, i,
             e->success() ? 1 : 0, got.end_flags, got.success() ? 1 : 0);
      const double r = got.episode_return();
      const double stored = e->episode_return();
      if (!(std::fabs(stored - r) <= 1e-6 * std::fmax(1.0, std::fabs(r))))
        fail(LFD_E_FORMAT, "%s: episode %u: 'episode_return' is %g but its rewards sum to %g", what,
             i, stored, r);
    }
  }
  ShardInfo s;
  s.index = t->shard_index();
  s.count = t->shard_count();
  s.set_id = t->shard_set_id();
  s.total_episodes = t->total_episodes();
  const uint64_t here = ds.episodes().size();
  if (s.count == 0 || s.index >= s.count)
    fail(LFD_E_FORMAT, "%s: shard_index %u is not below shard_count %u", what, s.index, s.count);
  if (s.count == 1 && s.total_episodes != here)
    fail(LFD_E_FORMAT, "%s: total_episodes is %llu but the file holds %llu episodes", what,
         static_cast<unsigned long long>(s.total_episodes), static_cast<unsigned long long>(here));
  if (s.total_episodes < here)
    fail(LFD_E_FORMAT, "%s: total_episodes %llu is below the %llu episodes of this shard", what,
         static_cast<unsigned long long>(s.total_episodes), static_cast<unsigned long long>(here));
  ds.validate();
  if (shard) *shard = s;
  return ds;
}

}  // namespace internal
}  // namespace lfd
