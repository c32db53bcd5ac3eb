#pragma once
// A simulated flight's records as files: the telemetry as CSV, the events as JSON lines, a
// summary as JSON (its pictures and report page are drawn by src/report). Everything here
// reads a sim::FlightResult and never throws; NaN and infinity are written as empty CSV cells
// and JSON null.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mavoid/io/scenario.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::io {

// What the summary says about the flight besides the result: how it was set up.
struct FlightInfo {
  std::string scenario;                  // the scenario's name
  std::string model;                     // "6dof" or "guidance"
  std::uint64_t seed = 0;
  double airspeed_mps = std::numeric_limits<double>::quiet_NaN();  // commanded
  Vec3 wind_steady_ned_mps{Vec3::Zero()};
  bool gusts = false;
  std::string gusts_preset;              // "off", "light", "moderate", "custom" (free text)
  double dt_s = std::numeric_limits<double>::quiet_NaN();
  double planned_path_length_m = std::numeric_limits<double>::quiet_NaN();  // 3-D, waypoints
  std::size_t waypoint_count = 0;
};

// The setup of a scenario flown along these waypoints.
FlightInfo flight_info(const Scenario& scenario, const std::vector<Vec3>& waypoints);

// The names in the formats below are the enums' own to_string (sim::to_string of an event kind
// or a status, flight::to_string of a path kind, aircraft::to_string of a model): stable, part
// of the formats.

// Header
//   t_s,north_m,east_m,alt_m,airspeed_mps,groundspeed_mps,course_deg,heading_deg,roll_deg,
//   pitch_deg,climb_rate_mps,throttle,cross_track_m,altitude_cmd_m,active_waypoint,path_kind,
//   clearance_m,terrain_m,wind_n_mps,wind_e_mps,wind_d_mps,avoiding,alpha_deg,sideslip_deg,
//   elevator_deg,aileron_deg,rudder_deg
// then one row per telemetry sample: times and lengths to the millimetre, attitude and course
// to 0.001 deg, angle of attack, sideslip and surfaces to 0.01 deg, throttle to 1e-4;
// path_kind "line" or "orbit", avoiding 0 or 1. Locale independent.
std::string telemetry_csv(const sim::FlightResult& result);

// One JSON object per line and event:
//   {"t_s", "event", "north_m", "east_m", "alt_m", "waypoint", "detail"}
std::string events_jsonl(const sim::FlightResult& result);

// {"scenario", "model", "seed", "airspeed_mps", "wind_steady_ned_mps": [n, e, d], "gusts",
//  "gusts_preset", "dt_s", "planned_path_length_m", "waypoint_count",
//  "status", "message", "completed", "end_reason", "collided",
//  "collision": null | {"t_s", "north_m", "east_m", "alt_m", "obstacle"},
//  "min_clearance_m", "min_clearance_at": {"t_s", "north_m", "east_m", "alt_m"},
//  "max_cross_track_m", "rms_cross_track_m", "flight_time_s", "distance_flown_m",
//  "waypoints_reached", "telemetry_samples", "events"}
// Non-finite numbers are null.
nlohmann::json summary_json(const sim::FlightResult& result, const FlightInfo& info);

}  // namespace mavoid::io
