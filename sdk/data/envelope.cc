#include "data/envelope.h"

#include <cstring>
#include <new>

#include "core/error.h"
#include "core/text.h"
#include "data/crc32c.h"

namespace lfd {

const char kKindDataset[5] = "LFDD";
const char kKindPolicy[5] = "LFDP";
const char kKindCheckpoint[5] = "LFDC";

namespace {

const uint8_t kMagic[4] = {0x89, 'L', 'F', 'D'};

void put_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
void put_u64(uint8_t* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint32_t get_u32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
uint64_t get_u64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

bool printable_kind(const uint8_t* p) {
  for (int i = 0; i < 4; ++i)
    if (p[i] < 0x21 || p[i] > 0x7E) return false;
  return true;
}

}  // namespace

AlignedBuffer::AlignedBuffer(const uint8_t* data, size_t size) : size_(size) {
  const size_t n = size / sizeof(Block) + 1;
  blocks_.reset(new Block[n]);
  std::memset(blocks_.get(), 0, n * sizeof(Block));
  if (size) std::memcpy(blocks_.get(), data, size);
}

const char* kind_name(const std::string& kind) {
  if (kind == kKindDataset) return "dataset";
  if (kind == kKindPolicy) return "policy";
  if (kind == kKindCheckpoint) return "checkpoint";
  return "unknown";
}

std::vector<uint8_t> seal_envelope(const char* kind, uint32_t format_version,
                                   const uint8_t* payload, size_t size) {
  if (kind == nullptr || std::strlen(kind) != 4)
    fail(LFD_E_INVALID_ARGUMENT, "envelope kind must have 4 characters");
  if (size > kMaxPayloadBytes)
    fail(LFD_E_INVALID_ARGUMENT, "payload of %zu bytes exceeds the %llu-byte limit of one file",
         size, static_cast<unsigned long long>(kMaxPayloadBytes));
  std::vector<uint8_t> out(kEnvelopeHeaderBytes + size);
  uint8_t* h = out.data();
  std::memcpy(h, kMagic, 4);
  std::memcpy(h + 4, kind, 4);
  put_u32(h + 8, kEnvelopeVersion);
  put_u32(h + 12, format_version);
  put_u64(h + 16, size);
  put_u32(h + 24, crc32c(payload, size));
  put_u32(h + 28, crc32c(h, 28));
  if (size) std::memcpy(h + kEnvelopeHeaderBytes, payload, size);
  return out;
}

EnvelopeHeader read_envelope_header(const uint8_t* data, size_t size) {
  if (data == nullptr && size != 0) fail(LFD_E_INVALID_ARGUMENT, "file image is NULL");
  if (size < kEnvelopeHeaderBytes)
    fail(LFD_E_FORMAT, "not an lfd file: %zu bytes, shorter than the %zu-byte header", size,
         kEnvelopeHeaderBytes);
  if (std::memcmp(data, kMagic, 4) != 0)
    fail(LFD_E_FORMAT, "not an lfd file: the first 4 bytes are not the lfd magic");
  const uint32_t stored_crc = get_u32(data + 28);
  const uint32_t crc = crc32c(data, 28);
  if (stored_crc != crc)
    fail(LFD_E_FORMAT, "corrupt file header: checksum 0x%08x, computed 0x%08x", stored_crc, crc);
  EnvelopeHeader h;
  if (!printable_kind(data + 4)) fail(LFD_E_FORMAT, "corrupt file header: bad file kind");
  h.kind.assign(reinterpret_cast<const char*>(data + 4), 4);
  h.envelope_version = get_u32(data + 8);
  h.format_version = get_u32(data + 12);
  h.payload_size = get_u64(data + 16);
  h.payload_crc = get_u32(data + 24);
  if (h.envelope_version != kEnvelopeVersion)
    fail(LFD_E_FORMAT, "envelope version %u is not supported (this lfd reads version %u)",
         h.envelope_version, kEnvelopeVersion);
  if (h.payload_size > kMaxPayloadBytes)
    fail(LFD_E_FORMAT, "payload length %llu exceeds the %llu-byte limit",
         static_cast<unsigned long long>(h.payload_size),
         static_cast<unsigned long long>(kMaxPayloadBytes));
  const uint64_t have = size - kEnvelopeHeaderBytes;
  if (have < h.payload_size)
    fail(LFD_E_FORMAT, "truncated file: the header announces %llu payload bytes, %llu present",
         static_cast<unsigned long long>(h.payload_size), static_cast<unsigned long long>(have));
  if (have > h.payload_size)
    fail(LFD_E_FORMAT, "%llu unexpected bytes after the %llu-byte payload",
         static_cast<unsigned long long>(have - h.payload_size),
         static_cast<unsigned long long>(h.payload_size));
  return h;
}

AlignedBuffer open_envelope(const uint8_t* data, size_t size, const char* kind,
                            uint32_t max_format_version, EnvelopeHeader* header) {
  EnvelopeHeader h = read_envelope_header(data, size);
  if (h.kind != kind)
    fail(LFD_E_FORMAT, "this is %s %s file (%s), expected %s %s file (%s)",
         indefinite_article(kind_name(h.kind)), kind_name(h.kind), h.kind.c_str(),
         indefinite_article(kind_name(kind)), kind_name(kind), kind);
  if (h.format_version == 0 || h.format_version > max_format_version)
    fail(LFD_E_FORMAT, "%s format version %u is not supported (this lfd reads 1..%u)",
         kind_name(kind), h.format_version, max_format_version);
  const uint8_t* payload = data + kEnvelopeHeaderBytes;
  const size_t n = static_cast<size_t>(h.payload_size);
  const uint32_t crc = crc32c(payload, n);
  if (crc != h.payload_crc)
    fail(LFD_E_FORMAT, "corrupt %s file: payload checksum 0x%08x, computed 0x%08x", kind_name(kind),
         h.payload_crc, crc);
  AlignedBuffer buf(payload, n);
  if (header) *header = h;
  return buf;
}

}  // namespace lfd
