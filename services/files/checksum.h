// CRC-32C (Castagnoli), the checksum of pdsim's checkpoint files: it catches every burst error
// of up to 32 bits and, with the length beside it, a truncated file.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pdsim {

// The CRC-32C of `size` bytes; `crc` continues an earlier call's result over the next bytes.
uint32_t crc32c(const void* data, size_t size, uint32_t crc = 0);
// The same by table, on any processor (crc32c uses the SSE 4.2 instruction where there is one).
uint32_t crc32c_portable(const void* data, size_t size, uint32_t crc = 0);

}  // namespace pdsim
