// libFuzzer target: the MAVLink parser and decoders take any bytes, in any chunks, without
// crashing, holding more than one frame's start, or losing a frame's meaning: every frame
// delivered decodes, and its message encoded again gives the same payload (padded to the
// message's length and truncated as a MAVLink 2 sender does) in one frame. The first
// byte picks the chunk size the rest is fed in (0: as one UDP datagram). Seeds in
// corpus/mavlink/ are frames of the messages mavoid sends and reads.
#include <cstdint>
#include <span>

#include "mavoid/link/messages.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mavoid::link;
  if (size == 0) return 0;
  const std::size_t chunk = data[0];
  const std::span<const std::uint8_t> bytes(data + 1, size - 1);
  FrameParser parser;
  auto check = [](const Frame& frame) {
    const auto message = decode(frame);
    if (!message) __builtin_trap();  // the parser delivers only frames of known messages
    const EncodedFrame again = encode_frame(*message, frame.header);
    std::size_t expected = find_message(frame.message_id)->total_bytes;
    while (expected > 1 && frame.payload[expected - 1] == 0) --expected;
    if (again.bytes[1] != expected) __builtin_trap();
    for (std::size_t i = 0; i < expected; ++i)
      if (again.bytes[kHeaderBytesV2 + i] != frame.payload[i]) __builtin_trap();
    FrameParser reparser;
    std::size_t frames = 0;
    reparser.feed_datagram(again.view(), [&](const Frame&) { ++frames; });
    if (frames != 1) __builtin_trap();
  };
  if (chunk == 0) {
    parser.feed_datagram(bytes, check);
  } else {
    for (std::size_t at = 0; at < bytes.size(); at += chunk) {
      parser.feed(bytes.subspan(at, std::min(chunk, bytes.size() - at)), check);
      if (parser.pending_bytes() >= kMaxFrameBytes) __builtin_trap();  // at most one frame's start waits
    }
    parser.end_of_datagram(check);
    if (parser.pending_bytes() != 0) __builtin_trap();
  }
  return 0;
}
