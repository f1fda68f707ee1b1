#include "png.h"

#include <zlib.h>

#include <vector>

#include "handles.h"

namespace lfd::cli {

namespace {

void put32(std::string& out, uint32_t v) {
  out.push_back(static_cast<char>(v >> 24));
  out.push_back(static_cast<char>(v >> 16));
  out.push_back(static_cast<char>(v >> 8));
  out.push_back(static_cast<char>(v));
}

// length, type, data, CRC-32 of type and data
void chunk(std::string& out, const char type[4], const std::string& data) {
  put32(out, static_cast<uint32_t>(data.size()));
  const size_t start = out.size();
  out.append(type, 4);
  out += data;
  const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(out.data() + start),
                          static_cast<uInt>(out.size() - start));
  put32(out, static_cast<uint32_t>(crc));
}

}  // namespace

std::string encode_png(uint32_t width, uint32_t height, const uint8_t* rgb) {
  if (width == 0 || height == 0 || width > (1u << 16) || height > (1u << 16))
    throw Failure(LFD_E_INVALID_ARGUMENT, "a PNG frame of " + std::to_string(width) + "x" +
                                              std::to_string(height) +
                                              " pixels; expected 1..65536 each way");
  const size_t row = size_t{width} * 3;
  // Each row: its filter byte (2 = Up: the difference to the row above,
  // which is zero above the first row), then the filtered bytes.
  std::vector<uint8_t> raw((row + 1) * height);
  for (uint32_t y = 0; y < height; ++y) {
    uint8_t* dst = raw.data() + y * (row + 1);
    const uint8_t* cur = rgb + y * row;
    dst[0] = 2;
    for (size_t i = 0; i < row; ++i)
      dst[1 + i] = static_cast<uint8_t>(cur[i] - (y > 0 ? cur[i - row] : 0));
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(packed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(&packed[0]), &packed_size, raw.data(),
                static_cast<uLong>(raw.size()), Z_DEFAULT_COMPRESSION) != Z_OK)
    throw Failure(LFD_E_OUT_OF_MEMORY, "zlib could not compress a PNG frame");
  packed.resize(packed_size);

  std::string ihdr;
  put32(ihdr, width);
  put32(ihdr, height);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, filters, no interlace
  std::string out("\x89PNG\r\n\x1a\n", 8);
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", packed);
  chunk(out, "IEND", "");
  return out;
}

}  // namespace lfd::cli
