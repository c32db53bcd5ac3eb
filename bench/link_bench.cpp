// The MAVLink codec's throughput (docs/benchmarks.md, "The link and the cockpit"): a vehicle's
// telemetry mix (HEARTBEAT, GLOBAL_POSITION_INT, ATTITUDE, VFR_HUD, DISTANCE_SENSOR in turn,
// values changing frame by frame) encoded, split from a byte stream, and split and decoded.
// src/link/node/codec_bench.mjs builds the same mix with node-mavlink and runs this beside it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "mavoid/link/frame.hpp"
#include "mavoid/link/messages.hpp"

namespace {

using namespace mavoid;

constexpr std::size_t kFrames = 10000;

// Frame i of the mix; the same formulas as codec_bench.mjs.
link::EncodedFrame mix_frame(std::size_t i) {
  const link::FrameHeader header{static_cast<std::uint8_t>(i & 0xff), 1, 1};
  const auto k = static_cast<double>(i);
  const auto ms = static_cast<std::uint32_t>(i * 20);
  switch (i % 5) {
    case 0: {
      link::Heartbeat m;
      m.type = 1;
      m.autopilot = 8;
      m.base_mode = 0x99;
      m.custom_mode = static_cast<std::uint32_t>(i % 3);
      m.system_status = 4;
      return link::encode_frame(m, header);
    }
    case 1: {
      link::GlobalPositionInt m;
      m.time_boot_ms = ms;
      m.lat = 473977420 + static_cast<std::int32_t>(i * 13);
      m.lon = 85455940 - static_cast<std::int32_t>(i * 7);
      m.alt = 538000 + static_cast<std::int32_t>(i % 1000);
      m.relative_alt = 50000 + static_cast<std::int32_t>(i % 500);
      m.vx = static_cast<std::int16_t>(2000 - static_cast<int>(i % 400));
      m.vy = static_cast<std::int16_t>(static_cast<int>(i % 300) - 150);
      m.vz = static_cast<std::int16_t>(static_cast<int>(i % 50) - 25);
      m.hdg = static_cast<std::uint16_t>((i * 37) % 36000);
      return link::encode_frame(m, header);
    }
    case 2: {
      link::Attitude m;
      m.time_boot_ms = ms;
      m.roll = static_cast<float>(0.5 * std::sin(0.01 * k));
      m.pitch = static_cast<float>(0.1 * std::cos(0.01 * k));
      m.yaw = static_cast<float>(std::fmod(0.003 * k, 6.28));
      m.rollspeed = static_cast<float>(0.01 * std::cos(0.01 * k));
      m.pitchspeed = 0.002f;
      m.yawspeed = 0.05f;
      return link::encode_frame(m, header);
    }
    case 3: {
      link::VfrHud m;
      m.airspeed = static_cast<float>(20.0 + 0.001 * static_cast<double>(i % 1000));
      m.groundspeed = static_cast<float>(19.0 + 0.002 * static_cast<double>(i % 1000));
      m.alt = static_cast<float>(538.0 + 0.01 * static_cast<double>(i % 100));
      m.climb = 0.1f;
      m.heading = static_cast<std::int16_t>((i * 7) % 360);
      m.throttle = static_cast<std::uint16_t>(40 + i % 20);
      return link::encode_frame(m, header);
    }
    default: {
      link::DistanceSensor m;
      m.time_boot_ms = ms;
      m.min_distance = 10;
      m.max_distance = 65400;
      m.current_distance = static_cast<std::uint16_t>(500 + (i * 11) % 60000);
      m.type = 0;
      m.id = 0;
      m.orientation = 0;
      return link::encode_frame(m, header);
    }
  }
}

std::vector<std::uint8_t> mix_stream() {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < kFrames; ++i) {
    const link::EncodedFrame f = mix_frame(i);
    out.insert(out.end(), f.bytes.begin(), f.bytes.begin() + static_cast<std::ptrdiff_t>(f.size));
  }
  return out;
}

// The messages are built before timing (as codec_bench.mjs does): encoding is what is timed.
void encode_mix(benchmark::State& state) {
  std::vector<link::Message> messages;
  messages.reserve(kFrames);
  for (std::size_t i = 0; i < kFrames; ++i) {
    const link::EncodedFrame f = mix_frame(i);
    link::FrameParser parser;
    parser.feed(f.view(), [&](const link::Frame& frame) { messages.push_back(*link::decode(frame)); });
  }
  if (messages.size() != kFrames) state.SkipWithError("the mix did not decode");
  std::size_t bytes = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < messages.size(); ++i) {
      const link::FrameHeader header{static_cast<std::uint8_t>(i & 0xff), 1, 1};
      const link::EncodedFrame f = std::visit([&](const auto& m) { return link::encode_frame(m, header); }, messages[i]);
      bytes += f.size;
      benchmark::DoNotOptimize(f.bytes.data());
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kFrames));
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}
BENCHMARK(encode_mix)->Unit(benchmark::kMillisecond);

// Fed in 4 KiB pieces, as a serial port or a socket hands them over.
template <bool kDecode>
void split_mix(benchmark::State& state) {
  const std::vector<std::uint8_t> stream = mix_stream();
  std::size_t frames = 0;
  for (auto _ : state) {
    link::FrameParser parser;
    for (std::size_t at = 0; at < stream.size(); at += 4096) {
      const std::size_t n = std::min<std::size_t>(4096, stream.size() - at);
      parser.feed(std::span<const std::uint8_t>(stream.data() + at, n), [&](const link::Frame& f) {
        ++frames;
        if constexpr (kDecode) {
          const auto m = link::decode(f);
          benchmark::DoNotOptimize(m);
        } else {
          benchmark::DoNotOptimize(f.payload.data());
        }
      });
    }
  }
  if (frames != state.iterations() * kFrames) state.SkipWithError("frames lost");
  state.SetItemsProcessed(static_cast<std::int64_t>(frames));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
  state.counters["stream_bytes"] = static_cast<double>(stream.size());
}
BENCHMARK(split_mix<false>)->Name("split_mix")->Unit(benchmark::kMillisecond);
BENCHMARK(split_mix<true>)->Name("split_and_decode_mix")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
