// The envelope around every lfd file's FlatBuffer. The FlatBuffers Verifier
// alone accepts many corruptions (a flipped float, a flipped vector length
// that still fits), so every file carries checksums of its header and payload.
//
// Layout, little-endian, kEnvelopeHeaderBytes = 32 bytes then the payload:
//    0  u8[4]  magic          0x89 'L' 'F' 'D'
//    4  u8[4]  kind           "LFDD" dataset | "LFDP" policy | "LFDC" checkpoint
//                             (the payload's FlatBuffers file identifier)
//    8  u32    envelope version (kEnvelopeVersion = 1)
//   12  u32    format version of the payload (= its format_version field)
//   16  u64    payload length in bytes; the file is exactly 32 + length bytes
//   24  u32    CRC-32C of the payload
//   28  u32    CRC-32C of bytes 0..27 (so a flipped length is caught before
//              the length is used)
//   32  payload: one FlatBuffer, at most kMaxPayloadBytes
#ifndef LFD_SDK_DATA_ENVELOPE_H_
#define LFD_SDK_DATA_ENVELOPE_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lfd {

constexpr size_t kEnvelopeHeaderBytes = 32;
constexpr uint32_t kEnvelopeVersion = 1;
// FlatBuffers buffers must stay below 2^31 - 1 bytes.
constexpr uint64_t kMaxPayloadBytes = (uint64_t{1} << 31) - 2;

// File kinds (4 characters each).
extern const char kKindDataset[5];     // "LFDD"
extern const char kKindPolicy[5];      // "LFDP"
extern const char kKindCheckpoint[5];  // "LFDC"

struct EnvelopeHeader {
  std::string kind;  // 4 characters
  uint32_t envelope_version = 0;
  uint32_t format_version = 0;
  uint64_t payload_size = 0;
  uint32_t payload_crc = 0;
};

// A copy of a payload in memory aligned to 16 bytes, as FlatBuffers reads
// 8-byte scalars in place.
class AlignedBuffer {
 public:
  AlignedBuffer() = default;
  AlignedBuffer(const uint8_t* data, size_t size);
  const uint8_t* data() const { return reinterpret_cast<const uint8_t*>(blocks_.get()); }
  size_t size() const { return size_; }

 private:
  struct alignas(16) Block {
    unsigned char b[16];
  };
  std::unique_ptr<Block[]> blocks_;
  size_t size_ = 0;
};

// A whole file image: header + payload. Throws LFD_E_INVALID_ARGUMENT when the
// payload exceeds kMaxPayloadBytes or the kind is not 4 characters.
std::vector<uint8_t> seal_envelope(const char* kind, uint32_t format_version,
                                   const uint8_t* payload, size_t size);

// Checks magic, header checksum, envelope version and that `size` equals
// header + payload length; does not read the payload. Throws LFD_E_FORMAT.
EnvelopeHeader read_envelope_header(const uint8_t* data, size_t size);

// Everything: the header as above, the expected kind, a format version in
// 1..max_format_version, the payload checksum; returns the payload copied
// into an aligned buffer. Throws LFD_E_FORMAT naming the problem.
AlignedBuffer open_envelope(const uint8_t* data, size_t size, const char* kind,
                            uint32_t max_format_version, EnvelopeHeader* header = nullptr);

// "dataset", "policy", "checkpoint" or "unknown" for a kind.
const char* kind_name(const std::string& kind);

}  // namespace lfd

#endif  // LFD_SDK_DATA_ENVELOPE_H_
