// A streaming 64-bit hash for content digests (dataset_digest). The value for
// given bytes is fixed forever: digests are stored in policy metadata.
// Construction: 8-byte little-endian words mixed with the xxHash64 round and
// avalanche constants; the tail is padded with zeros and the total length is
// mixed in at the end. Not cryptographic.
#ifndef LFD_SDK_DATA_HASH64_H_
#define LFD_SDK_DATA_HASH64_H_

#include <cstddef>
#include <cstdint>
#include <string>

namespace lfd {

class Hash64 {
 public:
  explicit Hash64(uint64_t seed = 0);
  void update(const void* data, size_t size);
  void u32(uint32_t v);
  void u64(uint64_t v);
  // Length (u64) then bytes, so that concatenations cannot collide.
  void str(const std::string& s);
  uint64_t digest() const;

 private:
  void word(uint64_t w);
  uint64_t state_;
  uint64_t length_ = 0;
  uint8_t tail_[8] = {};
  size_t tail_size_ = 0;
};

// 16 lowercase hex digits.
std::string hex64(uint64_t v);

}  // namespace lfd

#endif  // LFD_SDK_DATA_HASH64_H_
