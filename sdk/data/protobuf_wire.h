// A writer of the protocol buffers wire format (protobuf.dev, "Encoding"),
// just enough to emit messages whose field numbers the caller knows (the ONNX
// export, policy/onnx_export): varints (wire type 0) and length-delimited
// bytes, strings and sub-messages (wire type 2); tensors travel as raw
// little-endian bytes. No reflection, no parsing, no schema: lfd needs to write one small
// message family, and libprotobuf would be a dependency of the core library
// for it (docs/onnx.md, "Encoder").
//
// Fields are written in the order of the calls; a sub-message is a writer of
// its own, appended whole (its length is known then). Everything is
// little-endian as the format says, whatever the host's byte order.
#ifndef LFD_SDK_DATA_PROTOBUF_WIRE_H_
#define LFD_SDK_DATA_PROTOBUF_WIRE_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lfd {

class ProtoWriter {
 public:
  // Wire type 0. Negative int32/int64 values are written as their 64-bit
  // two's complement (10 bytes), as protobuf's int32 and int64 are.
  void varint(uint32_t field, uint64_t value);
  void int64(uint32_t field, int64_t value) { varint(field, static_cast<uint64_t>(value)); }
  // Wire type 2: raw bytes, a UTF-8 string, another message (its length
  // prefix, then its bytes).
  void bytes(uint32_t field, const void* data, size_t size);
  void string(uint32_t field, const std::string& s) { bytes(field, s.data(), s.size()); }
  void message(uint32_t field, const ProtoWriter& m) { bytes(field, m.data(), m.size()); }
  // Appends another writer's fields as they are (concatenated fields of one
  // message type are that message with both sets of fields).
  void append(const ProtoWriter& fields);

  const uint8_t* data() const { return buf_.data(); }
  size_t size() const { return buf_.size(); }
  const std::vector<uint8_t>& buffer() const { return buf_; }
  std::vector<uint8_t> release() { return std::move(buf_); }

 private:
  void tag(uint32_t field, uint32_t wire_type);
  std::vector<uint8_t> buf_;
};

// Appends the base-128 varint of v (1..10 bytes) to out.
void append_varint(std::vector<uint8_t>& out, uint64_t v);
// Appends the 4 little-endian bytes of f's IEEE-754 representation.
void append_float32_le(std::vector<uint8_t>& out, float f);

}  // namespace lfd

#endif  // LFD_SDK_DATA_PROTOBUF_WIRE_H_
