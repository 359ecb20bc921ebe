#pragma once
/// CRC-32 (IEEE 802.3, the polynomial and bit order of zlib's crc32 and of `cksum -a crc32b`),
/// for checkpoint checksums.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace pebsim {

namespace detail {
constexpr std::array<std::uint32_t, 256> crc32_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}
inline constexpr std::array<std::uint32_t, 256> crc32_lookup = crc32_table();
}  // namespace detail

/// CRC-32 of `bytes`; pass a previous result as `crc` to continue over more bytes.
inline std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0) {
  crc = ~crc;
  for (const char ch : bytes)
    crc = detail::crc32_lookup[(crc ^ static_cast<unsigned char>(ch)) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

}  // namespace pebsim
