#include "data/envelope.h"

#include <gtest/gtest.h>

#include <cstring>

#include "data/crc32c.h"
#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;

std::vector<uint8_t> payload() {
  std::vector<uint8_t> p(100);
  for (size_t i = 0; i < p.size(); ++i) p[i] = static_cast<uint8_t>(i * 3);
  return p;
}

TEST(Envelope, LayoutIsAsDocumented) {
  const auto p = payload();
  const auto img = seal_envelope(kKindPolicy, 7, p.data(), p.size());
  ASSERT_EQ(img.size(), kEnvelopeHeaderBytes + p.size());
  EXPECT_EQ(img[0], 0x89);
  EXPECT_EQ(std::memcmp(img.data() + 1, "LFD", 3), 0);
  EXPECT_EQ(std::memcmp(img.data() + 4, "LFDP", 4), 0);
  EXPECT_EQ(img[8], 1);   // envelope version, little-endian
  EXPECT_EQ(img[12], 7);  // format version
  EXPECT_EQ(img[16], 100);
  uint32_t crc = 0, hcrc = 0;
  for (int i = 3; i >= 0; --i) crc = (crc << 8) | img[24 + i];
  for (int i = 3; i >= 0; --i) hcrc = (hcrc << 8) | img[28 + i];
  EXPECT_EQ(crc, crc32c(p.data(), p.size()));
  EXPECT_EQ(hcrc, crc32c(img.data(), 28));
  EXPECT_EQ(std::memcmp(img.data() + 32, p.data(), p.size()), 0);
}

TEST(Envelope, OpenReturnsAlignedCopy) {
  const auto p = payload();
  auto img = seal_envelope(kKindDataset, 1, p.data(), p.size());
  // Misalign the input on purpose.
  std::vector<uint8_t> shifted(img.size() + 1);
  std::memcpy(shifted.data() + 1, img.data(), img.size());
  EnvelopeHeader h;
  const AlignedBuffer buf = open_envelope(shifted.data() + 1, img.size(), kKindDataset, 1, &h);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(buf.data()) % 16, 0u);
  ASSERT_EQ(buf.size(), p.size());
  EXPECT_EQ(std::memcmp(buf.data(), p.data(), p.size()), 0);
  EXPECT_EQ(h.kind, "LFDD");
  EXPECT_EQ(h.format_version, 1u);
}

TEST(Envelope, RejectsWrongKindAndVersions) {
  const auto p = payload();
  const auto img = seal_envelope(kKindPolicy, 2, p.data(), p.size());
  expect_error(LFD_E_FORMAT, "expected a dataset file",
               [&] { open_envelope(img.data(), img.size(), kKindDataset, 5); });
  expect_error(LFD_E_FORMAT, "format version 2 is not supported",
               [&] { open_envelope(img.data(), img.size(), kKindPolicy, 1); });
  const auto other = seal_envelope("ABCD", 1, p.data(), p.size());
  expect_error(LFD_E_FORMAT, "this is an unknown file (ABCD), expected a dataset file",
               [&] { open_envelope(other.data(), other.size(), kKindDataset, 5); });
  const auto v0 = seal_envelope(kKindPolicy, 0, p.data(), p.size());
  expect_error(LFD_E_FORMAT, "format version 0",
               [&] { open_envelope(v0.data(), v0.size(), kKindPolicy, 1); });
}

TEST(Envelope, RejectsTruncationTrailingBytesAndGarbage) {
  const auto p = payload();
  auto img = seal_envelope(kKindPolicy, 1, p.data(), p.size());
  expect_error(LFD_E_FORMAT, "truncated",
               [&] { open_envelope(img.data(), img.size() - 1, kKindPolicy, 1); });
  expect_error(LFD_E_FORMAT, "shorter than",
               [&] { open_envelope(img.data(), 31, kKindPolicy, 1); });
  expect_error(LFD_E_FORMAT, "shorter than", [&] { open_envelope(nullptr, 0, kKindPolicy, 1); });
  img.push_back(0);
  expect_error(LFD_E_FORMAT, "unexpected bytes",
               [&] { open_envelope(img.data(), img.size(), kKindPolicy, 1); });
  std::vector<uint8_t> garbage(64, 'x');
  expect_error(LFD_E_FORMAT, "magic",
               [&] { open_envelope(garbage.data(), garbage.size(), kKindPolicy, 1); });
}

TEST(Envelope, RejectsFlippedLengthAndPayload) {
  const auto p = payload();
  auto img = seal_envelope(kKindPolicy, 1, p.data(), p.size());
  img[16] ^= 0x01;  // length 100 -> 101: caught by the header checksum first
  expect_error(LFD_E_FORMAT, "header",
               [&] { open_envelope(img.data(), img.size(), kKindPolicy, 1); });
  img[16] ^= 0x01;
  img[40] ^= 0x10;
  expect_error(LFD_E_FORMAT, "payload checksum",
               [&] { open_envelope(img.data(), img.size(), kKindPolicy, 1); });
}

TEST(Envelope, SealRejectsBadKind) {
  const uint8_t b = 0;
  expect_error(LFD_E_INVALID_ARGUMENT, "4 characters", [&] { seal_envelope("LFD", 1, &b, 1); });
}

TEST(Envelope, KindNames) {
  EXPECT_STREQ(kind_name("LFDD"), "dataset");
  EXPECT_STREQ(kind_name("LFDP"), "policy");
  EXPECT_STREQ(kind_name("LFDC"), "checkpoint");
  EXPECT_STREQ(kind_name("ABCD"), "unknown");
}

}  // namespace
}  // namespace lfd
