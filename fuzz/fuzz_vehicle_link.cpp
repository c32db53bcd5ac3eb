// libFuzzer target: the simulated aircraft's MAVLink side (link::VehicleLink) takes any
// sequence of well-formed frames of the messages it knows, with any contents, without
// crashing (the sanitizers catch undefined conversions), growing its queue past its bound, or
// breaking the flight. The input is a list of [message index, payload length, payload bytes];
// the harness frames each as the ground station (system 255) with a valid checksum, so that the
// fuzzer explores the contents, not the checksum. Seeds in corpus/vehicle_link/.
#include <cmath>
#include <cstdint>

#include "mavoid/link/vehicle_link.hpp"

namespace {

mavoid::world::World field() {
  mavoid::world::WorldBounds b;
  b.horizontal.extend(mavoid::geometry::Vec2{-500, -500});
  b.horizontal.extend(mavoid::geometry::Vec2{1500, 1500});
  return mavoid::world::World(b, mavoid::world::Terrain::flat(), {});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mavoid;
  static const world::World world = field();
  static const world::LocalFrame frame(world::GeoOrigin{47.4, 8.5, 400.0});
  sim::Mission mission;
  mission.waypoints = {geometry::ned_from(0, 0, 40), geometry::ned_from(1200, 0, 40)};
  mission.flight.turn_radius_m = 40.0;
  sim::SimParams params;
  params.model = aircraft::ModelKind::kGuidance;
  params.laser_enabled = true;
  params.end_with_mission = false;
  params.max_time_s = 60.0;
  params.keep_records = false;
  sim::Simulation simulation(world, mission, params, &world);
  if (!simulation.init().empty()) __builtin_trap();
  link::VehicleLinkParams lp;
  lp.max_queued_frames = 64;
  link::VehicleLink vehicle(simulation, frame, lp);
  const auto known = link::known_messages();
  link::FrameParser parser;
  double now_s = 0.0;
  std::uint8_t sequence = 0;
  for (std::size_t at = 0; at + 2 <= size;) {
    const link::MessageInfo& info = known[data[at] % known.size()];
    const std::size_t length = std::min<std::size_t>(data[at + 1], size - at - 2);
    const link::EncodedFrame f = link::encode_payload(info.id, info.crc_extra, data + at + 2, length,
                                                      link::FrameHeader{sequence++, 255, 190});
    parser.feed_datagram(f.view(), [&](const link::Frame& fr) { vehicle.receive(fr, now_s); });
    at += 2 + length;
    for (int i = 0; i < 5; ++i) {
      simulation.step();
      now_s += 0.01;
      vehicle.tick(now_s);
    }
    if (vehicle.outgoing().size() > lp.max_queued_frames) __builtin_trap();
    vehicle.outgoing().clear();
  }
  if (!std::isfinite(simulation.autopilot().estimate().position_ned_m.norm())) __builtin_trap();
  return 0;
}
