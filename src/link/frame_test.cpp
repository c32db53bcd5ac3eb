// The MAVLink codec on its own: the checksum and the published CRC_EXTRA values, payload
// truncation, every message through a frame and back over many seeds, and the parser on
// damaged, truncated, foreign and interleaved bytes. The byte-for-byte check against an
// independent implementation is node/crosscheck.mjs.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "mavoid/link/messages.hpp"

namespace mavoid::link {
namespace {

std::vector<std::uint8_t> bytes_of(const EncodedFrame& f) { return {f.bytes.begin(), f.bytes.begin() + static_cast<std::ptrdiff_t>(f.size)}; }

std::vector<Frame> parse_all(FrameParser& parser, const std::vector<std::uint8_t>& bytes) {
  std::vector<Frame> frames;
  parser.feed(bytes, [&](const Frame& f) { frames.push_back(f); });
  return frames;
}

// Random values for every field of a message: integers over their whole range, finite floats,
// text with a zero tail.
struct RandomFill {
  std::mt19937_64& rng;
  template <class T>
  void scalar(T& value) {
    if constexpr (std::is_same_v<T, char>) {
      value = static_cast<char>(std::uniform_int_distribution<int>(32, 126)(rng));
    } else if constexpr (std::is_floating_point_v<T>) {
      value = static_cast<T>(std::uniform_real_distribution<double>(-1e6, 1e6)(rng));
    } else {
      value = static_cast<T>(rng());
      if (rng() % 4 == 0) value = 0;  // zeros, so that truncation is exercised
    }
  }
  template <class T>
  void operator()(std::string_view, T& value) {
    if constexpr (FieldShape<T>::count == 0) {
      scalar(value);
    } else {
      for (auto& element : value) scalar(element);
      if constexpr (std::is_same_v<typename FieldShape<T>::Element, char>) {
        const std::size_t length = rng() % (value.size() + 1);
        for (std::size_t i = length; i < value.size(); ++i) value[i] = 0;
      }
    }
  }
  void extensions() {}
};

template <class M>
M random_message(std::mt19937_64& rng) {
  M m{};
  RandomFill fill{rng};
  M::fields(m, fill);
  return m;
}

TEST(Crc, CheckValueOfCrc16Mcrf4xx) {
  const std::string text = "123456789";
  EXPECT_EQ(crc_accumulate(text, kCrcInit), 0x6F91);
}

TEST(Layout, PublishedLengthsAndCrcExtra) {
  // MAVLINK_MSG_ID_*_LEN, *_MIN_LEN and *_CRC of the MAVLink C headers for common.xml.
  struct Expected { std::string_view name; int crc_extra, base, total; };
  for (const Expected& e : {Expected{"HEARTBEAT", 50, 9, 9}, {"SYS_STATUS", 124, 31, 43}, {"GPS_RAW_INT", 24, 30, 52},
                            {"ATTITUDE", 39, 28, 28}, {"GLOBAL_POSITION_INT", 104, 28, 28},
                            {"MISSION_ITEM_INT", 38, 37, 38}, {"MISSION_COUNT", 221, 4, 9},
                            {"COMMAND_LONG", 152, 33, 33}, {"COMMAND_ACK", 143, 3, 10}, {"PARAM_VALUE", 220, 25, 25},
                            {"STATUSTEXT", 83, 51, 54}, {"DISTANCE_SENSOR", 85, 14, 39}, {"VFR_HUD", 20, 20, 20}}) {
    const MessageInfo* info = find_message(e.name);
    ASSERT_NE(info, nullptr) << e.name;
    EXPECT_EQ(info->crc_extra, e.crc_extra) << e.name;
    EXPECT_EQ(info->base_bytes, e.base) << e.name;
    EXPECT_EQ(info->total_bytes, e.total) << e.name;
  }
}

TEST(Layout, RegistryIsSortedAndUnique) {
  const auto known = known_messages();
  ASSERT_EQ(known.size(), std::variant_size_v<Message>);
  for (std::size_t i = 1; i < known.size(); ++i) EXPECT_LT(known[i - 1].id, known[i].id);
  EXPECT_EQ(find_message(std::uint32_t{9999}), nullptr);
}

TEST(Frame, HeaderFieldsAndTruncation) {
  Heartbeat hb;
  hb.type = 1;  // MAV_TYPE_FIXED_WING
  hb.autopilot = 0;
  hb.mavlink_version = 3;
  const EncodedFrame f = encode_frame(hb, {7, 42, 1});
  const auto b = bytes_of(f);
  ASSERT_EQ(b.size(), 10u + 9u + 2u);
  EXPECT_EQ(b[0], 0xFD);
  EXPECT_EQ(b[1], 9);  // ends with mavlink_version = 3: nothing to cut
  EXPECT_EQ(b[4], 7);
  EXPECT_EQ(b[5], 42);
  EXPECT_EQ(b[6], 1);
  EXPECT_EQ(b[7] | b[8] << 8 | b[9] << 16, 0);

  // Trailing zeros are cut; an all-zero payload keeps one byte, as the C library does.
  MissionItemReached reached;  // seq = 0
  EXPECT_EQ(encode_frame(reached, {}).bytes[1], 1);
  reached.seq = 0x0102;
  EXPECT_EQ(encode_frame(reached, {}).bytes[1], 2);
  CommandAck ack;
  ack.command = 400;
  ack.result = 0;
  const EncodedFrame a = encode_frame(ack, {});
  EXPECT_EQ(a.bytes[1], 2);  // command only; result and the extensions are zero
  FrameParser parser;
  const auto frames = parse_all(parser, bytes_of(a));
  ASSERT_EQ(frames.size(), 1u);
  const auto back = decode_as<CommandAck>(frames[0]);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, ack);
}

template <class M>
void round_trip_many(std::mt19937_64& rng) {
  for (int i = 0; i < 50; ++i) {
    const M m = random_message<M>(rng);
    const FrameHeader header{static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()),
                             static_cast<std::uint8_t>(rng())};
    const EncodedFrame f = encode_frame(m, header);
    ASSERT_LE(f.size, kHeaderBytesV2 + layout_of<M>().total_bytes + kChecksumBytes);
    FrameParser parser;
    const auto frames = parse_all(parser, bytes_of(f));
    ASSERT_EQ(frames.size(), 1u) << M::kName;
    EXPECT_EQ(frames[0].header.sequence, header.sequence);
    EXPECT_EQ(frames[0].header.system_id, header.system_id);
    EXPECT_EQ(frames[0].header.component_id, header.component_id);
    const auto back = decode(frames[0]);
    ASSERT_TRUE(back.has_value());
    ASSERT_TRUE(std::holds_alternative<M>(*back)) << M::kName;
    EXPECT_EQ(std::get<M>(*back), m) << M::kName;
  }
}

template <std::size_t... I>
void round_trip_all(std::mt19937_64& rng, std::index_sequence<I...>) {
  (round_trip_many<std::variant_alternative_t<I, Message>>(rng), ...);
}

TEST(Frame, EveryMessageRoundTripsOverManySeeds) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    round_trip_all(rng, std::make_index_sequence<std::variant_size_v<Message>>{});
  }
}

TEST(Frame, ShortPayloadReadsMissingFieldsAsZero) {
  // A MAVLink 1 sender, or an older MAVLink 2 one, sends no extensions.
  GpsRawInt gps;
  gps.lat = 473977418;
  gps.satellites_visible = 9;
  gps.yaw = 12345;
  std::array<std::uint8_t, kMaxPayloadBytes> payload{};
  write_payload(gps, payload.data());
  const GpsRawInt base_only = read_payload<GpsRawInt>(payload.data(), layout_of<GpsRawInt>().base_bytes);
  EXPECT_EQ(base_only.lat, gps.lat);
  EXPECT_EQ(base_only.satellites_visible, 9);
  EXPECT_EQ(base_only.yaw, 0);
}

std::vector<std::uint8_t> v1_frame(std::uint8_t id, const std::vector<std::uint8_t>& payload, std::uint8_t crc_extra) {
  std::vector<std::uint8_t> b{kMagicV1, static_cast<std::uint8_t>(payload.size()), 5, 1, 1, id};
  b.insert(b.end(), payload.begin(), payload.end());
  std::uint16_t crc = crc_accumulate(b.data() + 1, b.size() - 1, kCrcInit);
  crc = crc_accumulate(crc_extra, crc);
  b.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  b.push_back(static_cast<std::uint8_t>(crc >> 8));
  return b;
}

TEST(Parser, ReadsMavlink1Frames) {
  Attitude att;
  att.time_boot_ms = 1234;
  att.roll = 0.25f;
  std::array<std::uint8_t, kMaxPayloadBytes> payload{};
  write_payload(att, payload.data());
  const auto b = v1_frame(Attitude::kId, {payload.begin(), payload.begin() + 28}, layout_of<Attitude>().crc_extra);
  FrameParser parser;
  const auto frames = parse_all(parser, b);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].version, 1);
  EXPECT_EQ(frames[0].header.sequence, 5);
  EXPECT_EQ(decode_as<Attitude>(frames[0]), att);
}

TEST(Parser, SignedFramesAreCarriedPastTheirSignature) {
  Heartbeat hb;
  auto b = bytes_of(encode_frame(hb, {1, 1, 1}));
  // Set the signed flag and recompute the checksum, then append a 13-byte signature.
  b[2] = kIncompatSigned;
  const std::size_t checked = b.size() - 2;
  std::uint16_t crc = crc_accumulate(b.data() + 1, checked - 1, kCrcInit);
  crc = crc_accumulate(layout_of<Heartbeat>().crc_extra, crc);
  b[checked] = static_cast<std::uint8_t>(crc & 0xFF);
  b[checked + 1] = static_cast<std::uint8_t>(crc >> 8);
  for (int i = 0; i < 13; ++i) b.push_back(static_cast<std::uint8_t>(0xA0 + i));
  const auto next = bytes_of(encode_frame(MissionItemReached{.seq = 3}, {2, 1, 1}));
  b.insert(b.end(), next.begin(), next.end());
  FrameParser parser;
  const auto frames = parse_all(parser, b);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_TRUE(frames[0].is_signed());
  EXPECT_EQ(decode_as<MissionItemReached>(frames[1])->seq, 3);
  EXPECT_EQ(parser.counts().bytes_skipped, 0u);
}

TEST(Parser, UnknownIncompatFlagsDropTheFrame) {
  auto b = bytes_of(encode_frame(Heartbeat{}, {}));
  b[2] = 0x02;
  const std::size_t checked = b.size() - 2;
  std::uint16_t crc = crc_accumulate(b.data() + 1, checked - 1, kCrcInit);
  crc = crc_accumulate(layout_of<Heartbeat>().crc_extra, crc);
  b[checked] = static_cast<std::uint8_t>(crc & 0xFF);
  b[checked + 1] = static_cast<std::uint8_t>(crc >> 8);
  FrameParser parser;
  EXPECT_TRUE(parse_all(parser, b).empty());
  EXPECT_EQ(parser.counts().unsupported_flags, 1u);
}

TEST(Parser, DamagedTruncatedAndForeignFramesCostOnlyThemselves) {
  const auto good1 = bytes_of(encode_frame(MissionItemReached{.seq = 1}, {1, 1, 1}));
  auto damaged = bytes_of(encode_frame(MissionItemReached{.seq = 2}, {2, 1, 1}));
  damaged[10] ^= 0x40;
  auto foreign = bytes_of(encode_frame(Heartbeat{}, {4, 1, 1}));
  foreign[7] = 0x39;  // message id 0x000039 = 57: not known here
  const auto good2 = bytes_of(encode_frame(MissionItemReached{.seq = 5}, {5, 1, 1}));
  const auto full = bytes_of(encode_frame(GlobalPositionInt{.time_boot_ms = 99, .lat = 1, .lon = 2}, {3, 1, 1}));
  const std::vector<std::uint8_t> truncated(full.begin(), full.begin() + 15);
  const auto good3 = bytes_of(encode_frame(MissionItemReached{.seq = 6}, {6, 1, 1}));

  // Junk with a false start (its id bytes, from the frame after, name no known message).
  std::vector<std::uint8_t> stream{0x00, 0xFD, 0x13};
  const std::vector<std::uint8_t>* parts[] = {&good1, &damaged, &foreign, &good2, &truncated, &good3};
  for (const auto* part : parts) stream.insert(stream.end(), part->begin(), part->end());
  // Fed whole and byte by byte, the good frames come out, and each broken one counts once.
  for (const bool byte_by_byte : {false, true}) {
    FrameParser parser;
    std::vector<Frame> frames;
    if (byte_by_byte) {
      for (std::uint8_t byte : stream) parser.feed(std::span(&byte, 1), [&](const Frame& f) { frames.push_back(f); });
    } else {
      frames = parse_all(parser, stream);
    }
    ASSERT_EQ(frames.size(), 3u);
    EXPECT_EQ(decode_as<MissionItemReached>(frames[0])->seq, 1);
    EXPECT_EQ(decode_as<MissionItemReached>(frames[1])->seq, 5);
    EXPECT_EQ(decode_as<MissionItemReached>(frames[2])->seq, 6);
    EXPECT_EQ(parser.counts().frames, 3u);
    EXPECT_EQ(parser.counts().unknown_message, 2u);  // the false start and the foreign frame
    EXPECT_EQ(parser.counts().bad_checksum, 2u);     // the damaged one and the truncated one
    EXPECT_EQ(parser.pending_bytes(), 0u);
    EXPECT_EQ(parser.counts().bytes_skipped, 3u + damaged.size() + foreign.size() + truncated.size());
  }
}

TEST(Parser, EndOfDatagramReadsPastAFrameCutShort) {
  const auto full = bytes_of(encode_frame(Attitude{.time_boot_ms = 5, .roll = 1.0f, .yawspeed = 2.0f}, {}));
  const auto next = bytes_of(encode_frame(MissionItemReached{.seq = 9}, {}));
  std::vector<std::uint8_t> datagram(full.begin(), full.begin() + 12);
  datagram.insert(datagram.end(), next.begin(), next.end());
  FrameParser parser;
  std::vector<Frame> frames;
  parser.feed(datagram, [&](const Frame& f) { frames.push_back(f); });
  EXPECT_TRUE(frames.empty());  // as a stream, the cut frame could still be completed
  parser.end_of_datagram([&](const Frame& f) { frames.push_back(f); });
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(decode_as<MissionItemReached>(frames[0])->seq, 9);
  EXPECT_EQ(parser.pending_bytes(), 0u);
  EXPECT_EQ(parser.counts().bad_checksum, 1u);
  parser.feed_datagram(full, [&](const Frame& f) { frames.push_back(f); });
  EXPECT_EQ(frames.size(), 2u);
}

TEST(Parser, EveryFrameSurvivesRandomJunkAroundIt) {
  // Property over seeds: frames of every kind put between random junk all come out, in order.
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<std::uint8_t> stream;
    std::vector<std::uint32_t> ids;
    for (int i = 0; i < 200; ++i) {
      const std::size_t junk = rng() % 40;
      for (std::size_t j = 0; j < junk; ++j) {
        // Junk rich in magic bytes, the parser's worst case.
        const std::uint64_t r = rng();
        stream.push_back(r % 5 == 0 ? kMagicV2 : r % 7 == 0 ? kMagicV1 : static_cast<std::uint8_t>(r >> 8));
      }
      // A frame of some message of the registry, with random content.
      const auto known = known_messages();
      const MessageInfo& info = known[rng() % known.size()];
      std::array<std::uint8_t, kMaxPayloadBytes> payload{};
      for (std::size_t k = 0; k < info.total_bytes; ++k) payload[k] = static_cast<std::uint8_t>(rng());
      const auto f = encode_payload(info.id, info.crc_extra, payload.data(), info.total_bytes,
                                    {static_cast<std::uint8_t>(i), 1, 1});
      stream.insert(stream.end(), f.bytes.begin(), f.bytes.begin() + static_cast<std::ptrdiff_t>(f.size));
      ids.push_back(info.id);
    }
    FrameParser parser;
    std::vector<std::uint32_t> seen_ids;
    std::vector<int> seen_seq;
    std::size_t offset = 0;
    while (offset < stream.size()) {  // chunks of random size, as reads from a socket come
      const std::size_t n = std::min<std::size_t>(1 + rng() % 300, stream.size() - offset);
      parser.feed(std::span(stream.data() + offset, n), [&](const Frame& f) {
        seen_ids.push_back(f.message_id);
        seen_seq.push_back(f.header.sequence);
      });
      offset += n;
    }
    parser.end_of_datagram([&](const Frame& f) {
      seen_ids.push_back(f.message_id);
      seen_seq.push_back(f.header.sequence);
    });
    // Each planted frame appears, in order (a false frame made of junk would need a CRC match).
    std::size_t found = 0;
    for (std::size_t k = 0; k < seen_ids.size() && found < ids.size(); ++k)
      if (seen_ids[k] == ids[found] && seen_seq[k] == static_cast<int>(found % 256)) ++found;
    EXPECT_EQ(found, ids.size()) << "seed " << seed << " first lost id " << (found < ids.size() ? ids[found] : 0);
  }
}

TEST(Parser, HoldsLessThanOneFrameBetweenFeedsAndNothingAfterADatagram) {
  // Whatever comes in, what waits is the start of at most one frame; a datagram's end leaves
  // nothing waiting.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    FrameParser parser;
    for (int i = 0; i < 2000; ++i) {
      std::vector<std::uint8_t> chunk(1 + rng() % 64);
      for (auto& b : chunk) {
        const std::uint64_t r = rng();
        b = r % 3 == 0 ? kMagicV2 : r % 5 == 0 ? kMagicV1 : static_cast<std::uint8_t>(r >> 8);
      }
      parser.feed(chunk, [](const Frame&) {});
      ASSERT_LT(parser.pending_bytes(), kMaxFrameBytes) << "seed " << seed;
    }
    parser.end_of_datagram([](const Frame&) {});
    EXPECT_EQ(parser.pending_bytes(), 0u);
  }
}

}  // namespace
}  // namespace mavoid::link
