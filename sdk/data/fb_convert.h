// Internal to sdk/data: conversion between lfd's plain data types and the
// FlatBuffers tables shared by the three file kinds (spaces, fields, key/value
// lists, networks, datasets), and the Verifier run with lfd's limits.
// Readers never trust the buffer: each throws LFD_E_FORMAT naming the field.
#ifndef LFD_SDK_DATA_FB_CONVERT_H_
#define LFD_SDK_DATA_FB_CONVERT_H_

#include "data/fb.h"  // first: disables FlatBuffers' asserts

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/dataset.h"
#include "data/envelope.h"
#include "nn/network_data.h"
#include "schemas/dataset_generated.h"
#include "schemas/policy_generated.h"

namespace lfd {
namespace internal {

using flatbuffers::FlatBufferBuilder;
using flatbuffers::Offset;
using flatbuffers::Vector;

constexpr flatbuffers::uoffset_t kMaxDepth = 32;

// Runs the Verifier (depth <= kMaxDepth, tables <= size / 8 + 64, alignment
// checked, identifier checked) and returns the root table.
template <typename T>
const T* verify_root(const AlignedBuffer& buf, const char* identifier, const char* what) {
  flatbuffers::Verifier::Options opts;
  opts.max_depth = kMaxDepth;
  opts.max_tables = static_cast<flatbuffers::uoffset_t>(buf.size() / 8 + 64);
  opts.check_alignment = true;
  flatbuffers::Verifier v(buf.data(), buf.size(), opts);
  if (!v.VerifyBuffer<T>(identifier))
    fail(LFD_E_FORMAT,
         "%s: the FlatBuffer payload fails verification (bad offsets, sizes, "
         "nesting or identifier)",
         what);
  return flatbuffers::GetRoot<T>(buf.data());
}

// A string field; absent gives "" unless required. Checked as clean UTF-8
// text of at most max_bytes bytes.
std::string read_string(const flatbuffers::String* s, const char* what, bool required,
                        size_t max_bytes);

// Copies a vector of scalars. The Verifier checks the alignment of the
// length but not of 8-byte elements, so the bytes are copied, never loaded
// as typed values in place.
template <typename T>
std::vector<T> read_vector(const Vector<T>* v) {
  if (v == nullptr) return {};
  std::vector<T> out(v->size());
  const uint8_t* src = v->Data();
#if FLATBUFFERS_LITTLEENDIAN
  if (!out.empty()) std::memcpy(out.data(), src, out.size() * sizeof(T));
#else
  for (size_t i = 0; i < out.size(); ++i) {
    T x;
    std::memcpy(&x, src + i * sizeof(T), sizeof(T));
    out[i] = flatbuffers::EndianScalar(x);
  }
#endif
  return out;
}

ActionSpace read_action_space(const fb::ActionSpace* s, const char* what);
std::vector<ObsField> read_fields(const Vector<Offset<fb::ObsField>>* v, const char* what);
// Keys unique; `what` names the list ("dataset metadata").
std::map<std::string, std::string> read_key_values(const Vector<Offset<fb::KeyValue>>* v,
                                                   const char* what);
NetworkData read_network(const fb::Network* n, const char* what);
std::vector<NetworkData> read_networks(const Vector<Offset<fb::Network>>* v, const char* what);

Offset<fb::ActionSpace> write_action_space(FlatBufferBuilder& b, const ActionSpace& s);
Offset<Vector<Offset<fb::ObsField>>> write_fields(FlatBufferBuilder& b,
                                                  const std::vector<ObsField>& f);
Offset<Vector<Offset<fb::KeyValue>>> write_key_values(FlatBufferBuilder& b,
                                                      const std::map<std::string, std::string>& m);
Offset<Vector<Offset<fb::Network>>> write_networks(FlatBufferBuilder& b,
                                                   const std::vector<NetworkData>& n);

// Bytes a network or key/value list takes in a buffer, generously rounded up;
// used to refuse data that would exceed the 2 GiB FlatBuffers limit before
// building it.
uint64_t estimate_bytes(const std::vector<NetworkData>& n);
uint64_t estimate_bytes(const std::map<std::string, std::string>& m);

// Which part of a sharded dataset a Dataset table holds.
struct ShardInfo {
  uint32_t index = 0;
  uint32_t count = 1;
  uint64_t set_id = 0;
  uint64_t total_episodes = 0;
};

// Writes the dataset's spaces, fields, metadata and episodes [first, last).
Offset<fb::Dataset> write_dataset(FlatBufferBuilder& b, const Dataset& ds, size_t first,
                                  size_t last, const ShardInfo& shard);
// Reads and fully checks a Dataset table (ends with Dataset::validate).
Dataset read_dataset(const fb::Dataset* t, ShardInfo* shard, const char* what);
uint64_t estimate_episode_bytes(const Episode& ep);
uint64_t estimate_header_bytes(const Dataset& ds);

}  // namespace internal
}  // namespace lfd

#endif  // LFD_SDK_DATA_FB_CONVERT_H_
