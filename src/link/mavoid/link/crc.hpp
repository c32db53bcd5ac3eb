#pragma once
// The checksum of MAVLink frames: CRC-16/MCRF4XX (the "X.25" CRC of the MAVLink docs, section
// "Serialization: Checksum"): polynomial 0x1021 reflected, initial value 0xFFFF, no final XOR.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace mavoid::link {

inline constexpr std::uint16_t kCrcInit = 0xFFFF;

constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t tmp = static_cast<std::uint8_t>(byte ^ (crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ (tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}

constexpr std::uint16_t crc_accumulate(const std::uint8_t* bytes, std::size_t count, std::uint16_t crc) {
  for (std::size_t i = 0; i < count; ++i) crc = crc_accumulate(bytes[i], crc);
  return crc;
}

constexpr std::uint16_t crc_accumulate(std::string_view text, std::uint16_t crc) {
  for (char c : text) crc = crc_accumulate(static_cast<std::uint8_t>(c), crc);
  return crc;
}

}  // namespace mavoid::link
