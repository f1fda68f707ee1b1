#include "data/protobuf_wire.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "core/error.h"

namespace lfd {
namespace {

std::vector<uint8_t> varint_bytes(uint64_t v) {
  std::vector<uint8_t> out;
  append_varint(out, v);
  return out;
}

using Bytes = std::vector<uint8_t>;

TEST(ProtobufWire, VarintsAreBase128LittleEndianGroups) {
  EXPECT_EQ(varint_bytes(0), (Bytes{0x00}));
  EXPECT_EQ(varint_bytes(1), (Bytes{0x01}));
  EXPECT_EQ(varint_bytes(127), (Bytes{0x7F}));
  EXPECT_EQ(varint_bytes(128), (Bytes{0x80, 0x01}));
  EXPECT_EQ(varint_bytes(150), (Bytes{0x96, 0x01}));
  EXPECT_EQ(varint_bytes(300), (Bytes{0xAC, 0x02}));
  EXPECT_EQ(varint_bytes(16384), (Bytes{0x80, 0x80, 0x01}));
  EXPECT_EQ(varint_bytes(std::numeric_limits<uint64_t>::max()),
            (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01}));
}

TEST(ProtobufWire, FieldsCarryTheirTagAndWireType) {
  ProtoWriter w;
  w.varint(1, 150);  // the protobuf encoding guide's first example
  EXPECT_EQ(w.buffer(), (Bytes{0x08, 0x96, 0x01}));

  ProtoWriter s;
  s.string(2, "testing");
  EXPECT_EQ(s.buffer(), (Bytes{0x12, 0x07, 't', 'e', 's', 't', 'i', 'n', 'g'}));

  ProtoWriter outer;
  outer.message(3, w);  // a sub-message: length-delimited bytes
  EXPECT_EQ(outer.buffer(), (Bytes{0x1A, 0x03, 0x08, 0x96, 0x01}));

  ProtoWriter big;  // field 16 needs a two-byte tag
  big.varint(16, 1);
  EXPECT_EQ(big.buffer(), (Bytes{0x80, 0x01, 0x01}));
}

TEST(ProtobufWire, NegativeInt64IsTenBytesOfTwosComplement) {
  ProtoWriter w;
  w.int64(1, -1);
  EXPECT_EQ(w.buffer(), (Bytes{0x08, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01}));
}

TEST(ProtobufWire, EmptyAndLongBytesHaveTheirLengthPrefix) {
  ProtoWriter e;
  e.bytes(5, nullptr, 0);
  EXPECT_EQ(e.buffer(), (Bytes{0x2A, 0x00}));
  const std::vector<uint8_t> payload(200, 0xAB);
  ProtoWriter l;
  l.bytes(1, payload.data(), payload.size());
  ASSERT_EQ(l.size(), 3u + 200u);
  EXPECT_EQ(l.buffer()[0], 0x0A);
  EXPECT_EQ(l.buffer()[1], 0xC8);  // 200 = 0b1'1001000
  EXPECT_EQ(l.buffer()[2], 0x01);
  EXPECT_EQ(l.buffer()[3], 0xAB);
}

TEST(ProtobufWire, AppendConcatenatesFields) {
  ProtoWriter a, b;
  a.varint(1, 1);
  b.varint(2, 2);
  a.append(b);
  EXPECT_EQ(a.buffer(), (Bytes{0x08, 0x01, 0x10, 0x02}));
}

TEST(ProtobufWire, FloatsAreLittleEndianIeee754) {
  std::vector<uint8_t> out;
  append_float32_le(out, 1.0f);
  append_float32_le(out, -2.5f);
  EXPECT_EQ(out, (Bytes{0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x20, 0xC0}));
}

TEST(ProtobufWire, FieldNumberZeroAndTooLargeAreRefused) {
  ProtoWriter w;
  try {
    w.varint(0, 1);
    FAIL() << "field 0 was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_INTERNAL);
    EXPECT_NE(std::string(e.what()).find("field number 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(w.varint(1u << 29, 1), Error);
  EXPECT_EQ(w.size(), 0u);  // nothing half-written
  w.varint((1u << 29) - 1, 1);
  EXPECT_EQ(w.size(), 6u);  // a 5-byte tag and the value
}

}  // namespace
}  // namespace lfd
