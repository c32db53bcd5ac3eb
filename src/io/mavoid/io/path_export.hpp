#pragma once
// Planned paths out to files: our own JSON record of a plan, QGroundControl's mission plan
// and Google Earth's KML.
//
// The geodetic exports need a world::LocalFrame. When the world has no origin the `mavoid` CLI
// passes a default one (it says which in its output), so such files put the city at an
// arbitrary but fixed place on the globe.
//
// Altitudes: the local frame's zero is GeoOrigin::alt_m above mean sea level (world::LocalFrame),
// which is what QGroundControl's "Absolute" (MAV_FRAME_GLOBAL) and KML's "absolute" hold, so
// heights go out unchanged.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "mavoid/world/geodetic.hpp"
#include "mavoid/planning/rrt.hpp"

namespace mavoid::io {

// File-format names of the enums (stable: they are part of the formats below).
const char* status_name(planning::PlanStatus status);  // "found", "no-path-within-budget", ...

// {"status", "message", "waypoints": [{"north_m", "east_m", "alt_m"}], "raw_waypoints",
//  "start", "goal", "parameters": {every PlannerParams and FlightConstraints field},
//  "flight_used": {the FlightConstraints with altitude_m / height_agl_m resolved},
//  "tree_size", "iterations", "first_path_iteration", "paths_found", "length_m",
//  "waypoints_before_smoothing", "waypoints_after_smoothing"}
// with the members of extra (an object) added last; a member of extra replaces one of the
// same name. NaN and infinity are written as null. Never throws.
// Where a waypoint may be, in every file and option that gives one: |north|, |east| at most
// kMaxWaypointOffsetM from the origin, altitude in [kMinWaypointAltM, kMaxWaypointAltM].
inline constexpr double kMaxWaypointOffsetM = 1e6;
inline constexpr double kMinWaypointAltM = -1000.0;
inline constexpr double kMaxWaypointAltM = 20000.0;
// Empty when (north, east, alt) is within those bounds; else what is out and the range.
std::string waypoint_out_of_range(double north_m, double east_m, double alt_m);

// A path read back from path.json: its waypoints and the flight constraints the planner used
// ("flight_used"), so that the path is flown as it was planned.
struct PathRead {
  std::vector<geometry::Vec3> waypoints;
  planning::FlightConstraints flight;
  std::string error;  // "<file>: <field>: <what is wrong>"; empty on success
  [[nodiscard]] bool ok() const { return error.empty(); }
};
PathRead parse_path_json(const std::string& text, const std::string& file_label);
PathRead read_path_json(const std::string& path);

std::string path_json(const planning::PlanResult& result, const planning::PlannerParams& params,
                      const nlohmann::json& extra = nlohmann::json::object());

// QGroundControl plan file, format of docs.qgroundcontrol.com "Plan File Format" (fileType
// "Plan", version 1; mission version 2).
struct QgcPlanOptions {
  enum class Firmware { kPx4 = 12, kArduPilot = 3 };  // MAV_AUTOPILOT values
  Firmware firmware = Firmware::kPx4;
  double cruise_speed_mps = 13.0;  // a small fixed wing's cruise; the paper gives no airspeed
  double hover_speed_mps = 5.0;    // QGroundControl's default; unused by fixed wings
  double hold_s = 0.0;             // MAV_CMD_NAV_WAYPOINT param1
  double acceptance_radius_m = 0.0;  // param2; 0 lets the autopilot choose
  double pass_radius_m = 0.0;        // param3; 0 passes through the waypoint
  // Local altitude of the launch point, straight below the first waypoint (the ground there):
  // the plan's home position.
  double home_alt_m = 0.0;
  // How each item's altitude is given:
  //   kAmsl     MAV_FRAME_GLOBAL (0), QGroundControl's "Absolute": height above mean sea
  //             level, mavoid's own frame; the autopilot flies straight legs between them.
  //   kTerrain  MAV_FRAME_GLOBAL_TERRAIN_ALT (10), "Terrain Frame": height above the ground,
  //             which an autopilot with terrain data (ArduPilot) holds along the whole leg.
  enum class Altitudes { kAmsl, kTerrain };
  Altitudes altitudes = Altitudes::kAmsl;
  const world::Terrain* terrain = nullptr;  // for kTerrain: the ground the heights are over
};

// One SimpleItem (MAV_CMD_NAV_WAYPOINT = 16) per waypoint, the first included, in the frame of
// options.altitudes. Home (plannedHomePosition) is the launch point below the first waypoint at
// options.home_alt_m. vehicleType is MAV_TYPE_FIXED_WING (1). Never throws; an empty waypoint
// list, or kTerrain without a terrain, gives an empty string.
std::string qgc_plan_json(const std::vector<geometry::Vec3>& waypoints_ned, const world::LocalFrame& frame,
                          const QgcPlanOptions& options = {});

// KML 2.2 (OGC 07-147r2): a LineString through the waypoints and a Placemark per waypoint.
struct KmlOptions {
  enum class Altitude {
    kAbsolute,          // height of each waypoint above mean sea level, mavoid's own frame
    kRelativeToGround,  // local altitude minus the terrain's height below (needs terrain)
  };
  Altitude altitude = Altitude::kAbsolute;
  std::string name = "mavoid path";
  // For kRelativeToGround; null means flat ground at local altitude 0.
  const world::Terrain* terrain = nullptr;
};

// Google Earth interpolates relativeToGround lines along the ground, so between waypoints
// such a line follows the terrain rather than the straight leg flown. Never throws.
std::string path_kml(const std::vector<geometry::Vec3>& waypoints_ned, const world::LocalFrame& frame,
                     const KmlOptions& options = {});

// What a planned mission goes out as, for a real autopilot and for a map.
struct MissionFiles {
  // path.plan: AMSL items, or for a height-above-ground (constant-height) mission items in the
  // terrain frame at the planned height over the ground.
  std::string plan;
  // path-amsl.plan, constant-height missions only: AMSL items for an autopilot without terrain
  // data, dense enough that every straight leg keeps the planner's clearance over the terrain
  // (planning::straight_legs_over_terrain); empty otherwise.
  std::string plan_amsl;
  std::string kml;  // the legs flown: path.plan's for AMSL missions, path-amsl.plan's otherwise
  std::size_t amsl_points_added = 0;
  std::size_t amsl_legs_lifted = 0;
};
MissionFiles mission_files(const std::vector<geometry::Vec3>& waypoints_ned, const planning::FlightConstraints& flight,
                           const world::Terrain& terrain, const world::LocalFrame& frame, QgcPlanOptions qgc = {});

// Escapes &, <, >, " and ' for XML text and attributes, and replaces control characters that
// XML 1.0 forbids with '?'.
std::string xml_escape(std::string_view text);

}  // namespace mavoid::io
