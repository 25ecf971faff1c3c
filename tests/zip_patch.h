// Damaging zip archives on purpose (tests and fuzz seeds): the offsets of the local header and
// central directory entry of an archive's first member, and little-endian field writes.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace imuposer::test {

constexpr std::uint32_t kLocalHeader = 0x04034b50, kCentralHeader = 0x02014b50;
constexpr std::size_t kLocalUncompressedSize = 22, kCentralUncompressedSize = 24;  // field offsets

inline std::size_t find_signature(const std::vector<std::uint8_t>& b, std::uint32_t sig) {
  for (std::size_t i = 0; i + 4 <= b.size(); ++i)
    if ((b[i] | b[i + 1] << 8 | b[i + 2] << 16 | static_cast<std::uint32_t>(b[i + 3]) << 24) == sig) return i;
  return std::string::npos;
}

inline void put32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}

// The first member's uncompressed size, in both places it is recorded, set to `size`.
inline std::vector<std::uint8_t> with_declared_size(std::vector<std::uint8_t> b, std::uint32_t size) {
  put32(b, find_signature(b, kLocalHeader) + kLocalUncompressedSize, size);
  put32(b, find_signature(b, kCentralHeader) + kCentralUncompressedSize, size);
  return b;
}

// The last data byte before the central directory (of a stored archive: the last member's data) flipped.
inline std::vector<std::uint8_t> with_flipped_data_byte(std::vector<std::uint8_t> b) {
  b[find_signature(b, kCentralHeader) - 1] ^= 0x01;
  return b;
}

}  // namespace imuposer::test
