#pragma once
// A simulated flight out to files: the telemetry as CSV, the events as JSON lines, a summary
// as JSON, and two pictures (SVG): the ground track on the map and the altitude profile along
// the track. Everything here reads a sim::FlightResult and never throws; NaN and infinity are
// written as empty CSV cells, JSON null, and left out of pictures.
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

// report.html: one page that a browser opens, with the flight's summary as a table and the
// pictures written beside it (file names relative to the page; empty names are left out).
struct ReportPage {
  std::string title;
  std::vector<std::string> pictures;   // e.g. ground_track.svg, altitude_profile.svg, plan.svg
  std::vector<std::string> data_files; // e.g. telemetry.csv, events.jsonl, summary.json
};
std::string report_html(const nlohmann::json& summary, const ReportPage& page);

struct GroundTrackOptions {
  double map_size_px = 1000.0;         // the map's longer side
  double margin_px = 40.0;
  std::string title;                   // first title line; the flight in numbers follows it
  bool number_waypoints = true;
  std::size_t max_terrain_cells = 200; // per side of the terrain raster
  std::size_t max_track_points = 5000; // the flown track is decimated to at most this many
  // Buildings whose roof plus clearance_m lies below this altitude are drawn pale and hatched,
  // as ones the aircraft may overfly (NaN: none).
  double flight_altitude_m = std::numeric_limits<double>::quiet_NaN();
  double clearance_m = 0.0;
  // The setup, for the third title line and the wind arrow (without it the wind arrow shows
  // the mean wind of the telemetry).
  std::optional<FlightInfo> info;
  // Pop-up obstacles: in the truth the aircraft flew through, not on the map that world is.
  // Drawn over the map's buildings in their own colour, and kept in view.
  std::vector<sim::PopupBox> popups;
  std::size_t max_laser_beams = 3000;  // beams and map/below returns drawn (every k-th shot beyond)
};

// North-up map in the look of render_plan_svg: terrain, buildings shaded by roof altitude,
// the planned waypoint legs (dashed, numbered waypoints), the planned kappa-trajectory
// (result.planned_trajectory), the flown ground track (solid, from telemetry), a red cross at
// the collision, a marker at the least clearance, the wind arrow, scale bar, north arrow,
// legend. world is the map; options.popups are drawn over it (class "popup").
// The reactive planner's record, when there is one:
// - result.laser: each beam a faint line from origin to end (class "laser-beam", decimated to
//   options.max_laser_beams), each return a dot by what the aircraft took it for (class
//   "laser-hit obstacle" red, "laser-hit known" grey, "laser-hit below" light blue; misses and
//   dropouts no dot). Every obstacle return is drawn, however many. Beams do not widen the map.
// - result.decisions other than resume: every triangle side weighed (class "avoid-side", with
//   "crossed" faint, "untrackable" dashed), the side flown bold (class "avoid-side chosen") with
//   its tracking point r (class "track-point"), and where the aircraft decided (class
//   "decision avoid|switch|untrackable|blocked", labelled "avoid 19.0 s"); resume decisions a
//   marker (class "decision resume"). With more than 20 decisions the sides weighed are drawn
//   for the first few only, the sides flown for all, and only those first few are labelled.
// - telemetry flown while avoiding: drawn over the track in the avoidance colour (class
//   "track-avoiding").
// Nothing of these is drawn when they are empty. Never throws.
std::string render_ground_track_svg(const world::World& world, const sim::FlightResult& result,
                                    const std::vector<Vec3>& waypoints, const GroundTrackOptions& options = {});

struct AltitudeProfileOptions {
  double width_px = 1200.0;
  double height_px = 560.0;
  std::string title;
  std::size_t max_points = 5000;       // samples drawn along the track
  std::optional<FlightInfo> info;
  // Pop-up obstacles (not on the map that world is): their roofs (terrain at the centre plus
  // height_m) count as buildings under the track, drawn in the pop-up colour.
  std::vector<sim::PopupBox> popups;
};

// Altitude against distance flown along the ground track: the flown altitude, the commanded
// altitude, the terrain under the aircraft (filled) and the roofs of the buildings under the
// track (the highest roof whose footprint holds the aircraft's horizontal position), the
// collision and the least clearance marked, with axes, ticks, legend and title. Pop-ups'
// roofs (options.popups) are drawn as class "popup-roof", and the stretches flown while
// avoiding (TelemetrySample::avoiding) shaded as class "avoiding". Never throws.
std::string render_altitude_profile_svg(const world::World& world, const sim::FlightResult& result,
                                        const std::vector<Vec3>& waypoints,
                                        const AltitudeProfileOptions& options = {});

}  // namespace mavoid::io
