#pragma once
// `mavoid fly`: the simulator of paper §II and §VI.A from the command line. A scenario file,
// or the world and planning options of `mavoid plan`, or waypoints given directly; the flight
// goes to an output folder as telemetry, events, a summary and pictures.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "plan_command.hpp"

namespace mavoid::apps {

struct FlyOptions {
  PlanOptions plan;              // world and planner options, with the same spellings
  std::string scenario_file;     // --scenario
  std::string waypoints;         // --waypoints N,E,ALT:N,E,ALT:...
  std::string path_file;         // --path path.json (as mavoid plan writes it)
  std::string model;             // --model 6dof|guidance
  std::string wind;              // --wind N,E,D (m/s)
  std::string gusts;             // --gusts [light|moderate|off]
  std::optional<double> airspeed_mps;
  std::string airframe;          // --airframe aerosonde|zagi|ultrastick25e|FILE
  std::optional<double> max_time_s;
  std::optional<double> telemetry_rate_hz;
  bool real_time = false;
  std::optional<double> laser_hz;       // --laser-hz: turns the laser ranger on (§IV.A)
  std::optional<double> laser_range_m;  // --laser-range
  bool laser_fixed_forward = false;     // --laser-fixed: the hardware's fixed-forward mode
  std::vector<std::string> popups;      // --popup N,E,WIDTH_N,WIDTH_E,HEIGHT (repeatable)
  std::vector<std::string> popups_on_path;  // --popup-on-path FRACTION,WIDTH_N,WIDTH_E,HEIGHT
  std::optional<double> triangle_length_m;  // --triangle-length (§IV.B)
  std::optional<double> triangle_width_m;   // --triangle-width
  std::optional<double> reactive_turn_radius_m;  // --reactive-turn-radius (r_t)
  bool no_reactive = false;             // --no-reactive: scan, but never leave the path
  bool no_replan = false;               // --no-replan: no replanning in flight
  bool no_escape = false;               // --no-escape: no last resort (ReactiveParams::escape)
  bool as_asked = false;                // --as-asked: plan with the turn radius and clearance asked even when the aircraft cannot hold them
};

void add_fly_options(CLI::App& app, FlyOptions& o);

// `mavoid sim`: the same flight, live: the simulated aircraft as a MAVLink vehicle on UDP,
// paced by the wall clock (times --speed), commanded by whatever ground station is on the
// link (QGroundControl, mavoid cockpit, a script); the flight's records go to --out at its end.
struct LiveOptions {
  std::string mavlink = "udpout:127.0.0.1:14550";  // --mavlink, as MAVProxy spells endpoints
  double speed = 1.0;                              // --speed: simulated seconds per wall second
  std::optional<double> duration_s;                // --duration: wall-clock seconds, then stop
  int system_id = 1;                               // --sysid
  bool end_with_mission = false;                   // --end-with-mission
};
struct SimOptions {
  FlyOptions fly;
  LiveOptions live;
};
void add_sim_options(CLI::App& app, SimOptions& o);

// Exit codes: 0 the flight ran (its outcome, collision or not, is in summary.json); 1 no path
// was found to fly; 2 bad input (options or files), or an aircraft that cannot be trimmed.
// cmd is the parsed subcommand: options given on the command line override the scenario's.
int run_fly(const FlyOptions& o, const CLI::App& cmd);
// Exit codes as run_fly's; the flight ends at a collision, --max-time, --duration, or 5 s
// after a mission flown with --end-with-mission. Ctrl-C stops it and writes nothing.
int run_sim(const SimOptions& o, const CLI::App& cmd);

}  // namespace mavoid::apps
