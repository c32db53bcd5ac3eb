#pragma once
// A message's wire layout and its payload bytes, from the message's own list of fields.
//
// Each message struct lists its fields with `fields(self, visitor)`: visitor(name, member) for
// each field in wire order (MAVLink "Serialization: Field Reordering": the base fields sorted by
// the size of their element type, largest first, stable in XML order), then
// visitor.extensions(), then the MAVLink 2 extension fields in XML order. From that one list
// come the payload's length, the CRC_EXTRA seed ("Serialization: CRC_EXTRA Calculation", over
// the base fields only) and the encoder and decoder, so that they cannot disagree. The tests
// check the lists against an independent implementation and the dialect's XML.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <type_traits>

#include "mavoid/link/crc.hpp"

namespace mavoid::link {

inline constexpr std::size_t kMaxPayloadBytes = 255;

template <class T>
struct FieldType;
template <> struct FieldType<std::uint8_t> { static constexpr std::string_view name = "uint8_t"; };
template <> struct FieldType<std::int8_t> { static constexpr std::string_view name = "int8_t"; };
template <> struct FieldType<char> { static constexpr std::string_view name = "char"; };
template <> struct FieldType<std::uint16_t> { static constexpr std::string_view name = "uint16_t"; };
template <> struct FieldType<std::int16_t> { static constexpr std::string_view name = "int16_t"; };
template <> struct FieldType<std::uint32_t> { static constexpr std::string_view name = "uint32_t"; };
template <> struct FieldType<std::int32_t> { static constexpr std::string_view name = "int32_t"; };
template <> struct FieldType<std::uint64_t> { static constexpr std::string_view name = "uint64_t"; };
template <> struct FieldType<std::int64_t> { static constexpr std::string_view name = "int64_t"; };
template <> struct FieldType<float> { static constexpr std::string_view name = "float"; };
template <> struct FieldType<double> { static constexpr std::string_view name = "double"; };

template <class T>
struct FieldShape {  // a scalar
  using Element = T;
  static constexpr std::size_t count = 0;  // 0: not an array
};
template <class T, std::size_t N>
struct FieldShape<std::array<T, N>> {
  using Element = T;
  static constexpr std::size_t count = N;
};

// What the layout of a message is; computed once per message type.
struct MessageLayout {
  std::size_t base_bytes = 0;   // MAVLink 1 length; the least a MAVLink 2 payload decodes from
  std::size_t total_bytes = 0;  // with the extensions
  std::uint8_t crc_extra = 0;
};

namespace detail {

struct LayoutVisitor {
  std::uint16_t crc;
  bool in_extensions = false;
  MessageLayout layout;
  template <class T>
  void operator()(std::string_view name, const T&) {
    using Shape = FieldShape<T>;
    const std::size_t bytes = sizeof(typename Shape::Element) * (Shape::count == 0 ? 1 : Shape::count);
    layout.total_bytes += bytes;
    if (in_extensions) return;
    layout.base_bytes += bytes;
    crc = crc_accumulate(FieldType<typename Shape::Element>::name, crc);
    crc = crc_accumulate(" ", crc);
    crc = crc_accumulate(name, crc);
    crc = crc_accumulate(" ", crc);
    if (Shape::count != 0) crc = crc_accumulate(static_cast<std::uint8_t>(Shape::count), crc);
  }
  void extensions() { in_extensions = true; }
};

template <std::size_t Bytes> struct Bits;
template <> struct Bits<1> { using type = std::uint8_t; };
template <> struct Bits<2> { using type = std::uint16_t; };
template <> struct Bits<4> { using type = std::uint32_t; };
template <> struct Bits<8> { using type = std::uint64_t; };

// Little-endian on the wire whatever the host.
template <class T>
void put_scalar(std::uint8_t* out, T value) {
  typename Bits<sizeof(T)>::type bits;
  std::memcpy(&bits, &value, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) out[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

template <class T>
T get_scalar(const std::uint8_t* in) {
  using U = typename Bits<sizeof(T)>::type;
  U bits = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) bits = static_cast<U>(bits | static_cast<U>(static_cast<U>(in[i]) << (8 * i)));
  T value;
  std::memcpy(&value, &bits, sizeof(T));
  return value;
}

struct WriteVisitor {
  std::uint8_t* out;
  std::size_t offset = 0;
  template <class T>
  void operator()(std::string_view, const T& value) {
    if constexpr (FieldShape<T>::count == 0) {
      put_scalar(out + offset, value);
      offset += sizeof(T);
    } else {
      for (const auto& element : value) {
        put_scalar(out + offset, element);
        offset += sizeof(element);
      }
    }
  }
  void extensions() {}
};

struct ReadVisitor {
  const std::uint8_t* in;  // at least the message's total_bytes, zero past what was received
  std::size_t offset = 0;
  template <class T>
  void operator()(std::string_view, T& value) {
    if constexpr (FieldShape<T>::count == 0) {
      value = get_scalar<T>(in + offset);
      offset += sizeof(T);
    } else {
      for (auto& element : value) {
        element = get_scalar<typename FieldShape<T>::Element>(in + offset);
        offset += sizeof(element);
      }
    }
  }
  void extensions() {}
};

}  // namespace detail

template <class M>
const MessageLayout& layout_of() {
  static const MessageLayout layout = [] {
    // The seed starts with the message's name and a space.
    detail::LayoutVisitor visitor{crc_accumulate(" ", crc_accumulate(M::kName, kCrcInit)), false, {}};
    const M blank{};
    M::fields(blank, visitor);
    visitor.layout.crc_extra = static_cast<std::uint8_t>((visitor.crc & 0xFF) ^ (visitor.crc >> 8));
    return visitor.layout;
  }();
  return layout;
}

// Writes the full (untruncated) payload into out (at least layout_of<M>().total_bytes).
template <class M>
void write_payload(const M& message, std::uint8_t* out) {
  detail::WriteVisitor visitor{out};
  M::fields(message, visitor);
}

// Reads a payload of `bytes` bytes; the fields past them read as zero (MAVLink 2 truncation
// and absent extensions). Bytes past the message's total length are ignored.
template <class M>
M read_payload(const std::uint8_t* payload, std::size_t bytes) {
  std::array<std::uint8_t, kMaxPayloadBytes> padded{};
  std::memcpy(padded.data(), payload, bytes < padded.size() ? bytes : padded.size());
  M message{};
  detail::ReadVisitor visitor{padded.data()};
  M::fields(message, visitor);
  return message;
}

}  // namespace mavoid::link
