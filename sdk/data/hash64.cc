#include "data/hash64.h"

#include "core/error.h"

namespace lfd {
namespace {

constexpr uint64_t kP1 = 0x9E3779B185EBCA87ull;
constexpr uint64_t kP2 = 0xC2B2AE3D27D4EB4Full;
constexpr uint64_t kP3 = 0x165667B19E3779F9ull;
constexpr uint64_t kP4 = 0x85EBCA77C2B2AE63ull;
constexpr uint64_t kP5 = 0x27D4EB2F165667C5ull;

uint64_t rotl(uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }

uint64_t load_le(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

Hash64::Hash64(uint64_t seed) : state_(seed + kP5) {}

void Hash64::word(uint64_t w) {
  uint64_t k = w * kP2;
  k = rotl(k, 31) * kP1;
  state_ ^= k;
  state_ = rotl(state_, 27) * kP1 + kP4;
}

void Hash64::update(const void* data, size_t size) {
  const auto* p = static_cast<const uint8_t*>(data);
  length_ += size;
  while (size > 0 && tail_size_ > 0) {
    tail_[tail_size_++] = *p++;
    --size;
    if (tail_size_ == 8) {
      word(load_le(tail_));
      tail_size_ = 0;
    }
  }
  while (size >= 8) {
    word(load_le(p));
    p += 8;
    size -= 8;
  }
  while (size > 0) {
    tail_[tail_size_++] = *p++;
    --size;
  }
}

void Hash64::u32(uint32_t v) {
  uint8_t b[4];
  for (int i = 0; i < 4; ++i) b[i] = static_cast<uint8_t>(v >> (8 * i));
  update(b, 4);
}

void Hash64::u64(uint64_t v) {
  uint8_t b[8];
  for (int i = 0; i < 8; ++i) b[i] = static_cast<uint8_t>(v >> (8 * i));
  update(b, 8);
}

void Hash64::str(const std::string& s) {
  u64(s.size());
  update(s.data(), s.size());
}

uint64_t Hash64::digest() const {
  uint64_t h = state_;
  if (tail_size_ > 0) {
    uint8_t pad[8] = {};
    for (size_t i = 0; i < tail_size_; ++i) pad[i] = tail_[i];
    uint64_t k = load_le(pad) * kP2;
    h ^= rotl(k, 31) * kP1;
    h = rotl(h, 27) * kP1 + kP4;
  }
  h ^= length_;
  h ^= h >> 33;
  h *= kP2;
  h ^= h >> 29;
  h *= kP3;
  h ^= h >> 32;
  return h;
}

std::string hex64(uint64_t v) { return strformat("%016llx", static_cast<unsigned long long>(v)); }

}  // namespace lfd
