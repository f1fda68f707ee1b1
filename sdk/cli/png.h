// PNG encoding of 8-bit RGB images: the frames `lfd eval --frames` writes.
// The chunks (signature, IHDR, IDAT, IEND) are written here; zlib, already
// a dependency of lfd's dataset formats, gives the deflate stream and the
// CRC-32 of each chunk.
#ifndef LFD_SDK_CLI_PNG_H_
#define LFD_SDK_CLI_PNG_H_

#include <cstdint>
#include <string>

namespace lfd::cli {

// The PNG file of a width x height image, 3 bytes per pixel (red, green,
// blue), rows from the top. Every row is filtered with PNG's "Up" filter.
std::string encode_png(uint32_t width, uint32_t height, const uint8_t* rgb);

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_PNG_H_
