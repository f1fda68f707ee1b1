// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the checksum of the
// file envelope. Software slicing-by-8; crc32c("123456789") == 0xE3069283.
#ifndef LFD_SDK_DATA_CRC32C_H_
#define LFD_SDK_DATA_CRC32C_H_

#include <cstddef>
#include <cstdint>

namespace lfd {

// Continues a CRC: crc32c(b, nb, crc32c(a, na)) == crc32c(a||b).
uint32_t crc32c(const void* data, size_t size, uint32_t crc = 0);

}  // namespace lfd

#endif  // LFD_SDK_DATA_CRC32C_H_
