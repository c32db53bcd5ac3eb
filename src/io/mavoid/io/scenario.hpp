#pragma once
// Scenario files: everything one simulated flight needs (world, mission, planner, aircraft,
// autopilot, wind, sensors, simulation), as YAML, parsed and validated once at the edge into
// the plain structs of the layers below (docs/architecture.md, "Conventions"). Airframe files
// hold a aircraft::Airframe in the same way (airframes/aerosonde.yaml, airframes/zagi.yaml).
//
// A scenario file, every section optional except world and mission (defaults: the structs'):
//
//   name: paper-city                 description: free text       seed: 1   (the experiment's)
//   world:      exactly one source:
//     file: world.json               a world file (io/world_json.hpp), relative to this file
//     city: {street_width_m, building_width_m, mean_height_m, height_sd_m, blocks_per_side,
//            built_fraction, min_height_m, seed, headroom_m}      ({} is the paper's city)
//     dem: [tile1.tif, ...]          rasters (io/dem.hpp), and/or
//     buildings: footprints.osm      footprints (io/footprints.hpp)
//     origin: [lat_deg, lon_deg, alt_m]   dem_spacing_m   default_building_height_m
//   mission:    waypoints: [[N, E, ALT], ...]  (metres, altitude up; at least 2, flown as given)
//               or start: [N, E, ALT] and goal: [N, E, ALT]  (planned first)
//     mode: constant-altitude | constant-climb | constant-height   altitude_m  height_agl_m
//     turn_radius_m  kappa  clearance_m  max_turn_deg  max_climb_deg  max_descent_deg
//     start_heading_deg
//   planner:    step_m  goal_bias  max_iterations  time_limit_s  anytime  smooth  seed (= seed)
//   aircraft:   model: 6dof | guidance   airspeed_mps (default: AutopilotParams{}.airspeed_mps)
//     airframe: aerosonde (the default) | zagi | ultrastick25e | path/to/airframe.yaml
//               (built-in: aircraft::builtin_airframe; the Zagi has no rudder and cannot hold a
//               banked turn, docs/flight-simulation.md)
//     guidance: {alpha_airspeed_per_s, alpha_roll_per_s, altitude_b_h, altitude_b_hdot,
//                roll_limit_deg, max_climb_rate_mps, max_descent_rate_mps, min_airspeed_mps,
//                max_airspeed_mps}
//   autopilot:  roll_limit_deg  pitch_limit_deg  roll_error_max_deg  roll_damping
//     course_bandwidth_separation  course_damping  pitch_error_max_deg  pitch_damping
//     altitude_bandwidth_separation  altitude_damping  course_max_natural_freq_radps
//     altitude_max_natural_freq_radps  airspeed_natural_freq_radps  dutch_roll_damping_min
//     yaw_damper_washout_s  stall_margin_deg
//     airspeed_damping   follower: {course_inf_deg, k_line_per_m, k_orbit}
//   wind:       steady_ned_mps: [N, E, D]
//     gusts: off | light | moderate   (Dryden, Beard and McLain Table 4.1, aircraft::dryden_preset)
//          | {sigma_u_mps, sigma_v_mps, sigma_w_mps, length_u_m, length_v_m, length_w_m}
//   sensors:    gps_rate_hz  gps_sigma_ne_m  gps_sigma_d_m  gps_time_constant_s
//     gps_velocity_sigma_mps  gyro_sigma_deg_s  attitude_sigma_deg  pitot_sigma_pa
//     baro_sigma_pa  air_density_kgm3  rangefinder_sigma_m  rangefinder_max_m
//     perfect: true   (every sigma zero; cannot be combined with a sigma)
//   sim:        dt_s  max_time_s  telemetry_rate_hz  clearance_rate_hz  clearance_search_m
//     stop_on_collision  real_time
//   popups:     [{center_ne_m: [N, E], size_m: [WIDTH_N, WIDTH_E], height_m, id}, ...]
//               boxes the simulator knows and the map does not (sim::PopupBox; height above
//               the ground at the centre)
//   popups_on_path: [{fraction, size_m: [WIDTH_N, WIDTH_E], height_m}, ...]  boxes centred on
//               the mission's waypoint path at this fraction (0..1) of its length, once planned
//   laser:      enabled (true when the section is given)  rate_hz  range_m  fixed_forward
//     fixed_elevation_deg (the fixed beam's angle above the nose)
//     azimuth_limit_deg  elevation_min_deg  elevation_max_deg  range_sigma_m  dropout_probability
//   reactive:   enabled (true: avoid; false: scan only)  triangle_length_m  triangle_width_m
//     turn_radius_m (default: the mission's)  point_capacity  map_tolerance_m  map_clearance_m
//     (default: the mission's clearance_m)  below_margin_m
//     resume_margin_m   (flight::ReactiveParams; needs the laser)
//
// SI units; angles are in degrees in the file only (the *_deg names) and radians in the
// structs. Unknown keys are errors at every level, so that a misspelt name is caught.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/planning/rrt.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/aircraft/airframe.hpp"
#include "mavoid/world/city.hpp"

namespace mavoid::io {

using geometry::Vec3;

struct Scenario {
  std::string name;         // defaults to the file's name without its extension
  std::string description;
  std::string file;         // the label of the file it was read from
  std::uint64_t seed = 1;   // the experiment's seed (sim.seed; planner_seed defaults to it)

  // The world: exactly one of world_file, city, or dem_paths and/or buildings_file. Paths are
  // resolved against the scenario file's folder; whether they exist is checked when the world
  // is loaded, not here.
  enum class WorldKind { kFile, kCity, kImport };
  WorldKind world_kind = WorldKind::kCity;
  std::string world_file;
  std::optional<world::CityParams> city;
  std::vector<std::string> dem_paths;
  std::string buildings_file;
  std::optional<world::GeoOrigin> origin;
  double dem_spacing_m = 0.0;               // 0: the rasters' native spacing
  double default_building_height_m = 10.0;  // footprints without height or levels

  // The mission: waypoints flown as given (NED), or a start and goal (NED) to plan between.
  std::vector<Vec3> waypoints;
  std::optional<Vec3> start;
  std::optional<Vec3> goal;
  planning::FlightConstraints flight;

  planning::PlannerParams planner;          // planner.flight is a copy of flight
  double planner_time_limit_s = 1.0;
  std::uint64_t planner_seed = 1;

  // Aircraft, autopilot, wind, sensors and stepping; sim.seed is seed. The commanded airspeed
  // is sim.autopilot.airspeed_mps.
  sim::SimParams sim;
  // A built-in airframe's name ("aerosonde", the default, "zagi", "ultrastick25e";
  // aircraft::builtin_airframe) or the airframe file's path; sim.airframe holds its numbers.
  std::string airframe = "aerosonde";
  std::string gusts = "off";      // "off", "light", "moderate" or "custom"
  bool real_time = false;         // pace the flight by the wall clock (the caller's business)
  std::vector<sim::PopupBox> popups;  // in the truth, not in the map the mission is planned on
  // Pop-ups placed on the mission's path once it is known (planned or given): a box centred on
  // the waypoint path at this fraction of its horizontal length.
  struct PopupOnPath {
    double fraction = 0.5;
    double width_n_m = 20.0, width_e_m = 20.0, height_m = 50.0;
  };
  std::vector<PopupOnPath> popups_on_path;

  [[nodiscard]] bool needs_plan() const { return waypoints.empty(); }
};

struct ScenarioLoad {
  std::optional<Scenario> scenario;
  // Empty on success; otherwise one line naming the file and the field, e.g.
  //   "s.yaml: aircraft.airspeed_mps = 75 is out of range (0, 60]"
  //   "s.yaml: wind: unknown key 'stedy_ned_mps' (expected one of: steady_ned_mps, gusts)"
  //   "s.yaml:12: YAML syntax error: end of map flow not found (column 3)"
  std::string error;
  [[nodiscard]] bool ok() const { return scenario.has_value(); }
};

// Parses the text of a scenario file. file_label names the file in messages; relative paths
// in the file are resolved against base_dir (left as written when base_dir is empty). An
// airframe file named by aircraft.airframe is read here. Never throws.
ScenarioLoad parse_scenario(const std::string& yaml_text, const std::string& file_label,
                            const std::string& base_dir);
// Reads the file and parses it, relative paths taken from the file's folder. Never throws.
ScenarioLoad load_scenario(const std::string& path);

// Airframe files: name, source and every field of aircraft::Airframe under the struct's names,
// except the actuator limits, which are in degrees (elevator_limit_deg, aileron_limit_deg,
// rudder_limit_deg). Every number is required; validate(Airframe) is applied.
struct AirframeLoad {
  std::optional<aircraft::Airframe> airframe;
  std::string error;  // "<file>: <field>: <what is wrong>"
  [[nodiscard]] bool ok() const { return airframe.has_value(); }
};
AirframeLoad parse_airframe(const std::string& yaml_text, const std::string& file_label);
AirframeLoad load_airframe(const std::string& path);
// A built-in airframe by name (aircraft::builtin_airframe: aerosonde, zagi, ultrastick25e), else
// the airframe file at that path: what --airframe and aircraft.airframe take.
AirframeLoad builtin_or_file_airframe(const std::string& name_or_path);

// File-format names (stable: part of the formats).

}  // namespace mavoid::io
