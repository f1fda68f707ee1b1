#include "data/dataset_io.h"

#include "data/fb.h"  // first: disables FlatBuffers' asserts

#include <atomic>
#include <cstring>

#include "core/error.h"
#include "data/atomic_file.h"
#include "data/envelope.h"
#include "data/fb_convert.h"
#include "data/hash64.h"
#include "schemas/dataset_generated.h"

namespace lfd {
namespace {

std::atomic<uint64_t> g_shard_bytes{0};

void hash_floats(Hash64& h, const std::vector<float>& v) {
  h.u64(v.size());
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  h.update(v.data(), v.size() * sizeof(float));
#else
  for (float f : v) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    h.u32(u);
  }
#endif
}

std::vector<uint8_t> finish_image(flatbuffers::FlatBufferBuilder& b,
                                  flatbuffers::Offset<fb::Dataset> root) {
  b.Finish(root, fb::DatasetIdentifier());
  return seal_envelope(kKindDataset, kDatasetFormatVersion, b.GetBufferPointer(), b.GetSize());
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

// Rethrows with the path in front, keeping the code.
[[noreturn]] void rethrow_with(const std::string& prefix, const Error& e) {
  throw Error(e.code(), prefix + ": " + e.what());
}

}  // namespace

namespace testing {
void set_dataset_shard_bytes(uint64_t bytes) { g_shard_bytes.store(bytes); }
}  // namespace testing

std::string dataset_shard_path(const std::string& path, uint32_t index) {
  return index == 0 ? path : strformat("%s.%u", path.c_str(), index);
}

uint64_t dataset_hash(const Dataset& ds) {
  Hash64 h;
  h.str("lfd dataset digest v1");
  h.u32(ds.obs_dim());
  const ActionSpace& s = ds.action_space();
  h.u32(s.kind);
  h.u32(s.dim);
  h.u32(s.n);
  hash_floats(h, s.low);
  hash_floats(h, s.high);
  h.u64(ds.fields().size());
  for (const auto& f : ds.fields()) {
    h.str(f.name);
    h.u32(f.offset);
    h.u32(f.size);
  }
  // Format version 2's additions, only when present: a dataset without them
  // keeps the digest it had under version 1.
  if (!ds.obs_low().empty()) {
    h.str("observation bounds");
    hash_floats(h, ds.obs_low());
    hash_floats(h, ds.obs_high());
  }
  if (!ds.env().empty()) {
    h.str("env");
    h.str(ds.env());
  }
  h.u64(ds.metadata().size());
  for (const auto& kv : ds.metadata()) {
    h.str(kv.first);
    h.str(kv.second);
  }
  h.u64(ds.episodes().size());
  for (const auto& ep : ds.episodes()) {
    h.u32(static_cast<uint32_t>(ep.quality_level));
    h.u32(ep.end_flags);
    h.str(ep.source);
    hash_floats(h, ep.obs);
    hash_floats(h, ep.act);
    hash_floats(h, ep.rew);
  }
  return h.digest();
}

std::string dataset_digest(const Dataset& ds) { return hex64(dataset_hash(ds)); }

std::vector<std::vector<uint8_t>> serialize_dataset_shards(const Dataset& ds,
                                                           uint64_t shard_bytes) {
  try {
    ds.validate();
  } catch (const Error& e) {
    fail(LFD_E_INVALID_ARGUMENT, "cannot save an invalid dataset: %s", e.what());
  }
  if (shard_bytes == 0 || shard_bytes > kDatasetShardBytes) shard_bytes = kDatasetShardBytes;
  const uint64_t header = internal::estimate_header_bytes(ds);
  if (header > shard_bytes / 2)
    fail(LFD_E_UNSUPPORTED,
         "dataset fields and metadata take about %llu bytes, too many for one "
         "shard of %llu",
         static_cast<unsigned long long>(header), static_cast<unsigned long long>(shard_bytes));
  // Split episodes greedily into shards of at most shard_bytes.
  std::vector<size_t> starts{0};
  uint64_t used = header;
  const auto& eps = ds.episodes();
  for (size_t i = 0; i < eps.size(); ++i) {
    const uint64_t n = internal::estimate_episode_bytes(eps[i]);
    if (header + n > shard_bytes)
      fail(LFD_E_UNSUPPORTED,
           "episode %zu takes about %llu bytes, more than one shard holds (%llu)", i,
           static_cast<unsigned long long>(n), static_cast<unsigned long long>(shard_bytes));
    if (used + n > shard_bytes && i > starts.back()) {
      starts.push_back(i);
      used = header;
    }
    used += n;
  }
  const uint32_t count = static_cast<uint32_t>(starts.size());
  const uint64_t set_id = count > 1 ? dataset_hash(ds) : 0;
  std::vector<std::vector<uint8_t>> out;
  for (uint32_t k = 0; k < count; ++k) {
    const size_t first = starts[k];
    const size_t last = k + 1 < count ? starts[k + 1] : eps.size();
    internal::ShardInfo info;
    info.index = k;
    info.count = count;
    info.set_id = set_id;
    info.total_episodes = eps.size();
    flatbuffers::FlatBufferBuilder b(1024);
    out.push_back(finish_image(b, internal::write_dataset(b, ds, first, last, info)));
  }
  return out;
}

std::vector<uint8_t> serialize_dataset(const Dataset& ds) {
  auto shards = serialize_dataset_shards(ds, kDatasetShardBytes);
  if (shards.size() != 1)
    fail(LFD_E_UNSUPPORTED, "the dataset needs %zu shards of 1.5 GiB; save it to a file instead",
         shards.size());
  return std::move(shards.front());
}

Dataset parse_dataset_shard(const uint8_t* data, size_t size, DatasetShardInfo* info) {
  const AlignedBuffer buf = open_envelope(data, size, kKindDataset, kDatasetFormatVersion);
  const fb::Dataset* root = internal::verify_root<fb::Dataset>(buf, fb::DatasetIdentifier(), "dataset");
  internal::ShardInfo s;
  Dataset ds = internal::read_dataset(root, &s, "dataset");
  if (info) {
    info->index = s.index;
    info->count = s.count;
    info->set_id = s.set_id;
    info->total_episodes = s.total_episodes;
  }
  return ds;
}

Dataset parse_dataset(const uint8_t* data, size_t size) {
  DatasetShardInfo info;
  Dataset ds = parse_dataset_shard(data, size, &info);
  if (info.count != 1)
    fail(LFD_E_FORMAT, "dataset image is shard %u of %u; load the sharded dataset from its files",
         info.index, info.count);
  return ds;
}

void save_dataset(const Dataset& ds, const std::string& path) {
  const auto shards = serialize_dataset_shards(ds, g_shard_bytes.load());
  for (size_t k = shards.size(); k-- > 0;) {
    const auto& img = shards[k];
    write_file_atomic(dataset_shard_path(path, static_cast<uint32_t>(k)), img.data(), img.size());
  }
}

Dataset load_dataset(const std::string& path) {
  DatasetShardInfo first;
  Dataset ds;
  try {
    const auto bytes = read_file(path);
    ds = parse_dataset_shard(bytes.data(), bytes.size(), &first);
  } catch (const Error& e) {
    if (e.code() == LFD_E_IO) throw;
    rethrow_with("'" + path + "'", e);
  }
  if (first.index != 0)
    fail(LFD_E_FORMAT, "'%s' is shard %u of %u of a dataset, not its first file", path.c_str(),
         first.index, first.count);
  if (first.count == 1) return ds;

  Dataset merged = std::move(ds);
  for (uint32_t k = 1; k < first.count; ++k) {
    const std::string p = dataset_shard_path(path, k);
    DatasetShardInfo info;
    Dataset part;
    try {
      const auto bytes = read_file(p);
      part = parse_dataset_shard(bytes.data(), bytes.size(), &info);
    } catch (const Error& e) {
      if (e.code() == LFD_E_IO)
        fail(LFD_E_FORMAT, "'%s' says it has %u shards, but shard %u is unreadable: %s",
             path.c_str(), first.count, k, e.what());
      rethrow_with("'" + p + "'", e);
    }
    const ActionSpace& a = merged.action_space();
    const ActionSpace& b = part.action_space();
    if (info.set_id != first.set_id || info.count != first.count || info.index != k ||
        info.total_episodes != first.total_episodes || part.obs_dim() != merged.obs_dim() ||
        !a.compatible(b) || !same_bits(a.low, b.low) || !same_bits(a.high, b.high) ||
        part.fields() != merged.fields() || part.metadata() != merged.metadata() ||
        !same_bits(part.obs_low(), merged.obs_low()) ||
        !same_bits(part.obs_high(), merged.obs_high()) || part.env() != merged.env())
      fail(LFD_E_FORMAT, "'%s' is not shard %u of the dataset '%s' (it belongs to another save)",
           p.c_str(), k, path.c_str());
    merged.append(std::move(part));
  }
  if (merged.episodes().size() != first.total_episodes)
    fail(LFD_E_FORMAT, "'%s': the shards hold %zu episodes, expected %llu", path.c_str(),
         merged.episodes().size(), static_cast<unsigned long long>(first.total_episodes));
  if (dataset_hash(merged) != first.set_id)
    fail(LFD_E_FORMAT, "'%s': the shards do not add up to the saved dataset (digest mismatch)",
         path.c_str());
  return merged;
}

}  // namespace lfd
