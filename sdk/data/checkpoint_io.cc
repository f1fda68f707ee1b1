#include "data/checkpoint_io.h"

#include "data/fb.h"  // first: disables FlatBuffers' asserts

#include <set>

#include "core/error.h"
#include "data/atomic_file.h"
#include "data/checks.h"
#include "data/envelope.h"
#include "data/fb_convert.h"
#include "schemas/checkpoint_generated.h"

namespace lfd {
namespace {

using namespace internal;

template <typename Slot, typename T>
std::map<std::string, std::vector<T>> read_slots(const Vector<Offset<Slot>>* v, const char* what) {
  std::map<std::string, std::vector<T>> out;
  if (v == nullptr) return out;
  for (flatbuffers::uoffset_t i = 0; i < v->size(); ++i) {
    const Slot* s = v->Get(i);
    std::string key = read_string(
        s->key(), strformat("checkpoint %s slot %u 'key'", what, i).c_str(), true, kMaxKeyBytes);
    if (!out.emplace(key, read_vector(s->values())).second)
      fail(LFD_E_FORMAT, "checkpoint %s slot '%s' is given twice", what, key.c_str());
  }
  return out;
}

template <typename T>
void check_slot_keys(const std::map<std::string, std::vector<T>>& m, const char* what,
                     lfd_status code) {
  for (const auto& kv : m) check_text(kv.first, what, 1, kMaxKeyBytes, code);
}

template <typename T>
uint64_t slot_bytes(const std::map<std::string, std::vector<T>>& m) {
  uint64_t n = 64;
  for (const auto& kv : m) n += 64 + kv.first.size() + sizeof(T) * kv.second.size();
  return n;
}

}  // namespace

void validate_learner_state(const LearnerState& s, lfd_status code) {
  if (s.format_version == 0 || s.format_version > LearnerState::kFormatVersion)
    fail(code, "checkpoint format version %u is not supported (this lfd reads 1..%u)",
         s.format_version, LearnerState::kFormatVersion);
  check_text(s.algorithm, "checkpoint algorithm", 1, kMaxNameBytes, code);
  check_string_map(s.config, "checkpoint config", code);
  check_string_map(s.strings, "checkpoint strings", code);
  check_slot_keys(s.floats, "checkpoint float slot key", code);
  check_slot_keys(s.doubles, "checkpoint double slot key", code);
  check_slot_keys(s.u64s, "checkpoint u64 slot key", code);
  std::set<std::string> names;
  for (const auto& n : s.networks) {
    check_text(n.name, "checkpoint network name", 1, kMaxNameBytes, code);
    if (!names.insert(n.name).second)
      fail(code, "checkpoint has two networks named '%s'", n.name.c_str());
    try {
      n.validate("checkpoint");
    } catch (const Error& e) {
      throw Error(code, e.what());
    }
  }
  for (size_t i = 0; i < s.datasets.size(); ++i) {
    try {
      s.datasets[i].validate();
    } catch (const Error& e) {
      fail(code, "checkpoint dataset %zu: %s", i, e.what());
    }
  }
}

std::vector<uint8_t> serialize_checkpoint(const LearnerState& s) {
  validate_learner_state(s, LFD_E_INVALID_ARGUMENT);
  uint64_t estimate = 4096 + estimate_bytes(s.config) + estimate_bytes(s.strings) +
                      estimate_bytes(s.networks) + slot_bytes(s.floats) + slot_bytes(s.doubles) +
                      slot_bytes(s.u64s);
  for (const auto& ds : s.datasets) {
    estimate += estimate_header_bytes(ds);
    for (const auto& ep : ds.episodes()) estimate += estimate_episode_bytes(ep);
  }
  if (estimate > kMaxPayloadBytes - (uint64_t{64} << 20))
    fail(LFD_E_UNSUPPORTED, "checkpoint takes about %llu bytes, more than one file holds (2 GiB)",
         static_cast<unsigned long long>(estimate));

  FlatBufferBuilder b(4096);
  const auto algorithm = b.CreateString(s.algorithm);
  const auto config = write_key_values(b, s.config);
  const auto networks = write_networks(b, s.networks);
  std::vector<Offset<fb::FloatSlot>> fv;
  for (const auto& kv : s.floats) {
    const auto key = b.CreateString(kv.first);
    fv.push_back(fb::CreateFloatSlot(b, key, b.CreateVector(kv.second)));
  }
  const auto floats = b.CreateVector(fv);
  std::vector<Offset<fb::DoubleSlot>> dv;
  for (const auto& kv : s.doubles) {
    const auto key = b.CreateString(kv.first);
    dv.push_back(fb::CreateDoubleSlot(b, key, b.CreateVector(kv.second)));
  }
  const auto doubles = b.CreateVector(dv);
  std::vector<Offset<fb::U64Slot>> uv;
  for (const auto& kv : s.u64s) {
    const auto key = b.CreateString(kv.first);
    uv.push_back(fb::CreateU64Slot(b, key, b.CreateVector(kv.second)));
  }
  const auto u64s = b.CreateVector(uv);
  const auto strings = write_key_values(b, s.strings);
  std::vector<Offset<fb::Dataset>> dsv;
  for (const auto& ds : s.datasets) {
    ShardInfo one;
    one.total_episodes = ds.episodes().size();
    dsv.push_back(write_dataset(b, ds, 0, ds.episodes().size(), one));
  }
  const auto datasets = b.CreateVector(dsv);
  fb::CheckpointBuilder t(b);
  t.add_format_version(LearnerState::kFormatVersion);
  t.add_algorithm(algorithm);
  t.add_config(config);
  t.add_networks(networks);
  t.add_floats(floats);
  t.add_doubles(doubles);
  t.add_u64s(u64s);
  t.add_strings(strings);
  t.add_datasets(datasets);
  b.Finish(t.Finish(), fb::CheckpointIdentifier());
  return seal_envelope(kKindCheckpoint, LearnerState::kFormatVersion, b.GetBufferPointer(),
                       b.GetSize());
}

LearnerState parse_checkpoint(const uint8_t* data, size_t size) {
  const AlignedBuffer buf =
      open_envelope(data, size, kKindCheckpoint, LearnerState::kFormatVersion);
  const fb::Checkpoint* c =
      verify_root<fb::Checkpoint>(buf, fb::CheckpointIdentifier(), "checkpoint");
  LearnerState s;
  s.format_version = c->format_version();
  if (s.format_version == 0)
    fail(LFD_E_FORMAT, "checkpoint: required field 'format_version' is missing");
  s.algorithm = read_string(c->algorithm(), "checkpoint 'algorithm'", true, kMaxNameBytes);
  s.config = read_key_values(c->config(), "checkpoint config");
  s.networks = read_networks(c->networks(), "checkpoint");
  s.floats = read_slots<fb::FloatSlot, float>(c->floats(), "float");
  s.doubles = read_slots<fb::DoubleSlot, double>(c->doubles(), "double");
  s.u64s = read_slots<fb::U64Slot, uint64_t>(c->u64s(), "u64");
  s.strings = read_key_values(c->strings(), "checkpoint strings");
  if (c->datasets() != nullptr) {
    for (flatbuffers::uoffset_t i = 0; i < c->datasets()->size(); ++i) {
      ShardInfo shard;
      const std::string what = strformat("checkpoint dataset %u", i);
      s.datasets.push_back(read_dataset(c->datasets()->Get(i), &shard, what.c_str()));
      if (shard.count != 1)
        fail(LFD_E_FORMAT, "%s is a shard (%u of %u); checkpoints hold whole datasets",
             what.c_str(), shard.index, shard.count);
    }
  }
  validate_learner_state(s, LFD_E_FORMAT);
  return s;
}

void save_checkpoint(const LearnerState& state, const std::string& path) {
  const auto img = serialize_checkpoint(state);
  write_file_atomic(path, img.data(), img.size());
}

LearnerState load_checkpoint(const std::string& path) {
  const auto bytes = read_file(path);
  try {
    return parse_checkpoint(bytes.data(), bytes.size());
  } catch (const Error& e) {
    throw Error(e.code(), "'" + path + "': " + e.what());
  }
}

}  // namespace lfd
