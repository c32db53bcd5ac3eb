#pragma once
// `mavoid cockpit`: the Virtual Cockpit of paper §II as a ground station in the browser. It
// holds the world map, runs the a priori planner for the page, talks MAVLink 2 to a vehicle
// (mavoid sim, ArduPlane, PX4: standard messages with any, mavoid's dialect with a vehicle that
// announces it), records every frame of the link as a .tlog (or replays one), and serves its
// page and the live data on HTTP (server-sent events), on loopback unless told otherwise.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "plan_command.hpp"

namespace mavoid::apps {

struct CockpitOptions {
  WorldOptions world;
  std::string scenario_file;                        // --scenario: the world and flight constraints of a scenario
  std::string mavlink = "udpin:127.0.0.1:14550";    // --mavlink
  std::string http = "127.0.0.1:8080";              // --http HOST:PORT
  std::string tlog = "out/cockpit/link.tlog";       // --tlog: where the link is recorded ("" for none)
  std::string replay;                               // --replay FILE.tlog: show a recorded link instead
  std::string assets;                               // --assets: the page's folder (default: beside the program)
  std::optional<double> duration_s;                 // --duration: wall-clock seconds, then stop
  std::optional<double> turn_radius_m, altitude_m, clearance_m;  // the plans made for the page
  std::size_t max_iterations = 20000;
  std::uint64_t seed = 1;
  bool quiet = false;
};

void add_cockpit_options(CLI::App& app, CockpitOptions& o);
// Exit codes: 0 after Ctrl-C or --duration (the .tlog closed and in place); 2 bad input (options,
// files, an address in use), with a message naming what.
int run_cockpit(const CockpitOptions& o, const CLI::App& cmd);

}  // namespace mavoid::apps
