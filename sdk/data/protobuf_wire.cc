#include "data/protobuf_wire.h"

#include <cstring>

#include "core/error.h"

namespace lfd {
namespace {

constexpr uint32_t kVarint = 0, kLengthDelimited = 2;
// Field numbers are 1 .. 2^29 - 1 (19000..19999 are reserved by protobuf but
// still encodable; the caller's schema decides).
constexpr uint32_t kMaxField = (1u << 29) - 1;

}  // namespace

void append_varint(std::vector<uint8_t>& out, uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<uint8_t>(v));
}

void append_float32_le(std::vector<uint8_t>& out, float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(u >> (8 * i)));
}

void ProtoWriter::tag(uint32_t field, uint32_t wire_type) {
  if (field == 0 || field > kMaxField)
    fail(LFD_E_INTERNAL, "protobuf field number %u is outside 1..%u", field, kMaxField);
  append_varint(buf_, (static_cast<uint64_t>(field) << 3) | wire_type);
}

void ProtoWriter::varint(uint32_t field, uint64_t value) {
  tag(field, kVarint);
  append_varint(buf_, value);
}

void ProtoWriter::bytes(uint32_t field, const void* data, size_t size) {
  tag(field, kLengthDelimited);
  append_varint(buf_, size);
  const uint8_t* p = static_cast<const uint8_t*>(data);
  buf_.insert(buf_.end(), p, p + size);
}

void ProtoWriter::append(const ProtoWriter& fields) {
  buf_.insert(buf_.end(), fields.buf_.begin(), fields.buf_.end());
}

}  // namespace lfd
