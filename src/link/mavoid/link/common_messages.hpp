#pragma once
// The standard MAVLink messages mavoid sends and reads (common.xml, MAVLink 2 with
// extensions). Field names, types, units and order are the XML's; each list is in wire order
// (see wire.hpp). The tests check every message's length and CRC_EXTRA, and its bytes in both
// directions, against node-mavlink, an independent implementation generated from the same XML.
#include <array>
#include <cstdint>
#include <string_view>

namespace mavoid::link {

struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr std::string_view kName = "HEARTBEAT";
  std::uint32_t custom_mode = 0;
  std::uint8_t type = 0;
  std::uint8_t autopilot = 0;
  std::uint8_t base_mode = 0;
  std::uint8_t system_status = 0;
  std::uint8_t mavlink_version = 3;
  bool operator==(const Heartbeat&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("custom_mode", m.custom_mode);
    v("type", m.type);
    v("autopilot", m.autopilot);
    v("base_mode", m.base_mode);
    v("system_status", m.system_status);
    v("mavlink_version", m.mavlink_version);
  }
};

struct SysStatus {
  static constexpr std::uint32_t kId = 1;
  static constexpr std::string_view kName = "SYS_STATUS";
  std::uint32_t onboard_control_sensors_present = 0;
  std::uint32_t onboard_control_sensors_enabled = 0;
  std::uint32_t onboard_control_sensors_health = 0;
  std::uint16_t load = 0;  // d%
  std::uint16_t voltage_battery = 0;  // mV
  std::int16_t current_battery = 0;  // cA
  std::uint16_t drop_rate_comm = 0;  // c%
  std::uint16_t errors_comm = 0;
  std::uint16_t errors_count1 = 0;
  std::uint16_t errors_count2 = 0;
  std::uint16_t errors_count3 = 0;
  std::uint16_t errors_count4 = 0;
  std::int8_t battery_remaining = 0;  // %
  std::uint32_t onboard_control_sensors_present_extended = 0;
  std::uint32_t onboard_control_sensors_enabled_extended = 0;
  std::uint32_t onboard_control_sensors_health_extended = 0;
  bool operator==(const SysStatus&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("onboard_control_sensors_present", m.onboard_control_sensors_present);
    v("onboard_control_sensors_enabled", m.onboard_control_sensors_enabled);
    v("onboard_control_sensors_health", m.onboard_control_sensors_health);
    v("load", m.load);
    v("voltage_battery", m.voltage_battery);
    v("current_battery", m.current_battery);
    v("drop_rate_comm", m.drop_rate_comm);
    v("errors_comm", m.errors_comm);
    v("errors_count1", m.errors_count1);
    v("errors_count2", m.errors_count2);
    v("errors_count3", m.errors_count3);
    v("errors_count4", m.errors_count4);
    v("battery_remaining", m.battery_remaining);
    v.extensions();
    v("onboard_control_sensors_present_extended", m.onboard_control_sensors_present_extended);
    v("onboard_control_sensors_enabled_extended", m.onboard_control_sensors_enabled_extended);
    v("onboard_control_sensors_health_extended", m.onboard_control_sensors_health_extended);
  }
};

struct SystemTime {
  static constexpr std::uint32_t kId = 2;
  static constexpr std::string_view kName = "SYSTEM_TIME";
  std::uint64_t time_unix_usec = 0;  // us
  std::uint32_t time_boot_ms = 0;  // ms
  bool operator==(const SystemTime&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("time_unix_usec", m.time_unix_usec);
    v("time_boot_ms", m.time_boot_ms);
  }
};

struct SetMode {
  static constexpr std::uint32_t kId = 11;
  static constexpr std::string_view kName = "SET_MODE";
  std::uint32_t custom_mode = 0;
  std::uint8_t target_system = 0;
  std::uint8_t base_mode = 0;
  bool operator==(const SetMode&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("custom_mode", m.custom_mode);
    v("target_system", m.target_system);
    v("base_mode", m.base_mode);
  }
};

struct ParamRequestRead {
  static constexpr std::uint32_t kId = 20;
  static constexpr std::string_view kName = "PARAM_REQUEST_READ";
  std::int16_t param_index = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::array<char, 16> param_id{};
  bool operator==(const ParamRequestRead&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("param_index", m.param_index);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v("param_id", m.param_id);
  }
};

struct ParamRequestList {
  static constexpr std::uint32_t kId = 21;
  static constexpr std::string_view kName = "PARAM_REQUEST_LIST";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  bool operator==(const ParamRequestList&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("target_system", m.target_system);
    v("target_component", m.target_component);
  }
};

struct ParamValue {
  static constexpr std::uint32_t kId = 22;
  static constexpr std::string_view kName = "PARAM_VALUE";
  float param_value = 0;
  std::uint16_t param_count = 0;
  std::uint16_t param_index = 0;
  std::array<char, 16> param_id{};
  std::uint8_t param_type = 0;
  bool operator==(const ParamValue&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("param_value", m.param_value);
    v("param_count", m.param_count);
    v("param_index", m.param_index);
    v("param_id", m.param_id);
    v("param_type", m.param_type);
  }
};

struct ParamSet {
  static constexpr std::uint32_t kId = 23;
  static constexpr std::string_view kName = "PARAM_SET";
  float param_value = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::array<char, 16> param_id{};
  std::uint8_t param_type = 0;
  bool operator==(const ParamSet&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("param_value", m.param_value);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v("param_id", m.param_id);
    v("param_type", m.param_type);
  }
};

struct GpsRawInt {
  static constexpr std::uint32_t kId = 24;
  static constexpr std::string_view kName = "GPS_RAW_INT";
  std::uint64_t time_usec = 0;  // us
  std::int32_t lat = 0;  // degE7
  std::int32_t lon = 0;  // degE7
  std::int32_t alt = 0;  // mm
  std::uint16_t eph = 0;
  std::uint16_t epv = 0;
  std::uint16_t vel = 0;  // cm/s
  std::uint16_t cog = 0;  // cdeg
  std::uint8_t fix_type = 0;
  std::uint8_t satellites_visible = 0;
  std::int32_t alt_ellipsoid = 0;  // mm
  std::uint32_t h_acc = 0;  // mm
  std::uint32_t v_acc = 0;  // mm
  std::uint32_t vel_acc = 0;  // mm/s
  std::uint32_t hdg_acc = 0;  // degE5
  std::uint16_t yaw = 0;  // cdeg
  bool operator==(const GpsRawInt&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("time_usec", m.time_usec);
    v("lat", m.lat);
    v("lon", m.lon);
    v("alt", m.alt);
    v("eph", m.eph);
    v("epv", m.epv);
    v("vel", m.vel);
    v("cog", m.cog);
    v("fix_type", m.fix_type);
    v("satellites_visible", m.satellites_visible);
    v.extensions();
    v("alt_ellipsoid", m.alt_ellipsoid);
    v("h_acc", m.h_acc);
    v("v_acc", m.v_acc);
    v("vel_acc", m.vel_acc);
    v("hdg_acc", m.hdg_acc);
    v("yaw", m.yaw);
  }
};

struct Attitude {
  static constexpr std::uint32_t kId = 30;
  static constexpr std::string_view kName = "ATTITUDE";
  std::uint32_t time_boot_ms = 0;  // ms
  float roll = 0;  // rad
  float pitch = 0;  // rad
  float yaw = 0;  // rad
  float rollspeed = 0;  // rad/s
  float pitchspeed = 0;  // rad/s
  float yawspeed = 0;  // rad/s
  bool operator==(const Attitude&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("time_boot_ms", m.time_boot_ms);
    v("roll", m.roll);
    v("pitch", m.pitch);
    v("yaw", m.yaw);
    v("rollspeed", m.rollspeed);
    v("pitchspeed", m.pitchspeed);
    v("yawspeed", m.yawspeed);
  }
};

struct GlobalPositionInt {
  static constexpr std::uint32_t kId = 33;
  static constexpr std::string_view kName = "GLOBAL_POSITION_INT";
  std::uint32_t time_boot_ms = 0;  // ms
  std::int32_t lat = 0;  // degE7
  std::int32_t lon = 0;  // degE7
  std::int32_t alt = 0;  // mm
  std::int32_t relative_alt = 0;  // mm
  std::int16_t vx = 0;  // cm/s
  std::int16_t vy = 0;  // cm/s
  std::int16_t vz = 0;  // cm/s
  std::uint16_t hdg = 0;  // cdeg
  bool operator==(const GlobalPositionInt&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("time_boot_ms", m.time_boot_ms);
    v("lat", m.lat);
    v("lon", m.lon);
    v("alt", m.alt);
    v("relative_alt", m.relative_alt);
    v("vx", m.vx);
    v("vy", m.vy);
    v("vz", m.vz);
    v("hdg", m.hdg);
  }
};

struct MissionItem {
  static constexpr std::uint32_t kId = 39;
  static constexpr std::string_view kName = "MISSION_ITEM";
  float param1 = 0;
  float param2 = 0;
  float param3 = 0;
  float param4 = 0;
  float x = 0;
  float y = 0;
  float z = 0;
  std::uint16_t seq = 0;
  std::uint16_t command = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t frame = 0;
  std::uint8_t current = 0;
  std::uint8_t autocontinue = 0;
  std::uint8_t mission_type = 0;
  bool operator==(const MissionItem&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("param1", m.param1);
    v("param2", m.param2);
    v("param3", m.param3);
    v("param4", m.param4);
    v("x", m.x);
    v("y", m.y);
    v("z", m.z);
    v("seq", m.seq);
    v("command", m.command);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v("frame", m.frame);
    v("current", m.current);
    v("autocontinue", m.autocontinue);
    v.extensions();
    v("mission_type", m.mission_type);
  }
};

struct MissionRequest {
  static constexpr std::uint32_t kId = 40;
  static constexpr std::string_view kName = "MISSION_REQUEST";
  std::uint16_t seq = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t mission_type = 0;
  bool operator==(const MissionRequest&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("seq", m.seq);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v.extensions();
    v("mission_type", m.mission_type);
  }
};

struct MissionSetCurrent {
  static constexpr std::uint32_t kId = 41;
  static constexpr std::string_view kName = "MISSION_SET_CURRENT";
  std::uint16_t seq = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  bool operator==(const MissionSetCurrent&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("seq", m.seq);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
  }
};

struct MissionCurrent {
  static constexpr std::uint32_t kId = 42;
  static constexpr std::string_view kName = "MISSION_CURRENT";
  std::uint16_t seq = 0;
  std::uint16_t total = 0;
  std::uint8_t mission_state = 0;
  std::uint8_t mission_mode = 0;
  std::uint32_t mission_id = 0;
  std::uint32_t fence_id = 0;
  std::uint32_t rally_points_id = 0;
  bool operator==(const MissionCurrent&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("seq", m.seq);
    v.extensions();
    v("total", m.total);
    v("mission_state", m.mission_state);
    v("mission_mode", m.mission_mode);
    v("mission_id", m.mission_id);
    v("fence_id", m.fence_id);
    v("rally_points_id", m.rally_points_id);
  }
};

struct MissionRequestList {
  static constexpr std::uint32_t kId = 43;
  static constexpr std::string_view kName = "MISSION_REQUEST_LIST";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t mission_type = 0;
  bool operator==(const MissionRequestList&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v.extensions();
    v("mission_type", m.mission_type);
  }
};

struct MissionCount {
  static constexpr std::uint32_t kId = 44;
  static constexpr std::string_view kName = "MISSION_COUNT";
  std::uint16_t count = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t mission_type = 0;
  std::uint32_t opaque_id = 0;
  bool operator==(const MissionCount&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("count", m.count);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v.extensions();
    v("mission_type", m.mission_type);
    v("opaque_id", m.opaque_id);
  }
};

struct MissionClearAll {
  static constexpr std::uint32_t kId = 45;
  static constexpr std::string_view kName = "MISSION_CLEAR_ALL";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t mission_type = 0;
  bool operator==(const MissionClearAll&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v.extensions();
    v("mission_type", m.mission_type);
  }
};

struct MissionItemReached {
  static constexpr std::uint32_t kId = 46;
  static constexpr std::string_view kName = "MISSION_ITEM_REACHED";
  std::uint16_t seq = 0;
  bool operator==(const MissionItemReached&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("seq", m.seq);
  }
};

struct MissionAck {
  static constexpr std::uint32_t kId = 47;
  static constexpr std::string_view kName = "MISSION_ACK";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t type = 0;
  std::uint8_t mission_type = 0;
  std::uint32_t opaque_id = 0;
  bool operator==(const MissionAck&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v("type", m.type);
    v.extensions();
    v("mission_type", m.mission_type);
    v("opaque_id", m.opaque_id);
  }
};

struct MissionRequestInt {
  static constexpr std::uint32_t kId = 51;
  static constexpr std::string_view kName = "MISSION_REQUEST_INT";
  std::uint16_t seq = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t mission_type = 0;
  bool operator==(const MissionRequestInt&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("seq", m.seq);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v.extensions();
    v("mission_type", m.mission_type);
  }
};

struct MissionItemInt {
  static constexpr std::uint32_t kId = 73;
  static constexpr std::string_view kName = "MISSION_ITEM_INT";
  float param1 = 0;
  float param2 = 0;
  float param3 = 0;
  float param4 = 0;
  std::int32_t x = 0;
  std::int32_t y = 0;
  float z = 0;
  std::uint16_t seq = 0;
  std::uint16_t command = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t frame = 0;
  std::uint8_t current = 0;
  std::uint8_t autocontinue = 0;
  std::uint8_t mission_type = 0;
  bool operator==(const MissionItemInt&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("param1", m.param1);
    v("param2", m.param2);
    v("param3", m.param3);
    v("param4", m.param4);
    v("x", m.x);
    v("y", m.y);
    v("z", m.z);
    v("seq", m.seq);
    v("command", m.command);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v("frame", m.frame);
    v("current", m.current);
    v("autocontinue", m.autocontinue);
    v.extensions();
    v("mission_type", m.mission_type);
  }
};

struct VfrHud {
  static constexpr std::uint32_t kId = 74;
  static constexpr std::string_view kName = "VFR_HUD";
  float airspeed = 0;  // m/s
  float groundspeed = 0;  // m/s
  float alt = 0;  // m
  float climb = 0;  // m/s
  std::int16_t heading = 0;  // deg
  std::uint16_t throttle = 0;  // %
  bool operator==(const VfrHud&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("airspeed", m.airspeed);
    v("groundspeed", m.groundspeed);
    v("alt", m.alt);
    v("climb", m.climb);
    v("heading", m.heading);
    v("throttle", m.throttle);
  }
};

struct CommandInt {
  static constexpr std::uint32_t kId = 75;
  static constexpr std::string_view kName = "COMMAND_INT";
  float param1 = 0;
  float param2 = 0;
  float param3 = 0;
  float param4 = 0;
  std::int32_t x = 0;
  std::int32_t y = 0;
  float z = 0;
  std::uint16_t command = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t frame = 0;
  std::uint8_t current = 0;
  std::uint8_t autocontinue = 0;
  bool operator==(const CommandInt&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("param1", m.param1);
    v("param2", m.param2);
    v("param3", m.param3);
    v("param4", m.param4);
    v("x", m.x);
    v("y", m.y);
    v("z", m.z);
    v("command", m.command);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v("frame", m.frame);
    v("current", m.current);
    v("autocontinue", m.autocontinue);
  }
};

struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr std::string_view kName = "COMMAND_LONG";
  float param1 = 0;
  float param2 = 0;
  float param3 = 0;
  float param4 = 0;
  float param5 = 0;
  float param6 = 0;
  float param7 = 0;
  std::uint16_t command = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t confirmation = 0;
  bool operator==(const CommandLong&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("param1", m.param1);
    v("param2", m.param2);
    v("param3", m.param3);
    v("param4", m.param4);
    v("param5", m.param5);
    v("param6", m.param6);
    v("param7", m.param7);
    v("command", m.command);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
    v("confirmation", m.confirmation);
  }
};

struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr std::string_view kName = "COMMAND_ACK";
  std::uint16_t command = 0;
  std::uint8_t result = 0;
  std::uint8_t progress = 0;  // %
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  bool operator==(const CommandAck&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("command", m.command);
    v("result", m.result);
    v.extensions();
    v("progress", m.progress);
    v("result_param2", m.result_param2);
    v("target_system", m.target_system);
    v("target_component", m.target_component);
  }
};

struct Timesync {
  static constexpr std::uint32_t kId = 111;
  static constexpr std::string_view kName = "TIMESYNC";
  std::int64_t tc1 = 0;  // ns
  std::int64_t ts1 = 0;  // ns
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  bool operator==(const Timesync&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("tc1", m.tc1);
    v("ts1", m.ts1);
    v.extensions();
    v("target_system", m.target_system);
    v("target_component", m.target_component);
  }
};

struct DistanceSensor {
  static constexpr std::uint32_t kId = 132;
  static constexpr std::string_view kName = "DISTANCE_SENSOR";
  std::uint32_t time_boot_ms = 0;  // ms
  std::uint16_t min_distance = 0;  // cm
  std::uint16_t max_distance = 0;  // cm
  std::uint16_t current_distance = 0;  // cm
  std::uint8_t type = 0;
  std::uint8_t id = 0;
  std::uint8_t orientation = 0;
  std::uint8_t covariance = 0;  // cm^2
  float horizontal_fov = 0;  // rad
  float vertical_fov = 0;  // rad
  std::array<float, 4> quaternion{};
  std::uint8_t signal_quality = 0;  // %
  bool operator==(const DistanceSensor&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("time_boot_ms", m.time_boot_ms);
    v("min_distance", m.min_distance);
    v("max_distance", m.max_distance);
    v("current_distance", m.current_distance);
    v("type", m.type);
    v("id", m.id);
    v("orientation", m.orientation);
    v("covariance", m.covariance);
    v.extensions();
    v("horizontal_fov", m.horizontal_fov);
    v("vertical_fov", m.vertical_fov);
    v("quaternion", m.quaternion);
    v("signal_quality", m.signal_quality);
  }
};

struct AutopilotVersion {
  static constexpr std::uint32_t kId = 148;
  static constexpr std::string_view kName = "AUTOPILOT_VERSION";
  std::uint64_t capabilities = 0;  // MAV_PROTOCOL_CAPABILITY bits
  std::uint64_t uid = 0;
  std::uint32_t flight_sw_version = 0;
  std::uint32_t middleware_sw_version = 0;
  std::uint32_t os_sw_version = 0;
  std::uint32_t board_version = 0;
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::array<std::uint8_t, 8> flight_custom_version{};
  std::array<std::uint8_t, 8> middleware_custom_version{};
  std::array<std::uint8_t, 8> os_custom_version{};
  std::array<std::uint8_t, 18> uid2{};
  bool operator==(const AutopilotVersion&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("capabilities", m.capabilities);
    v("uid", m.uid);
    v("flight_sw_version", m.flight_sw_version);
    v("middleware_sw_version", m.middleware_sw_version);
    v("os_sw_version", m.os_sw_version);
    v("board_version", m.board_version);
    v("vendor_id", m.vendor_id);
    v("product_id", m.product_id);
    v("flight_custom_version", m.flight_custom_version);
    v("middleware_custom_version", m.middleware_custom_version);
    v("os_custom_version", m.os_custom_version);
    v.extensions();
    v("uid2", m.uid2);
  }
};

struct HomePosition {
  static constexpr std::uint32_t kId = 242;
  static constexpr std::string_view kName = "HOME_POSITION";
  std::int32_t latitude = 0;  // degE7
  std::int32_t longitude = 0;  // degE7
  std::int32_t altitude = 0;  // mm
  float x = 0;  // m
  float y = 0;  // m
  float z = 0;  // m
  std::array<float, 4> q{};
  float approach_x = 0;  // m
  float approach_y = 0;  // m
  float approach_z = 0;  // m
  std::uint64_t time_usec = 0;  // us
  bool operator==(const HomePosition&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("latitude", m.latitude);
    v("longitude", m.longitude);
    v("altitude", m.altitude);
    v("x", m.x);
    v("y", m.y);
    v("z", m.z);
    v("q", m.q);
    v("approach_x", m.approach_x);
    v("approach_y", m.approach_y);
    v("approach_z", m.approach_z);
    v.extensions();
    v("time_usec", m.time_usec);
  }
};

struct Statustext {
  static constexpr std::uint32_t kId = 253;
  static constexpr std::string_view kName = "STATUSTEXT";
  std::uint8_t severity = 0;
  std::array<char, 50> text{};
  std::uint16_t id = 0;
  std::uint8_t chunk_seq = 0;
  bool operator==(const Statustext&) const = default;
  template <class Self, class Visitor>
  static void fields(Self& m, Visitor& v) {
    v("severity", m.severity);
    v("text", m.text);
    v.extensions();
    v("id", m.id);
    v("chunk_seq", m.chunk_seq);
  }
};

}  // namespace mavoid::link
