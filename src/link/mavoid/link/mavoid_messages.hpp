#pragma once
// mavoid's own MAVLink dialect (src/link/dialect/mavoid.xml): the same messages, each field
// list in wire order (see wire.hpp). The node cross-check generates an independent decoder
// from the XML and checks lengths, CRC_EXTRA and bytes against these.
#include <cstdint>
#include <string_view>

namespace mavoid::link {

inline constexpr std::uint8_t kMavoidDialectVersion = 1;
inline constexpr std::uint16_t kMavCmdMavoidAddPopup = 52500;  // MAV_CMD_MAVOID_ADD_POPUP

enum class MavoidDecisionKind : std::uint8_t {
  kAvoid = 0, kSwitch = 1, kResume = 2, kUntrackable = 3, kBlocked = 4, kReplan = 5, kEscape = 6, kClimb = 7,
};
// MAVOID_SIDE_FLAGS
inline constexpr std::uint8_t kSideCrossed = 1, kSideTrackable = 2, kSideCaseOne = 4, kSideChosen = 8;
inline constexpr std::uint16_t kNoSideChosen = 65535;

struct MavoidVehicle {
  static constexpr std::uint32_t kId = 52500;
  static constexpr std::string_view kName = "MAVOID_VEHICLE";
  double origin_lat = 0;  // deg
  double origin_lon = 0;  // deg
  float origin_alt = 0;   // m AMSL
  float laser_range = 0;  // m
  std::uint8_t dialect_version = kMavoidDialectVersion;
  std::uint8_t simulated = 0;
  bool operator==(const MavoidVehicle&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("origin_lat", m.origin_lat);
    v("origin_lon", m.origin_lon);
    v("origin_alt", m.origin_alt);
    v("laser_range", m.laser_range);
    v("dialect_version", m.dialect_version);
    v("simulated", m.simulated);
  }
};

struct MavoidLaserPoint {
  static constexpr std::uint32_t kId = 52501;
  static constexpr std::string_view kName = "MAVOID_LASER_POINT";
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0;  // m, local NED
  std::uint16_t stored = 0;
  bool operator==(const MavoidLaserPoint&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("time_boot_ms", m.time_boot_ms);
    v("x", m.x);
    v("y", m.y);
    v("z", m.z);
    v("stored", m.stored);
  }
};

struct MavoidDecision {
  static constexpr std::uint32_t kId = 52502;
  static constexpr std::string_view kName = "MAVOID_DECISION";
  std::uint32_t time_boot_ms = 0;
  std::uint32_t decision = 0;
  float x = 0, y = 0;           // m, north and east
  float course = 0;             // rad
  float desired_course = 0;     // rad
  std::uint16_t points_considered = 0;
  std::uint16_t sides = 0;
  std::uint16_t chosen = kNoSideChosen;
  std::uint8_t kind = 0;        // MavoidDecisionKind
  std::uint8_t side_map_clear = 0;
  bool operator==(const MavoidDecision&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("time_boot_ms", m.time_boot_ms);
    v("decision", m.decision);
    v("x", m.x);
    v("y", m.y);
    v("course", m.course);
    v("desired_course", m.desired_course);
    v("points_considered", m.points_considered);
    v("sides", m.sides);
    v("chosen", m.chosen);
    v("kind", m.kind);
    v("side_map_clear", m.side_map_clear);
  }
};

struct MavoidSide {
  static constexpr std::uint32_t kId = 52503;
  static constexpr std::string_view kName = "MAVOID_SIDE";
  std::uint32_t decision = 0;
  float apex_x = 0, apex_y = 0;    // m
  float end_x = 0, end_y = 0;      // m
  float track_x = 0, track_y = 0;  // m
  float cost = 0;                  // m
  std::uint16_t index = 0;
  std::int8_t side = 0;
  std::uint8_t flags = 0;          // MAVOID_SIDE_FLAGS
  bool operator==(const MavoidSide&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("decision", m.decision);
    v("apex_x", m.apex_x);
    v("apex_y", m.apex_y);
    v("end_x", m.end_x);
    v("end_y", m.end_y);
    v("track_x", m.track_x);
    v("track_y", m.track_y);
    v("cost", m.cost);
    v("index", m.index);
    v("side", m.side);
    v("flags", m.flags);
  }
};

}  // namespace mavoid::link
