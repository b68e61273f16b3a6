#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, initial value and final xor 0xFFFFFFFF):
// the one zlib's crc32() computes, implemented with the standard 256-entry table.
#include <cstddef>
#include <cstdint>

namespace marmot::executor {

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace marmot::executor
