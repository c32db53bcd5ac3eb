#pragma once
// MAVLink frames (MAVLink docs, "Packet Serialization"): MAVLink 2 written, MAVLink 2 and 1
// read; signatures are carried past, not checked (signing is not used on mavoid's links).
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mavoid/link/wire.hpp"

namespace mavoid::link {

inline constexpr std::uint8_t kMagicV2 = 0xFD;
inline constexpr std::uint8_t kMagicV1 = 0xFE;
inline constexpr std::size_t kHeaderBytesV2 = 10;
inline constexpr std::size_t kHeaderBytesV1 = 6;
inline constexpr std::size_t kChecksumBytes = 2;
inline constexpr std::size_t kSignatureBytes = 13;
inline constexpr std::uint8_t kIncompatSigned = 0x01;  // the only incompat flag MAVLink 2 defines
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytesV2 + kMaxPayloadBytes + kChecksumBytes + kSignatureBytes;

struct FrameHeader {
  std::uint8_t sequence = 0;
  std::uint8_t system_id = 0;
  std::uint8_t component_id = 0;
};

// One frame as read: header fields and the payload as received (MAVLink 2 may have cut
// trailing zeros; the message decoders pad it back).
struct Frame {
  std::uint8_t version = 2;  // 1 or 2
  std::uint8_t incompat_flags = 0;
  std::uint8_t compat_flags = 0;
  FrameHeader header;
  std::uint32_t message_id = 0;
  std::uint8_t payload_bytes = 0;
  std::array<std::uint8_t, kMaxPayloadBytes> payload{};
  // The frame's bytes as they came, signature and all (what a .tlog records).
  std::array<std::uint8_t, kMaxFrameBytes> bytes{};
  std::uint16_t size = 0;
  [[nodiscard]] bool is_signed() const { return (incompat_flags & kIncompatSigned) != 0; }
  [[nodiscard]] std::span<const std::uint8_t> view() const { return {bytes.data(), size}; }
};

// Bytes of one frame, with no heap.
struct EncodedFrame {
  std::array<std::uint8_t, kMaxFrameBytes> bytes{};
  std::size_t size = 0;
  [[nodiscard]] std::span<const std::uint8_t> view() const { return {bytes.data(), size}; }
};

// A MAVLink 2 frame around a full payload: trailing zero bytes are cut, down to one byte as
// the reference C library keeps ("Payload truncation"); the checksum covers the header after
// the magic byte, the payload, then crc_extra.
EncodedFrame encode_payload(std::uint32_t message_id, std::uint8_t crc_extra, const std::uint8_t* payload,
                            std::size_t payload_bytes, const FrameHeader& header);

template <class M>
EncodedFrame encode_frame(const M& message, const FrameHeader& header) {
  const MessageLayout& layout = layout_of<M>();
  std::array<std::uint8_t, kMaxPayloadBytes> payload{};
  write_payload(message, payload.data());
  return encode_payload(M::kId, layout.crc_extra, payload.data(), layout.total_bytes, header);
}

// What a parser dropped, and why. One broken frame counts once, however many false starts
// the resynchronisation finds inside it.
struct ParserCounts {
  std::uint64_t frames = 0;             // delivered
  std::uint64_t bad_checksum = 0;       // damaged frames, or a magic byte that began none
  std::uint64_t unknown_message = 0;    // an id this side cannot check (no CRC_EXTRA): dropped,
                                        // and looked into again for a frame that starts inside
  std::uint64_t unsupported_flags = 0;  // incompat flags other than signing: dropped as the spec asks
  std::uint64_t bytes_skipped = 0;      // bytes that were not part of a frame delivered or dropped whole
};

// Splits a byte stream (serial, or UDP datagrams one after another) into frames. On a bad
// checksum it looks again from the byte after the false start, so a damaged or truncated frame
// costs only itself. Fixed memory; never throws on any input.
class FrameParser {
 public:
  // Calls on_frame(const Frame&) for each good frame of a known message.
  template <class OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    while (!bytes.empty()) {
      const std::size_t take = std::min(bytes.size(), buffer_.size() - size_);
      std::copy_n(bytes.begin(), take, buffer_.begin() + static_cast<std::ptrdiff_t>(size_));
      size_ += take;
      bytes = bytes.subspan(take);
      while (const Frame* frame = next()) on_frame(*frame);
    }
  }
  // MAVLink over UDP sends whole frames in a datagram: after one, no frame waits for more
  // bytes, so a frame cut short is dropped (counted as bad) and what follows it is read.
  template <class OnFrame>
  void end_of_datagram(OnFrame&& on_frame) {
    flushing_ = true;
    while (const Frame* frame = next()) on_frame(*frame);
    flushing_ = false;
    quiet_bytes_ = 0;  // what the next datagram holds is new
  }
  template <class OnFrame>
  void feed_datagram(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    feed(bytes, on_frame);
    end_of_datagram(on_frame);
  }
  [[nodiscard]] const ParserCounts& counts() const { return counts_; }
  // Bytes held waiting for the rest of a frame.
  [[nodiscard]] std::size_t pending_bytes() const { return size_; }

 private:
  const Frame* next();  // the next good frame in the buffer, or null when more bytes are needed
  void drop(std::size_t bytes, bool skipped);
  void count_bad(std::size_t claimed_bytes, std::uint64_t& counter);

  std::array<std::uint8_t, 2 * kMaxFrameBytes> buffer_{};
  std::size_t size_ = 0;
  std::size_t quiet_bytes_ = 0;  // still inside a frame already counted as bad
  bool flushing_ = false;        // no more bytes will come for what is held
  Frame frame_;
  ParserCounts counts_;
};

}  // namespace mavoid::link
