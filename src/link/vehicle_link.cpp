#include "mavoid/link/vehicle_link.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include <Eigen/Geometry>

#include "mavoid/geometry/vec.hpp"
#include "mavoid/link/mav_enums.hpp"

namespace mavoid::link {

using geometry::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;

std::int32_t deg_e7(double deg) { return static_cast<std::int32_t>(std::lround(deg * 1e7)); }

std::uint16_t centidegrees_0_36000(double rad) {
  double deg = rad * 180.0 / kPi;
  deg = std::fmod(deg, 360.0);
  if (deg < 0) deg += 360.0;
  return static_cast<std::uint16_t>(std::min(35999.0, std::round(deg * 100.0)));
}

std::int16_t clamp_i16(double v) {
  return static_cast<std::int16_t>(std::clamp(std::round(v), -32767.0, 32767.0));
}

std::uint16_t clamp_u16(double v) { return static_cast<std::uint16_t>(std::clamp(std::round(v), 0.0, 65534.0)); }

// The custom mode a HEARTBEAT carries and DO_SET_MODE / SET_MODE take: FlightMode's order.
std::optional<flight::FlightMode> mode_of(double custom_mode) {
  if (custom_mode == 0.0) return flight::FlightMode::kAuto;
  if (custom_mode == 1.0) return flight::FlightMode::kLoiter;
  if (custom_mode == 2.0) return flight::FlightMode::kReturn;
  return std::nullopt;
}

std::uint8_t decision_kind(flight::ReactiveDecision::Kind kind) {
  using K = flight::ReactiveDecision::Kind;
  switch (kind) {
    case K::kAvoid: return static_cast<std::uint8_t>(MavoidDecisionKind::kAvoid);
    case K::kSwitch: return static_cast<std::uint8_t>(MavoidDecisionKind::kSwitch);
    case K::kResume: return static_cast<std::uint8_t>(MavoidDecisionKind::kResume);
    case K::kUntrackable: return static_cast<std::uint8_t>(MavoidDecisionKind::kUntrackable);
    case K::kBlocked: return static_cast<std::uint8_t>(MavoidDecisionKind::kBlocked);
    case K::kReplan: return static_cast<std::uint8_t>(MavoidDecisionKind::kReplan);
    case K::kEscape: return static_cast<std::uint8_t>(MavoidDecisionKind::kEscape);
    case K::kClimb: return static_cast<std::uint8_t>(MavoidDecisionKind::kClimb);
  }
  return 0;
}

template <class M>
constexpr bool kHasTarget = requires(const M& m) { m.target_system; };
template <class M>
constexpr bool kHasTargetComponent = requires(const M& m) { m.target_component; };

constexpr double kMaxAltitudeOffsetM = 10000.0;  // from the origin's height, for items and home

// A command's parameter that must be a whole number in [0, max]: none for NaN, infinities,
// negatives and fractions (a float outside an integer's range is undefined to convert).
std::optional<std::uint32_t> whole_number(float v, std::uint32_t max) {
  if (!std::isfinite(v) || v < 0.0f || v > static_cast<float>(max) || std::floor(v) != v) return std::nullopt;
  return static_cast<std::uint32_t>(v);
}

// Each parameter: how it is read from the flight computer and, when settable, written.
struct ParamAccess {
  ParamInfo info;
  double (*get)(const flight::Autopilot&, const VehicleLinkParams&);
  double flight::AutopilotGains::*gain;  // settable gains; null for the others
};

#define MAVOID_GAIN(NAME, FIELD, WHAT) \
  ParamAccess{{NAME, true, WHAT}, [](const flight::Autopilot& a, const VehicleLinkParams&) { return a.gains().FIELD; }, \
              &flight::AutopilotGains::FIELD}

const std::vector<ParamAccess>& param_table() {
  static const std::vector<ParamAccess> table{
      ParamAccess{{"AIRSPEED_MPS", true, "commanded airspeed, m/s"},
                  [](const flight::Autopilot& a, const VehicleLinkParams&) { return a.params().airspeed_mps; }, nullptr},
      MAVOID_GAIN("KP_ROLL", kp_roll, "roll loop, aileron per rad"),
      MAVOID_GAIN("KD_ROLL", kd_roll, "roll loop, aileron per rad/s"),
      MAVOID_GAIN("KI_ROLL", ki_roll, "roll loop, integral"),
      MAVOID_GAIN("KP_COURSE", kp_course, "course loop, roll per rad"),
      MAVOID_GAIN("KI_COURSE", ki_course, "course loop, integral"),
      MAVOID_GAIN("KP_PITCH", kp_pitch, "pitch loop, elevator per rad"),
      MAVOID_GAIN("KD_PITCH", kd_pitch, "pitch loop, elevator per rad/s"),
      MAVOID_GAIN("KP_ALTITUDE", kp_altitude, "altitude loop, pitch per m"),
      MAVOID_GAIN("KI_ALTITUDE", ki_altitude, "altitude loop, integral"),
      MAVOID_GAIN("KD_ALTITUDE", kd_altitude, "altitude loop, pitch per rad of flight-path error"),
      MAVOID_GAIN("KP_THROTTLE", kp_throttle, "airspeed loop, throttle per m/s"),
      MAVOID_GAIN("KI_THROTTLE", ki_throttle, "airspeed loop, integral"),
      MAVOID_GAIN("K_YAW_DAMPER", k_yaw_damper, "rudder per rad/s of yaw rate"),
      ParamAccess{{"ROLL_LIMIT_RAD", false, "bank limit"},
                  [](const flight::Autopilot& a, const VehicleLinkParams&) { return a.params().roll_limit_rad; }, nullptr},
      ParamAccess{{"TURN_RADIUS_M", false, "the mission's turn radius"},
                  [](const flight::Autopilot& a, const VehicleLinkParams&) { return a.flight_constraints().turn_radius_m; },
                  nullptr},
      ParamAccess{{"CLEARANCE_M", false, "the mission's clearance of the map"},
                  [](const flight::Autopilot& a, const VehicleLinkParams&) { return a.flight_constraints().clearance_m; },
                  nullptr},
      ParamAccess{{"LASER_RANGE_M", false, "the laser ranger's reach"},
                  [](const flight::Autopilot&, const VehicleLinkParams& p) { return p.laser_range_m; }, nullptr},
      ParamAccess{{"SYSID_THISMAV", false, "this vehicle's MAVLink system id"},
                  [](const flight::Autopilot&, const VehicleLinkParams& p) { return static_cast<double>(p.system_id); },
                  nullptr},
  };
  return table;
}
#undef MAVOID_GAIN

constexpr std::uint8_t kParamTypeReal32 = 9;  // MAV_PARAM_TYPE_REAL32

}  // namespace

const std::vector<ParamInfo>& vehicle_params() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> out;
    for (const ParamAccess& a : param_table()) out.push_back(a.info);
    return out;
  }();
  return infos;
}

std::string validate(const VehicleLinkParams& p) {
  auto period = [](const char* name, double v) -> std::string {
    if (!(v > 0.0 && v <= 3600.0)) return std::string("vehicle link: ") + name + " must be in (0, 3600] s";
    return {};
  };
  for (const auto& [name, v] : {std::pair{"heartbeat_period_s", p.heartbeat_period_s},
                                {"position_period_s", p.position_period_s}, {"hud_period_s", p.hud_period_s},
                                {"gps_period_s", p.gps_period_s}, {"status_period_s", p.status_period_s},
                                {"home_period_s", p.home_period_s}}) {
    if (std::string m = period(name, v); !m.empty()) return m;
  }
  if (p.system_id == 0 || p.system_id == 255) return "vehicle link: system_id must be in [1, 254]";
  if (!(p.laser_range_m > 0.0 && p.laser_range_m < 655.0)) return "vehicle link: laser_range_m must be in (0, 655) m";
  if (!(std::abs(p.home_ground_m) < 1e4)) return "vehicle link: home_ground_m must be within 10 km of the origin's height";
  if (!(p.mission.timeout_s > 0.0 && p.mission.timeout_s <= 60.0)) return "vehicle link: mission.timeout_s must be in (0, 60] s";
  if (p.mission.retries < 0 || p.mission.retries > 20) return "vehicle link: mission.retries must be in [0, 20]";
  if (p.mission.max_items < 1) return "vehicle link: mission.max_items must be at least 1";
  if (p.max_queued_frames < 16) return "vehicle link: max_queued_frames must be at least 16";
  return {};
}

VehicleLink::VehicleLink(sim::Simulation& sim, const world::LocalFrame& frame, const VehicleLinkParams& params)
    : sim_(sim),
      frame_(frame),
      p_(params),
      receiver_(params.mission),
      sender_(params.mission),
      streams_{{Heartbeat::kId, params.heartbeat_period_s, params.heartbeat_period_s},
               {GlobalPositionInt::kId, params.position_period_s, params.position_period_s},
               {Attitude::kId, params.position_period_s, params.position_period_s},
               {VfrHud::kId, params.hud_period_s, params.hud_period_s},
               {GpsRawInt::kId, params.gps_period_s, params.gps_period_s},
               {SysStatus::kId, params.status_period_s, params.status_period_s},
               {MissionCurrent::kId, params.status_period_s, params.status_period_s},
               {HomePosition::kId, params.home_period_s, params.home_period_s}} {
  out_.reserve(256);
  estimate_ = sim_.autopilot().estimate();
  status_ = sim_.autopilot().status();
  reported_item_ = status_.mission_item;
  reported_version_ = status_.mission_version;
  sim_.subscribe(this);
}

VehicleLink::~VehicleLink() { sim_.unsubscribe(this); }

std::uint32_t VehicleLink::time_boot_ms() const {
  return static_cast<std::uint32_t>(std::max(0.0, sim_.time_s()) * 1000.0);
}

void VehicleLink::send(const Message& message) {
  if (out_.size() >= p_.max_queued_frames) {
    ++counts_.frames_dropped;
    return;
  }
  out_.push_back(encode_frame(message, FrameHeader{sequence_++, p_.system_id, p_.component_id}));
  ++counts_.frames_out;
}

void VehicleLink::send_all(std::vector<Message>& messages) {
  for (const Message& m : messages) send(m);
  messages.clear();
}

void VehicleLink::send_text(std::uint8_t severity, const std::string& text) {
  // Longer than one STATUSTEXT: chunks of 50 with one id (the MAVLink 2 extension fields),
  // the last one shorter, so that it ends with a NUL (an empty one when the text fills its
  // chunks exactly): that is how a receiver knows the text is whole.
  const bool chunked = text.size() > 50;
  const std::size_t chunks = chunked ? text.size() / 50 + 1 : 1;
  if (chunked && ++text_id_ == 0) text_id_ = 1;  // 0 means "one chunk"
  const std::uint16_t id = chunked ? text_id_ : 0;
  for (std::size_t c = 0; c < chunks && c < 256; ++c) {
    Statustext st;
    st.severity = severity;
    const std::string piece = text.substr(c * 50, 50);
    std::copy(piece.begin(), piece.end(), st.text.begin());
    st.id = id;
    st.chunk_seq = static_cast<std::uint8_t>(c);
    send(st);
  }
}

double VehicleLink::home_altitude_amsl_m() const { return frame_.origin().alt_m + p_.home_ground_m; }

void VehicleLink::send_heartbeat() {
  Heartbeat hb;
  hb.type = mav::kTypeFixedWing;
  hb.autopilot = mav::kAutopilotGeneric;
  hb.base_mode = mav::kModeFlagCustomModeEnabled | mav::kModeFlagAutoEnabled | mav::kModeFlagGuidedEnabled |
                 mav::kModeFlagStabilizeEnabled | (status_.armed ? mav::kModeFlagSafetyArmed : 0);
  hb.custom_mode = static_cast<std::uint32_t>(status_.mode);
  hb.system_status = collided_ ? mav::kStateEmergency : sim_.done() ? mav::kStateStandby
                     : status_.armed           ? mav::kStateActive
                                               : mav::kStateStandby;
  hb.mavlink_version = 3;
  send(hb);
  MavoidVehicle v;
  v.origin_lat = frame_.origin().lat_deg;
  v.origin_lon = frame_.origin().lon_deg;
  v.origin_alt = static_cast<float>(frame_.origin().alt_m);
  v.laser_range = static_cast<float>(p_.laser_range_m);
  v.simulated = p_.simulated ? 1 : 0;
  send(v);
}

void VehicleLink::send_autopilot_version() {
  AutopilotVersion v;
  // What this vehicle does: missions as MISSION_ITEM_INT and as MISSION_ITEM, parameters as
  // floats, COMMAND_INT, MAVLink 2 (MAV_PROTOCOL_CAPABILITY bits 1, 2, 4, 8, 8192).
  v.capabilities = 1u | 2u | 4u | 8u | 8192u;
  // Version as the spec packs it: major, minor, patch, then 255 for a release.
  v.flight_sw_version = (static_cast<std::uint32_t>(MAVOID_VERSION_MAJOR) << 24) |
                        (static_cast<std::uint32_t>(MAVOID_VERSION_MINOR) << 16) |
                        (static_cast<std::uint32_t>(MAVOID_VERSION_PATCH) << 8) | 255u;
  // A stable id per system id: "mavoid" in ASCII, then the system id.
  v.uid = (0x6d61766f6964ULL << 8) | p_.system_id;
  send(v);
}

void VehicleLink::send_global_position() {
  const world::Geodetic g = frame_.to_geodetic(estimate_.position_ned_m);
  GlobalPositionInt pos;
  pos.time_boot_ms = time_boot_ms();
  pos.lat = deg_e7(g.lat_deg);
  pos.lon = deg_e7(g.lon_deg);
  pos.alt = static_cast<std::int32_t>(std::lround(g.alt_m * 1000.0));
  pos.relative_alt = static_cast<std::int32_t>(std::lround((g.alt_m - home_altitude_amsl_m()) * 1000.0));
  pos.vx = clamp_i16(estimate_.velocity_ned_mps.x() * 100.0);
  pos.vy = clamp_i16(estimate_.velocity_ned_mps.y() * 100.0);
  pos.vz = clamp_i16(estimate_.velocity_ned_mps.z() * 100.0);
  pos.hdg = centidegrees_0_36000(estimate_.yaw_rad);
  send(pos);
}

void VehicleLink::send_attitude() {
  Attitude att;
  att.time_boot_ms = time_boot_ms();
  att.roll = static_cast<float>(estimate_.roll_rad);
  att.pitch = static_cast<float>(estimate_.pitch_rad);
  att.yaw = static_cast<float>(geometry::wrap_pi(estimate_.yaw_rad));
  att.rollspeed = static_cast<float>(estimate_.body_rates_radps.x());
  att.pitchspeed = static_cast<float>(estimate_.body_rates_radps.y());
  att.yawspeed = static_cast<float>(estimate_.body_rates_radps.z());
  send(att);
}

void VehicleLink::send_hud() {
  VfrHud hud;
  hud.airspeed = static_cast<float>(estimate_.airspeed_mps);
  hud.groundspeed = static_cast<float>(estimate_.groundspeed_mps());
  hud.alt = static_cast<float>(frame_.origin().alt_m + estimate_.altitude_m());
  hud.climb = static_cast<float>(-estimate_.velocity_ned_mps.z());
  hud.heading = static_cast<std::int16_t>(centidegrees_0_36000(estimate_.yaw_rad) / 100);
  hud.throttle = static_cast<std::uint16_t>(std::clamp(std::round(throttle_ * 100.0), 0.0, 100.0));
  send(hud);
}

void VehicleLink::send_gps() {
  const world::Geodetic g = frame_.to_geodetic(gps_fix_.position_ned_m);
  GpsRawInt raw;
  raw.time_usec = static_cast<std::uint64_t>(std::max(0.0, gps_fix_.time_s) * 1e6);
  raw.fix_type = mav::kGpsFix3d;
  raw.lat = deg_e7(g.lat_deg);
  raw.lon = deg_e7(g.lon_deg);
  raw.alt = static_cast<std::int32_t>(std::lround(g.alt_m * 1000.0));
  raw.eph = 100;  // HDOP 1.0
  raw.epv = 150;
  raw.vel = clamp_u16(gps_fix_.velocity_ned_mps.head<2>().norm() * 100.0);
  raw.cog = centidegrees_0_36000(std::atan2(gps_fix_.velocity_ned_mps.y(), gps_fix_.velocity_ned_mps.x()));
  raw.satellites_visible = 12;
  raw.alt_ellipsoid = raw.alt;
  send(raw);
}

void VehicleLink::send_status() {
  SysStatus s;
  const std::uint32_t sensors = mav::kSensor3dGyro | mav::kSensor3dAccel | mav::kSensorAbsolutePressure |
                                mav::kSensorDifferentialPressure | mav::kSensorGps | mav::kSensorLaserPosition |
                                mav::kSensorAngularRateControl | mav::kSensorAttitudeStabilization |
                                mav::kSensorYawPosition | mav::kSensorAltitudeControl |
                                mav::kSensorXyPositionControl | mav::kSensorMotorOutputs | mav::kSensorAhrs;
  s.onboard_control_sensors_present = sensors;
  s.onboard_control_sensors_enabled = sensors;
  s.onboard_control_sensors_health = collided_ ? 0 : sensors;
  s.voltage_battery = 65535;   // not measured
  s.current_battery = -1;
  s.battery_remaining = -1;
  send(s);
}

void VehicleLink::send_mission_current() {
  MissionCurrent mc;
  mc.seq = static_cast<std::uint16_t>(status_.mission_item > 0 ? status_.mission_item - 1 : 0);
  // UINT16_MAX: no mission (0 would say the field is not supported).
  mc.total = status_.mission_items > 1 ? static_cast<std::uint16_t>(std::min<std::size_t>(status_.mission_items - 1, 65534))
                                       : std::uint16_t{65535};
  mc.mission_state = status_.finished ? 5 : status_.paused ? 4 : 3;  // MISSION_STATE: complete, paused, active
  send(mc);
  reported_item_ = status_.mission_item;
}

void VehicleLink::send_home() {
  const auto& home = sim_.autopilot().home();
  if (!home) return;
  const world::Geodetic g = frame_.to_geodetic(Vec3(home->x(), home->y(), -p_.home_ground_m));
  HomePosition h;
  h.latitude = deg_e7(g.lat_deg);
  h.longitude = deg_e7(g.lon_deg);
  h.altitude = static_cast<std::int32_t>(std::lround(g.alt_m * 1000.0));
  h.x = static_cast<float>(home->x());
  h.y = static_cast<float>(home->y());
  h.z = static_cast<float>(-p_.home_ground_m);
  h.q = {1.0f, 0.0f, 0.0f, 0.0f};
  h.time_usec = static_cast<std::uint64_t>(std::max(0.0, sim_.time_s()) * 1e6);
  send(h);
}

void VehicleLink::tick(double now_s) {
  for (Stream& s : streams_) {
    if (s.period_s <= 0.0 || now_s < s.next_s) continue;
    s.next_s = std::max(s.next_s + s.period_s, now_s);  // no burst after a stall
    send_message(s.message_id);
  }
  receiver_.tick(now_s, scratch_);
  sender_.tick(now_s, scratch_);
  send_all(scratch_);
}

bool VehicleLink::send_message(std::uint32_t id) {
  // What the flight computer has not reported yet is not sent (no position before a step).
  switch (id) {
    case Heartbeat::kId:
    case MavoidVehicle::kId: send_heartbeat(); return true;
    case GlobalPositionInt::kId: if (stepped_) send_global_position(); return true;
    case Attitude::kId: if (stepped_) send_attitude(); return true;
    case VfrHud::kId: if (stepped_) send_hud(); return true;
    case GpsRawInt::kId: if (stepped_) send_gps(); return true;
    case SysStatus::kId: send_status(); return true;
    case MissionCurrent::kId: send_mission_current(); return true;
    case HomePosition::kId: send_home(); return true;
    case AutopilotVersion::kId: send_autopilot_version(); return true;
    default: return false;
  }
}

void VehicleLink::on_step(const sim::StepView& view) {
  estimate_ = view.estimate;
  status_ = view.status;
  gps_fix_ = view.readings.gps;
  throttle_ = view.commands.surfaces.throttle;
  stepped_ = true;
  if (status_.mission_version != reported_version_) {
    reported_version_ = status_.mission_version;
  }
  if (status_.mission_item != reported_item_) {
    if (status_.mission_item == reported_item_ + 1 && reported_item_ >= 1) {
      MissionItemReached reached;
      reached.seq = static_cast<std::uint16_t>(reported_item_ - 1);
      send(reached);
    }
    send_mission_current();
  }
  // Past the last waypoint the item does not advance: its arrival is the mission's end.
  if (status_.finished && !finished_reported_ && status_.mission_items >= 2) {
    MissionItemReached reached;
    reached.seq = static_cast<std::uint16_t>(status_.mission_items - 2);
    send(reached);
    send_mission_current();
  }
  finished_reported_ = status_.finished;
}

void VehicleLink::on_event(const sim::Event& event) {
  using K = sim::EventKind;
  switch (event.kind) {
    case K::kCollision:
      collided_ = true;
      send_text(mav::kSeverityCritical, "collision: " + event.detail);
      break;
    case K::kFinished: send_text(mav::kSeverityInfo, "mission finished"); break;
    case K::kTimeout: send_text(mav::kSeverityWarning, "flight time limit reached"); break;
    case K::kStall:
    case K::kSaturation:
    case K::kAltitudeError: send_text(mav::kSeverityWarning, std::string(sim::to_string(event.kind)) + ": " + event.detail); break;
    case K::kAvoidance: send_text(mav::kSeverityNotice, event.detail); break;
    case K::kStart:
    case K::kWaypointSwitch:
    case K::kPieceSwitch:
    case K::kLaserShot: break;
  }
}

void VehicleLink::on_laser(const sim::LaserRecord& shot) {
  const Vec3 beam = shot.end_ned_m - shot.origin_ned_m;
  const double range_m = beam.norm();
  DistanceSensor d;
  d.time_boot_ms = static_cast<std::uint32_t>(shot.t_s * 1000.0);
  d.min_distance = 0;
  d.max_distance = clamp_u16(p_.laser_range_m * 100.0);
  d.current_distance = shot.hit && !shot.dropout ? clamp_u16(range_m * 100.0) : d.max_distance;
  d.type = mav::kDistanceSensorLaser;
  d.orientation = mav::kSensorRotationCustom;
  d.signal_quality = shot.hit && !shot.dropout ? 100 : 1;  // 1: no return
  // The gimballed beam's direction in the body frame (as common.xml asks), from the attitude the
  // flight computer estimates: the rotation of the body x axis onto the beam, yaw then pitch.
  const Eigen::Matrix3d body_to_ned =
      (Eigen::AngleAxisd(estimate_.yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(estimate_.pitch_rad, Vec3::UnitY()) *
       Eigen::AngleAxisd(estimate_.roll_rad, Vec3::UnitX()))
          .toRotationMatrix();
  const Vec3 in_body = body_to_ned.transpose() * beam;
  const double yaw = std::atan2(in_body.y(), in_body.x());
  const double pitch = std::atan2(-in_body.z(), in_body.head<2>().norm());
  d.quaternion = {static_cast<float>(std::cos(yaw / 2) * std::cos(pitch / 2)),
                  static_cast<float>(-std::sin(yaw / 2) * std::sin(pitch / 2)),
                  static_cast<float>(std::cos(yaw / 2) * std::sin(pitch / 2)),
                  static_cast<float>(std::sin(yaw / 2) * std::cos(pitch / 2))};
  send(d);
  if (shot.seen_as == flight::ReturnKind::kObstacle) {
    MavoidLaserPoint point;
    point.time_boot_ms = d.time_boot_ms;
    point.x = static_cast<float>(shot.end_ned_m.x());
    point.y = static_cast<float>(shot.end_ned_m.y());
    point.z = static_cast<float>(shot.end_ned_m.z());
    const reactive::PointMemory* memory = sim_.autopilot().points();
    point.stored = static_cast<std::uint16_t>(memory ? std::min<std::size_t>(memory->size(), 65535) : 0);
    send(point);
  }
}

void VehicleLink::on_decision(const sim::DecisionRecord& record) {
  const flight::ReactiveDecision& d = record.decision;
  MavoidDecision m;
  m.time_boot_ms = static_cast<std::uint32_t>(d.t_s * 1000.0);
  m.decision = ++decisions_;
  m.x = static_cast<float>(d.position_ne_m.x());
  m.y = static_cast<float>(d.position_ne_m.y());
  m.course = static_cast<float>(d.course_rad);
  m.desired_course = static_cast<float>(d.psi_d_rad);
  m.points_considered = static_cast<std::uint16_t>(std::min<std::size_t>(d.points_considered, 65535));
  // One MAVOID_SIDE per side weighed, at most 255 of them (a decision weighs two per point).
  const std::size_t sides = std::min<std::size_t>(record.sides.size(), 255);
  m.sides = static_cast<std::uint16_t>(sides);
  m.chosen = kNoSideChosen;
  for (std::size_t i = 0; i < sides && d.has_side; ++i) {
    const auto& s = record.sides[i];
    if (s.apex == d.side.apex && s.end == d.side.end) m.chosen = static_cast<std::uint16_t>(i);
  }
  m.kind = decision_kind(d.kind);
  m.side_map_clear = d.side_map_clear ? 1 : 0;
  send(m);
  for (std::size_t i = 0; i < sides; ++i) {
    const auto& s = record.sides[i];
    MavoidSide side;
    side.decision = m.decision;
    side.apex_x = static_cast<float>(s.apex.x());
    side.apex_y = static_cast<float>(s.apex.y());
    side.end_x = static_cast<float>(s.end.x());
    side.end_y = static_cast<float>(s.end.y());
    side.track_x = static_cast<float>(s.track_point.x());
    side.track_y = static_cast<float>(s.track_point.y());
    side.cost = static_cast<float>(s.cost_m);
    side.index = static_cast<std::uint16_t>(i);
    side.side = static_cast<std::int8_t>(s.side);
    side.flags = static_cast<std::uint8_t>((s.crossed ? kSideCrossed : 0) | (s.trackable ? kSideTrackable : 0) |
                                           (s.case_one ? kSideCaseOne : 0) | (m.chosen == i ? kSideChosen : 0));
    send(side);
  }
}

std::vector<MissionItemInt> VehicleLink::mission_items() const {
  const auto& waypoints = sim_.autopilot().loaded_mission();
  const double home_alt = home_altitude_amsl_m();
  std::vector<MissionItemInt> items;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const world::Geodetic g = frame_.to_geodetic(waypoints[i]);
    MissionItemInt item;
    item.x = deg_e7(g.lat_deg);
    item.y = deg_e7(g.lon_deg);
    item.z = static_cast<float>(g.alt_m - home_alt);
    item.command = mav::kCmdNavWaypoint;
    item.frame = mav::kFrameGlobalRelativeAltInt;
    item.autocontinue = 1;
    item.current = status_.mission_item == i ? 1 : 0;
    items.push_back(item);
  }
  return items;
}

void VehicleLink::load_uploaded(double /*now_s*/) {
  const std::vector<MissionItemInt>& items = receiver_.items();
  std::vector<Vec3> waypoints;
  waypoints.reserve(items.size() + 1);
  // The start: where the aircraft is in flight, home before.
  const auto& home = sim_.autopilot().home();
  waypoints.push_back(estimate_.initialised ? estimate_.position_ned_m : home ? *home : Vec3::Zero());
  const double home_alt = home_altitude_amsl_m();
  std::string refusal;
  std::uint8_t result = mav::kMissionAccepted;
  for (const MissionItemInt& item : items) {
    if (item.command != mav::kCmdNavWaypoint && item.command != mav::kCmdNavTakeoff) {
      result = mav::kMissionUnsupported;
      refusal = "item " + std::to_string(item.seq) + ": command " + std::to_string(item.command) +
                " is not supported (NAV_WAYPOINT 16 and NAV_TAKEOFF 22 are)";
      break;
    }
    double alt_amsl_m = 0.0;
    switch (item.frame) {
      case mav::kFrameGlobalRelativeAltInt:
      case mav::kFrameGlobalRelativeAlt: alt_amsl_m = home_alt + item.z; break;
      case mav::kFrameGlobalInt:
      case mav::kFrameGlobal: alt_amsl_m = item.z; break;
      default:
        result = mav::kMissionUnsupportedFrame;
        refusal = "item " + std::to_string(item.seq) + ": frame " + std::to_string(item.frame) +
                  " is not supported (GLOBAL_INT 5 and GLOBAL_RELATIVE_ALT_INT 6 are)";
        break;
    }
    if (result != mav::kMissionAccepted) break;
    const double lat = item.x * 1e-7, lon = item.y * 1e-7;
    if (!(std::abs(lat) <= 90.0 && std::abs(lon) <= 180.0 && std::isfinite(item.z))) {
      result = mav::kMissionInvalid;
      refusal = "item " + std::to_string(item.seq) + ": latitude, longitude or altitude out of range";
      break;
    }
    if (std::abs(alt_amsl_m - frame_.origin().alt_m) > kMaxAltitudeOffsetM) {
      result = mav::kMissionInvalid;
      refusal = "item " + std::to_string(item.seq) + ": altitude more than 10 km from the origin's";
      break;
    }
    const Vec3 ned = frame_.to_ned(lat, lon, alt_amsl_m);
    if (ned.head<2>().norm() > 1e6) {
      result = mav::kMissionInvalid;
      refusal = "item " + std::to_string(item.seq) + ": more than 1000 km from the origin";
      break;
    }
    waypoints.push_back(ned);
  }
  if (result == mav::kMissionAccepted) {
    if (items.empty()) {
      result = mav::kMissionInvalid;
      refusal = "an empty mission is not flown; keep the one loaded";
    } else {
      refusal = sim_.flight_computer().load_mission(waypoints, sim_.autopilot().flight_constraints());
      if (!refusal.empty()) result = mav::kMissionDenied;
    }
  }
  receiver_.finish(result, scratch_);
  send_all(scratch_);
  if (result == mav::kMissionAccepted) {
    ++counts_.missions_loaded;
    status_ = sim_.autopilot().status();
    send_text(mav::kSeverityInfo, "mission of " + std::to_string(items.size()) + " items loaded");
    send_mission_current();
  } else {
    ++counts_.missions_refused;
    send_text(mav::kSeverityWarning, "mission refused: " + refusal);
  }
}

std::optional<std::size_t> VehicleLink::param_index(const std::array<char, 16>& id) const {
  const std::string name(id.data(), std::find(id.begin(), id.end(), '\0'));
  const auto& table = param_table();
  for (std::size_t i = 0; i < table.size(); ++i)
    if (name == table[i].info.name) return i;
  return std::nullopt;
}

void VehicleLink::send_param(std::size_t index) {
  const auto& table = param_table();
  ParamValue v;
  const std::string name = table[index].info.name;
  std::copy(name.begin(), name.end(), v.param_id.begin());
  v.param_value = static_cast<float>(table[index].get(sim_.autopilot(), p_));
  v.param_type = kParamTypeReal32;
  v.param_count = static_cast<std::uint16_t>(table.size());
  v.param_index = static_cast<std::uint16_t>(index);
  send(v);
}

void VehicleLink::handle_param_set(const ParamSet& set) {
  const auto index = param_index(set.param_id);
  if (!index) return;  // an unknown name: no PARAM_VALUE, as the protocol asks
  const ParamAccess& a = param_table()[*index];
  std::string refusal;
  if (!a.info.settable) {
    refusal = "is read only";
  } else if (!std::isfinite(set.param_value)) {
    refusal = "must be a finite number";
  } else if (a.gain != nullptr) {
    flight::AutopilotGains gains = sim_.autopilot().gains();
    gains.*(a.gain) = set.param_value;
    refusal = sim_.flight_computer().set_gains(gains);
  } else {
    refusal = sim_.flight_computer().set_airspeed(set.param_value);
  }
  if (!refusal.empty()) send_text(mav::kSeverityWarning, std::string(a.info.name) + " not set: " + refusal);
  send_param(*index);  // the value now, changed or not: how the protocol says taken or refused
}

std::uint8_t VehicleLink::command_result(const std::string& refusal, const std::string& what) {
  if (refusal.empty()) return mav::kResultAccepted;
  send_text(mav::kSeverityWarning, what + " refused: " + refusal);
  return mav::kResultDenied;
}

VehicleLink::Stream* VehicleLink::stream_for(std::uint32_t id) {
  for (Stream& st : streams_)
    if (st.message_id == id) return &st;
  return nullptr;
}

void VehicleLink::handle_command(std::uint16_t command, const std::array<float, 7>& param, Peer from, bool is_int,
                                 std::int32_t x, std::int32_t y, std::uint8_t frame, std::uint8_t confirmation,
                                 double now_s) {
  const auto same_bits = [](const std::array<float, 7>& a, const std::array<float, 7>& b) {
    return std::memcmp(a.data(), b.data(), sizeof(float) * a.size()) == 0;  // NaN equal to itself
  };
  constexpr double kRetryWindowS = 5.0;
  if (confirmation > 0 && last_command_ && last_command_->from == from && last_command_->command == command &&
      same_bits(last_command_->param, param) && now_s - last_command_->taken_s <= kRetryWindowS) {
    CommandAck again;
    again.command = command;
    again.result = last_command_->result;
    again.target_system = from.system_id;
    again.target_component = from.component_id;
    send(again);
    return;
  }
  ++counts_.commands;
  flight::Autopilot& fc = sim_.flight_computer();
  std::uint8_t result = mav::kResultUnsupported;
  switch (command) {
    case mav::kCmdComponentArmDisarm:
      result = command_result(fc.arm(param[0] > 0.5f), param[0] > 0.5f ? "arm" : "disarm");
      break;
    case mav::kCmdMissionStart: {
      std::string refusal = fc.status().mode == flight::FlightMode::kAuto ? "" : fc.set_mode(flight::FlightMode::kAuto);
      const auto first = whole_number(param[0], 65535);
      if (!first) refusal = "first item " + std::to_string(param[0]) + " is not an item number";
      if (refusal.empty() && *first >= 1) refusal = fc.set_current_item(*first + 1);
      result = command_result(refusal, "mission start");
      break;
    }
    case mav::kCmdDoSetMode: {
      const auto mode = mode_of(param[1]);
      result = mode ? command_result(fc.set_mode(*mode), "set mode")
                    : command_result("custom mode " + std::to_string(param[1]) + " is none of 0 auto, 1 loiter, 2 return",
                                     "set mode");
      break;
    }
    case mav::kCmdNavReturnToLaunch: result = command_result(fc.set_mode(flight::FlightMode::kReturn), "return"); break;
    case mav::kCmdNavLoiterUnlim: result = command_result(fc.set_mode(flight::FlightMode::kLoiter), "loiter"); break;
    case mav::kCmdDoPauseContinue:
      result = param[0] == 0.0f ? command_result(fc.pause(), "pause") : command_result(fc.resume(), "continue");
      break;
    case mav::kCmdDoSetHome: {
      Vec3 home = estimate_.position_ned_m;
      if (param[0] != 1.0f) {
        const double lat = is_int ? x * 1e-7 : param[4], lon = is_int ? y * 1e-7 : param[5];
        // COMMAND_INT says its frame; COMMAND_LONG's altitude is AMSL, as the command defines it.
        const bool relative = is_int && (frame == mav::kFrameGlobalRelativeAlt || frame == mav::kFrameGlobalRelativeAltInt);
        const double alt_amsl_m = relative ? home_altitude_amsl_m() + param[6] : param[6];
        if (!(std::abs(lat) <= 90.0 && std::abs(lon) <= 180.0 && std::isfinite(alt_amsl_m) &&
              std::abs(alt_amsl_m - frame_.origin().alt_m) <= kMaxAltitudeOffsetM)) {
          result = command_result("latitude, longitude or altitude out of range", "set home");
          break;
        }
        home = frame_.to_ned(lat, lon, alt_amsl_m);
      }
      result = command_result(fc.set_home(home), "set home");
      if (result == mav::kResultAccepted) send_home();
      break;
    }
    case mav::kCmdRequestMessage: {
      const auto id = whole_number(param[0], 0xFFFFFF);
      result = id && send_message(*id) ? mav::kResultAccepted : mav::kResultUnsupported;
      break;
    }
    case mav::kCmdRequestAutopilotCapabilities:  // the older way QGroundControl and MAVProxy still ask
      send_autopilot_version();
      result = mav::kResultAccepted;
      break;
    case mav::kCmdSetMessageInterval: {
      const auto id = whole_number(param[0], 0xFFFFFF);
      Stream* st = id ? stream_for(*id) : nullptr;
      const double interval_us = param[1];
      if (st == nullptr) {
        result = mav::kResultUnsupported;
      } else if (interval_us == 0.0 || interval_us == -1.0 || (interval_us > 0.0 && interval_us <= 3.6e9)) {
        // 0: the default rate; -1: off; else the interval, at most 50 Hz.
        st->period_s = interval_us == 0.0 ? st->default_period_s : interval_us < 0.0 ? 0.0 : std::max(0.02, interval_us * 1e-6);
        st->next_s = 0.0;
        result = mav::kResultAccepted;
      } else {
        result = command_result("interval must be -1 (off), 0 (default) or in (0, 3600 s] as microseconds", "message interval");
      }
      break;
    }
    case kMavCmdMavoidAddPopup: {
      if (!p_.simulated) {
        result = mav::kResultUnsupported;
        break;
      }
      sim::PopupBox box;
      box.center_ne_m = {param[0], param[1]};
      box.width_n_m = param[2];
      box.width_e_m = param[3];
      box.height_m = param[4];
      const bool finite = std::all_of(param.begin(), param.begin() + 5, [](float v) { return std::isfinite(v); });
      std::string refusal = finite ? sim_.add_popup(box) : "north, east, widths and height must be finite numbers";
      result = command_result(refusal, "pop-up");
      if (result == mav::kResultAccepted) send_text(mav::kSeverityNotice, "pop-up put into the simulated world");
      break;
    }
    default: break;
  }
  if (result != mav::kResultAccepted) ++counts_.commands_refused;
  last_command_ = LastCommand{from, command, param, result, now_s};
  CommandAck ack;
  ack.command = command;
  ack.result = result;
  ack.target_system = from.system_id;
  ack.target_component = from.component_id;
  send(ack);
  status_ = sim_.autopilot().status();
}

void VehicleLink::handle(const Message& message, Peer from, double now_s) {
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, MissionCount>) {
          if (m.mission_type == mav::kMissionTypeMission) {
            receiver_.on_count(m, from, now_s, scratch_);
          } else {
            scratch_.emplace_back(mission_ack(from, mav::kMissionUnsupported, m.mission_type));
          }
        } else if constexpr (std::is_same_v<M, MissionItemInt>) {
          receiver_.on_item(m, from, now_s, scratch_);
        } else if constexpr (std::is_same_v<M, MissionItem>) {
          // The older float form, answered to a MISSION_REQUEST_INT by some ground stations:
          // taken as the integer one (degrees times 1e7 in the global frames).
          MissionItemInt as_int;
          as_int.param1 = m.param1, as_int.param2 = m.param2, as_int.param3 = m.param3, as_int.param4 = m.param4;
          const bool global = m.frame == mav::kFrameGlobal || m.frame == mav::kFrameGlobalRelativeAlt;
          const double scale = global ? 1e7 : 1.0;
          const double x_scaled = static_cast<double>(m.x) * scale, y_scaled = static_cast<double>(m.y) * scale;
          if (!(std::abs(x_scaled) < 2.1e9 && std::abs(y_scaled) < 2.1e9)) return;  // not a position: ignored, re-asked
          as_int.x = static_cast<std::int32_t>(std::lround(x_scaled));
          as_int.y = static_cast<std::int32_t>(std::lround(y_scaled));
          as_int.z = m.z;
          as_int.seq = m.seq;
          as_int.command = m.command;
          as_int.target_system = m.target_system;
          as_int.target_component = m.target_component;
          as_int.frame = global ? static_cast<std::uint8_t>(m.frame == mav::kFrameGlobal ? mav::kFrameGlobalInt
                                                                                          : mav::kFrameGlobalRelativeAltInt)
                                : m.frame;
          as_int.current = m.current;
          as_int.autocontinue = m.autocontinue;
          as_int.mission_type = m.mission_type;
          receiver_.on_item(as_int, from, now_s, scratch_);
        } else if constexpr (std::is_same_v<M, MissionRequestList>) {
          if (m.mission_type == mav::kMissionTypeMission) {
            sender_.start(mission_items(), m.mission_type, from, now_s, scratch_);
          } else {
            // No fence and no rally points: an empty list of that type, as ground stations expect.
            scratch_.emplace_back(mission_count(from, 0, m.mission_type));
          }
        } else if constexpr (std::is_same_v<M, MissionRequestInt> || std::is_same_v<M, MissionRequest>) {
          sender_.on_request(m.seq, m.mission_type, from, now_s, scratch_);
        } else if constexpr (std::is_same_v<M, MissionAck>) {
          sender_.on_ack(m, from);
          receiver_.on_ack(m, from);
        } else if constexpr (std::is_same_v<M, MissionSetCurrent>) {
          const std::string refusal = sim_.flight_computer().set_current_item(static_cast<std::size_t>(m.seq) + 1);
          if (!refusal.empty()) send_text(mav::kSeverityWarning, "set current item refused: " + refusal);
          status_ = sim_.autopilot().status();
          send_mission_current();
        } else if constexpr (std::is_same_v<M, MissionClearAll>) {
          scratch_.emplace_back(mission_ack(from, mav::kMissionDenied, m.mission_type));
          send_all(scratch_);
          send_text(mav::kSeverityWarning, "clearing the mission in flight is refused; upload another");
        } else if constexpr (std::is_same_v<M, CommandLong>) {
          handle_command(m.command, {m.param1, m.param2, m.param3, m.param4, m.param5, m.param6, m.param7}, from,
                         false, 0, 0, 0, m.confirmation, now_s);
        } else if constexpr (std::is_same_v<M, CommandInt>) {
          handle_command(m.command, {m.param1, m.param2, m.param3, m.param4, static_cast<float>(m.x * 1e-7),
                                     static_cast<float>(m.y * 1e-7), m.z},
                         from, true, m.x, m.y, m.frame, 0, now_s);
        } else if constexpr (std::is_same_v<M, SetMode>) {
          if (const auto mode = mode_of(static_cast<double>(m.custom_mode))) {
            const std::string refusal = sim_.flight_computer().set_mode(*mode);
            if (!refusal.empty()) send_text(mav::kSeverityWarning, "set mode refused: " + refusal);
          } else {
            send_text(mav::kSeverityWarning, "set mode refused: custom mode is none of 0 auto, 1 loiter, 2 return");
          }
          status_ = sim_.autopilot().status();
        } else if constexpr (std::is_same_v<M, ParamRequestList>) {
          for (std::size_t i = 0; i < param_table().size(); ++i) send_param(i);
        } else if constexpr (std::is_same_v<M, ParamRequestRead>) {
          if (m.param_index >= 0 && static_cast<std::size_t>(m.param_index) < param_table().size()) {
            send_param(static_cast<std::size_t>(m.param_index));
          } else if (m.param_index == -1) {
            if (const auto index = param_index(m.param_id)) send_param(*index);
          }
        } else if constexpr (std::is_same_v<M, ParamSet>) {
          handle_param_set(m);
        } else if constexpr (std::is_same_v<M, Timesync>) {
          if (m.tc1 == 0) {
            Timesync reply;
            reply.tc1 = static_cast<std::int64_t>(now_s * 1e9);
            reply.ts1 = m.ts1;
            reply.target_system = from.system_id;
            reply.target_component = from.component_id;
            scratch_.emplace_back(reply);
          }
        }
      },
      message);
  send_all(scratch_);
  if (receiver_.state() == MissionReceiver::State::kComplete) load_uploaded(now_s);
}

void VehicleLink::receive(const Frame& frame, double now_s) {
  ++counts_.frames_in;
  const auto message = decode(frame);
  if (!message) return;
  const Peer from{frame.header.system_id, frame.header.component_id};
  const bool for_others = std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        bool others = false;
        if constexpr (kHasTarget<M>) others = m.target_system != 0 && m.target_system != p_.system_id;
        if constexpr (kHasTargetComponent<M>)
          others = others || (m.target_component != 0 && m.target_component != p_.component_id);
        return others;
      },
      *message);
  if (for_others) {
    ++counts_.frames_for_others;
    return;
  }
  if (from.system_id == p_.system_id) return;  // our own, looped back
  if (const auto* hb = std::get_if<Heartbeat>(&*message)) {
    if (hb->type == mav::kTypeGcs) ground_ = from;
  } else {
    ground_ = from;
  }
  last_heard_s_ = now_s;
  handle(*message, from, now_s);
}

}  // namespace mavoid::link
