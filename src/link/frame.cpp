#include "mavoid/link/frame.hpp"

#include <cstring>

#include "mavoid/link/messages.hpp"

namespace mavoid::link {

EncodedFrame encode_payload(std::uint32_t message_id, std::uint8_t crc_extra, const std::uint8_t* payload,
                            std::size_t payload_bytes, const FrameHeader& header) {
  std::size_t kept = payload_bytes < kMaxPayloadBytes ? payload_bytes : kMaxPayloadBytes;
  while (kept > 1 && payload[kept - 1] == 0) --kept;
  EncodedFrame out;
  std::uint8_t* b = out.bytes.data();
  b[0] = kMagicV2;
  b[1] = static_cast<std::uint8_t>(kept);
  b[2] = 0;  // incompat flags: not signed
  b[3] = 0;  // compat flags
  b[4] = header.sequence;
  b[5] = header.system_id;
  b[6] = header.component_id;
  b[7] = static_cast<std::uint8_t>(message_id & 0xFF);
  b[8] = static_cast<std::uint8_t>((message_id >> 8) & 0xFF);
  b[9] = static_cast<std::uint8_t>((message_id >> 16) & 0xFF);
  std::memcpy(b + kHeaderBytesV2, payload, kept);
  std::uint16_t crc = crc_accumulate(b + 1, kHeaderBytesV2 - 1 + kept, kCrcInit);
  crc = crc_accumulate(crc_extra, crc);
  b[kHeaderBytesV2 + kept] = static_cast<std::uint8_t>(crc & 0xFF);
  b[kHeaderBytesV2 + kept + 1] = static_cast<std::uint8_t>(crc >> 8);
  out.size = kHeaderBytesV2 + kept + kChecksumBytes;
  return out;
}

void FrameParser::drop(std::size_t bytes, bool skipped) {
  std::memmove(buffer_.data(), buffer_.data() + bytes, size_ - bytes);
  size_ -= bytes;
  if (skipped) counts_.bytes_skipped += bytes;
  quiet_bytes_ = quiet_bytes_ > bytes ? quiet_bytes_ - bytes : 0;
}

void FrameParser::count_bad(std::size_t claimed_bytes, std::uint64_t& counter) {
  if (quiet_bytes_ != 0) return;  // a false start inside a frame already counted
  ++counter;
  quiet_bytes_ = claimed_bytes;
}

const Frame* FrameParser::next() {
  for (;;) {
    std::size_t start = 0;
    while (start < size_ && buffer_[start] != kMagicV2 && buffer_[start] != kMagicV1) ++start;
    if (start > 0) drop(start, true);
    if (size_ == 0) return nullptr;
    if (size_ < 3 && !flushing_) return nullptr;  // magic, length and (MAVLink 2) incompat flags first

    const bool v2 = buffer_[0] == kMagicV2;
    const std::size_t header_bytes = v2 ? kHeaderBytesV2 : kHeaderBytesV1;
    const std::size_t payload_bytes = size_ > 1 ? buffer_[1] : 0;
    const std::uint8_t incompat = v2 && size_ > 2 ? buffer_[2] : 0;
    const std::size_t checked_bytes = header_bytes + payload_bytes;  // the checksum covers [1, checked)
    const std::size_t total = checked_bytes + kChecksumBytes + ((incompat & kIncompatSigned) ? kSignatureBytes : 0);
    if (size_ < total) {
      if (!flushing_) return nullptr;
      count_bad(total, counts_.bad_checksum);  // cut short: the rest will not come
      drop(1, true);
      continue;
    }

    const std::uint32_t id = v2 ? (static_cast<std::uint32_t>(buffer_[7]) | (static_cast<std::uint32_t>(buffer_[8]) << 8) |
                                   (static_cast<std::uint32_t>(buffer_[9]) << 16))
                                : buffer_[5];
    const MessageInfo* info = find_message(id);
    if (info == nullptr) {
      // Without its CRC_EXTRA nothing tells a real frame from a false start, so look again
      // from the next byte; a real frame's inner bytes then stay quiet.
      count_bad(total, counts_.unknown_message);
      drop(1, true);
      continue;
    }
    std::uint16_t crc = crc_accumulate(buffer_.data() + 1, checked_bytes - 1, kCrcInit);
    crc = crc_accumulate(info->crc_extra, crc);
    const auto received = static_cast<std::uint16_t>(buffer_[checked_bytes] | (buffer_[checked_bytes + 1] << 8));
    if (crc != received) {
      count_bad(total, counts_.bad_checksum);
      drop(1, true);
      continue;
    }
    if ((incompat & ~kIncompatSigned) != 0) {
      ++counts_.unsupported_flags;
      drop(total, false);
      continue;
    }
    frame_.version = v2 ? 2 : 1;
    frame_.incompat_flags = incompat;
    frame_.compat_flags = v2 ? buffer_[3] : 0;
    frame_.header = v2 ? FrameHeader{buffer_[4], buffer_[5], buffer_[6]} : FrameHeader{buffer_[2], buffer_[3], buffer_[4]};
    frame_.message_id = id;
    frame_.payload_bytes = static_cast<std::uint8_t>(payload_bytes);
    frame_.payload.fill(0);
    std::memcpy(frame_.payload.data(), buffer_.data() + header_bytes, payload_bytes);
    std::memcpy(frame_.bytes.data(), buffer_.data(), total);
    frame_.size = static_cast<std::uint16_t>(total);
    ++counts_.frames;
    quiet_bytes_ = 0;  // a good frame: whatever began before it was a false start
    drop(total, false);
    return &frame_;
  }
}

}  // namespace mavoid::link
