#include "fly_command.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "udp_link.hpp"
#include "mavoid/link/vehicle_link.hpp"
#include "mavoid/aircraft/wind.hpp"
#include "mavoid/ground/flight_summary.hpp"
#include "mavoid/ground/mission.hpp"
#include "mavoid/ground/world_sources.hpp"
#include "mavoid/io/flight_records.hpp"
#include "mavoid/io/output_folder.hpp"
#include "mavoid/world/geodetic.hpp"
#include "mavoid/io/path_export.hpp"
#include "mavoid/io/scenario.hpp"
#include "mavoid/io/world_json.hpp"
#include "mavoid/report/flight_pictures.hpp"
#include "mavoid/report/plan_svg.hpp"
#include "mavoid/report/report_page.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/sim/tracking_trial.hpp"

namespace mavoid::apps {

namespace fs = std::filesystem;
using geometry::deg_to_rad;
using geometry::Vec2;
using geometry::Vec3;

namespace {

bool given(const CLI::App& cmd, const char* name) { return cmd.count(name) > 0; }

// Options given on the command line replace the scenario's values.
void apply_world_overrides(ground::WorldSources& w, const WorldOptions& cli, const CLI::App& cmd) {
  if (given(cmd, "--world") || given(cmd, "--dem") || given(cmd, "--buildings")) {
    w.world_file.clear();
    w.dem_files.clear();
    w.buildings_file.clear();
    w.world_file = cli.world_file;
    w.dem_files = cli.dem_files;
    w.buildings_file = cli.buildings_file;
  }
  if (given(cmd, "--origin")) w.origin = parse_origin(cli.origin);
  if (given(cmd, "--dem-spacing")) w.dem_spacing_m = cli.dem_spacing_m;
  if (given(cmd, "--default-building-height")) w.default_building_height_m = cli.default_building_height_m;
  world::CityParams& c = w.city;
  const world::CityParams& k = cli.city;
  if (given(cmd, "--street-width")) c.street_width_m = k.street_width_m;
  if (given(cmd, "--building-width")) c.building_width_m = k.building_width_m;
  if (given(cmd, "--blocks")) c.blocks_per_side = k.blocks_per_side;
  if (given(cmd, "--mean-height")) c.mean_height_m = k.mean_height_m;
  if (given(cmd, "--height-sd")) c.height_sd_m = k.height_sd_m;
  if (given(cmd, "--built-fraction")) c.built_fraction = k.built_fraction;
  if (given(cmd, "--city-seed")) c.seed = k.seed;
}

void apply_plan_overrides(io::Scenario& sc, const PlanOptions& o, const CLI::App& cmd) {
  planning::FlightConstraints& f = sc.flight;
  if (given(cmd, "--start")) sc.start = parse_point(o.start, "--start");
  if (given(cmd, "--goal")) sc.goal = parse_point(o.goal, "--goal");
  if (given(cmd, "--mode")) {
    f.mode = planning::altitude_mode_from_name(o.mode).value();  // the option took only a mode's name
  }
  if (given(cmd, "--turn-radius")) f.turn_radius_m = o.planner.flight.turn_radius_m;
  if (given(cmd, "--kappa")) f.kappa = o.planner.flight.kappa;
  if (o.max_turn_deg) f.max_turn_rad = deg_to_rad(*o.max_turn_deg);
  if (o.max_climb_deg) f.max_climb_rad = deg_to_rad(*o.max_climb_deg);
  if (o.max_descent_deg) f.max_descent_rad = deg_to_rad(*o.max_descent_deg);
  if (given(cmd, "--start-heading")) {
    if (!std::isfinite(*o.start_heading_deg)) throw BadInput{"--start-heading: expected a finite angle in degrees"};
    f.start_heading_rad = deg_to_rad(*o.start_heading_deg);
  }
  if (given(cmd, "--clearance")) f.clearance_m = o.planner.flight.clearance_m;
  if (given(cmd, "--altitude")) f.altitude_m = o.planner.flight.altitude_m;
  if (given(cmd, "--height-agl")) f.height_agl_m = o.planner.flight.height_agl_m;
  planning::PlannerParams& p = sc.planner;
  if (given(cmd, "--step")) p.step_m = o.planner.step_m;
  if (given(cmd, "--goal-bias")) p.goal_bias = o.planner.goal_bias;
  if (given(cmd, "--max-iterations")) p.max_iterations = o.planner.max_iterations;
  if (given(cmd, "--anytime")) p.anytime = o.planner.anytime;
  if (given(cmd, "--no-smooth")) p.smooth = false;
  if (given(cmd, "--time-limit")) sc.planner_time_limit_s = o.time_limit_s;
  if (given(cmd, "--seed")) {
    // One seed reproduces the whole experiment: the plan and the flight's wind and sensors.
    sc.seed = o.seed;
    sc.planner_seed = o.seed;
    sc.sim.seed = o.seed;
  }
  p.flight = f;
}

std::vector<Vec3> parse_waypoints(const std::string& text) {
  std::vector<Vec3> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ':')) out.push_back(parse_point(item, "--waypoints"));
  if (out.size() < 2) throw BadInput{fmt::format("--waypoints '{}': expected at least two N,E,ALT points separated by ':'", text)};
  return out;
}

void apply_sim_overrides(io::Scenario& sc, const FlyOptions& o, const CLI::App& cmd) {
  sim::SimParams& s = sc.sim;
  if (given(cmd, "--model")) s.model = o.model == "guidance" ? aircraft::ModelKind::kGuidance : aircraft::ModelKind::kSixDof;
  if (given(cmd, "--wind")) {
    const auto v = parse_numbers(o.wind, 3, 3);
    if (!v) throw BadInput{fmt::format("--wind '{}': expected N,E,D in m/s, three finite numbers", o.wind)};
    s.wind.steady_ned_mps = {(*v)[0], (*v)[1], (*v)[2]};
  }
  if (given(cmd, "--gusts")) {
    if (o.gusts == "off") {
      s.wind.gusts.enabled = false;
    } else {
      bool ok = false;
      const double alt = sc.flight.altitude_m > 0.0 ? sc.flight.altitude_m : 50.0;
      s.wind.gusts = aircraft::dryden_preset(o.gusts, alt, &ok);
      if (!ok) throw BadInput{fmt::format("--gusts '{}': expected light, moderate or off", o.gusts)};
    }
    sc.gusts = o.gusts;
  }
  if (given(cmd, "--airframe")) {
    const io::AirframeLoad a = io::builtin_or_file_airframe(o.airframe);
    if (!a.ok()) throw BadInput{"--airframe: " + a.error};
    s.airframe = *a.airframe;
    sc.airframe = o.airframe;
  }
  if (o.airspeed_mps) {
    s.autopilot.airspeed_mps = *o.airspeed_mps;
    // The range is the autopilot's own (flight::validate), said with the option's name.
    if (std::string why = validate(s.autopilot); !why.empty()) throw BadInput{"--airspeed: " + why};
  }
  if (o.max_time_s) {
    // 0 is the simulator's "not set"; given on the command line, it would be a default in disguise.
    if (!(*o.max_time_s > 0.0 && *o.max_time_s <= 1e6))
      throw BadInput{fmt::format("--max-time {} is out of range (0, 1e6] s (leave it out for 3 x the path at airspeed + 60 s)",
                                 *o.max_time_s)};
    s.max_time_s = *o.max_time_s;
  }
  if (o.telemetry_rate_hz) {
    if (!(*o.telemetry_rate_hz >= 1.0 / 60.0 && *o.telemetry_rate_hz <= 1000.0))
      throw BadInput{fmt::format("--telemetry-rate {} is out of range [1/60, 1000] Hz (a row at least every minute)",
                                 *o.telemetry_rate_hz)};
    s.telemetry_period_s = 1.0 / *o.telemetry_rate_hz;
  }
  if (o.real_time) sc.real_time = true;
  if (o.laser_hz || o.laser_range_m || o.laser_fixed_forward) {
    s.laser_enabled = true;
    s.laser.fixed_forward = o.laser_fixed_forward;
    if (o.laser_fixed_forward) s.laser.rate_hz = 10.0;
    if (o.laser_hz) s.laser.rate_hz = *o.laser_hz;
    if (o.laser_range_m) s.laser.reach.range_m = *o.laser_range_m;
    if (std::string why = validate(s.laser); !why.empty()) {
      const bool rate = why.find("rate_hz") != std::string::npos;
      throw BadInput{fmt::format("{}: {}", rate ? "--laser-hz" : "--laser-range", why)};
    }
  }
  for (const std::string& text : o.popups) {
    const auto v = parse_numbers(text, 5, 5);
    if (!v) throw BadInput{fmt::format("--popup '{}': expected N,E,WIDTH_N,WIDTH_E,HEIGHT in metres, five finite numbers", text)};
    sim::PopupBox b{{(*v)[0], (*v)[1]}, (*v)[2], (*v)[3], (*v)[4], ""};
    sc.popups.push_back(b);
    if (std::string why = sim::validate(std::vector<sim::PopupBox>{b}); !why.empty())
      throw BadInput{fmt::format("--popup '{}': {}", text, why.substr(why.find('.') + 1))};
  }
  for (const std::string& text : o.popups_on_path) {
    const auto v = parse_numbers(text, 4, 4);
    if (!v) throw BadInput{fmt::format("--popup-on-path '{}': expected FRACTION,WIDTH_N,WIDTH_E,HEIGHT, four finite numbers", text)};
    const io::Scenario::PopupOnPath b{(*v)[0], (*v)[1], (*v)[2], (*v)[3]};
    if (!(b.fraction >= 0.0 && b.fraction <= 1.0))
      throw BadInput{fmt::format("--popup-on-path '{}': FRACTION = {} is out of range [0, 1]", text, b.fraction)};
    if (std::string why = sim::validate(std::vector<sim::PopupBox>{{{0, 0}, b.width_n_m, b.width_e_m, b.height_m, ""}});
        !why.empty())
      throw BadInput{fmt::format("--popup-on-path '{}': {}", text, why.substr(why.find('.') + 1))};
    sc.popups_on_path.push_back(b);
  }
  flight::ReactiveParams& r = s.reactive;
  // The ranges are the reactive planner's own (flight::validate), said with the option's name. A
  // turn radius of 0 there means "the mission's"; given as an option it must be a radius.
  const auto reactive_option = [&](const char* name, const std::optional<double>& value, double* field) {
    if (!value) return;
    if (!(*value > 0.0)) throw BadInput{fmt::format("{} {} must be a positive length in metres", name, *value)};
    *field = *value;
    flight::ReactiveParams checked = r;
    if (checked.avoidance.turn_radius_m == 0.0) checked.avoidance.turn_radius_m = 1.0;  // the mission's, not known yet
    if (std::string why = validate(checked); !why.empty()) throw BadInput{fmt::format("{}: {}", name, why)};
  };
  reactive_option("--triangle-length", o.triangle_length_m, &r.avoidance.triangle_length_m);
  reactive_option("--triangle-width", o.triangle_width_m, &r.avoidance.triangle_width_m);
  reactive_option("--reactive-turn-radius", o.reactive_turn_radius_m, &r.avoidance.turn_radius_m);
  if (o.no_reactive) r.avoid = false;
  if (o.no_replan) r.replan.enabled = false;
  if (o.no_escape) r.escape = false;
  // Pop-ups and the reactive options fly with the laser: the paper's aircraft carries it.
  if (!sc.popups.empty() || !sc.popups_on_path.empty() || o.triangle_length_m || o.triangle_width_m || o.reactive_turn_radius_m) s.laser_enabled = true;
  if (s.model == aircraft::ModelKind::kSixDof &&
      !(s.autopilot.airspeed_mps >= s.airframe.min_airspeed_mps && s.autopilot.airspeed_mps <= s.airframe.max_airspeed_mps))
    throw BadInput{fmt::format("airspeed {} m/s is outside the envelope [{}, {}] m/s of airframe '{}'",
                               s.autopilot.airspeed_mps, s.airframe.min_airspeed_mps, s.airframe.max_airspeed_mps,
                               s.airframe.name)};
}

// Steps the simulation, paced by the wall clock when asked (the only clock in the flight).
// truth: the world flown in; map: the one planned in, which the aircraft carries.
// A flight that runs longer than a second of wall time shows its progress on a terminal.
sim::FlightResult run_simulation(const world::World& truth, const world::World& map, const sim::Mission& m,
                                 const sim::SimParams& p, bool real_time, bool quiet) {
  sim::Simulation simulation(truth, m, p, &map);
  if (!simulation.init().empty()) return simulation.take_result();
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const bool show = !quiet && ::isatty(STDERR_FILENO) != 0;
  auto next_report = t0 + std::chrono::seconds(1);
  bool reported = false;
  std::uint64_t steps = 0;
  while (simulation.step()) {
    if (real_time)
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(simulation.time_s())));
    if (show && (++steps & 1023U) == 0 && Clock::now() >= next_report) {
      std::cerr << fmt::format("\rmavoid fly: {:.0f} s of at most {:.0f} s flown", simulation.time_s(),
                               simulation.max_time_s())
                << std::flush;
      reported = true;
      next_report = Clock::now() + std::chrono::milliseconds(500);
    }
  }
  if (reported) std::cerr << "\n";
  return simulation.take_result();
}

// The flight live: the simulated aircraft on a MAVLink link (link::VehicleLink over UDP), the
// simulation stepped to keep up with the wall clock times `speed`, the link ticked and read
// every 5 ms between steps. It ends at the flight's end (after 5 s more on the link, for the
// last messages to reach the ground), or at duration_s of wall time.
sim::FlightResult run_live_simulation(const world::World& truth, const world::World& map, const sim::Mission& m,
                                      sim::SimParams p, const world::LocalFrame& frame, const LiveOptions& live,
                                      bool end_with_mission, bool quiet) {
  p.end_with_mission = end_with_mission;
  sim::Simulation simulation(truth, m, p, &map);
  if (!simulation.init().empty()) return simulation.take_result();
  std::string error;
  const UdpEndpoint endpoint = *parse_udp_endpoint(live.mavlink, error);
  std::optional<UdpLink> udp;
  try {
    udp.emplace(endpoint);
  } catch (const std::runtime_error& e) {
    throw BadInput{fmt::format("--mavlink {}", e.what())};
  }
  link::VehicleLinkParams lp;
  lp.system_id = static_cast<std::uint8_t>(live.system_id);
  lp.laser_range_m = std::min(p.laser.reach.range_m, 654.0);
  lp.home_ground_m = map.terrain().height_at(geometry::horizontal(m.waypoints.front()));
  if (std::string why = link::validate(lp); !why.empty()) throw BadInput{why};
  link::VehicleLink vehicle(simulation, frame, lp);
  link::FrameParser parser;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  if (!quiet)
    std::cerr << fmt::format("mavoid sim: vehicle {} on {}, {} x real time{}; Ctrl-C ends the flight and writes it "
                             "(twice: writes nothing)\n",
                             live.system_id, live.mavlink, live.speed,
                             live.duration_s ? fmt::format(", for {:.0f} s", *live.duration_s) : std::string());
  constexpr double kLingerS = 5.0;         // on the link after the flight's end
  constexpr std::size_t kDatagramBytes = 1024;
  constexpr auto kTick = std::chrono::milliseconds(5);
  std::optional<double> ended_s;
  // The pace: how much of the wall clock stepping takes, and how late a tick (the link read,
  // the simulation caught up, telemetry sent) ever ran against its 5 ms schedule.
  double stepping_s = 0.0, worst_late_s = 0.0;
  const double flown_from_s = simulation.time_s();
  std::uint64_t ticks_late = 0, ticks = 0;
  std::vector<std::uint8_t> datagram;
  datagram.reserve(kDatagramBytes + link::kMaxFrameBytes);
  // The first Ctrl-C ends the flight here and its record is written as for --duration.
  std::atomic<bool> interrupted{false};
  std::optional<io::InterruptHandOff> hand_off(std::in_place, interrupted);
  for (std::uint64_t tick = 1;; ++tick) {
    const double now_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (live.duration_s && now_s >= *live.duration_s) break;
    if (interrupted) break;
    const double late_s = now_s - std::chrono::duration<double>((tick - 1) * kTick).count();
    worst_late_s = std::max(worst_late_s, late_s);
    ++ticks;
    if (late_s > 0.02) ++ticks_late;
    udp->receive([&](std::span<const std::uint8_t> d) {
      parser.feed_datagram(d, [&](const link::Frame& f) { vehicle.receive(f, now_s); });
    });
    if (!simulation.done()) {
      // Catch up with the wall clock, but never for more than a second of simulated time at
      // once, so that the link is read and fed even when the CPU cannot keep up.
      const double until_s = std::min(now_s * live.speed, simulation.time_s() + 1.0);
      const auto stepping_from = Clock::now();
      while (!simulation.done() && simulation.time_s() < until_s) simulation.step();
      stepping_s += std::chrono::duration<double>(Clock::now() - stepping_from).count();
    } else if (!ended_s) {
      ended_s = now_s;
    } else if (now_s - *ended_s > kLingerS) {
      break;
    }
    vehicle.tick(now_s);
    for (const link::EncodedFrame& f : vehicle.outgoing()) {
      if (datagram.size() + f.size > kDatagramBytes) {
        udp->send(datagram);
        datagram.clear();
      }
      datagram.insert(datagram.end(), f.bytes.begin(), f.bytes.begin() + static_cast<std::ptrdiff_t>(f.size));
    }
    if (!datagram.empty()) udp->send(datagram);
    datagram.clear();
    vehicle.outgoing().clear();
    std::this_thread::sleep_until(t0 + tick * kTick);
  }
  hand_off.reset();  // a Ctrl-C from here on, while the flight is written, writes nothing
  simulation.stop(interrupted ? "interrupted" : live.duration_s ? "duration" : "stopped");
  if (!quiet) {
    const link::VehicleLinkCounts& c = vehicle.counts();
    std::cerr << fmt::format("mavoid sim: link: {} frames in ({} bad checksums, {} unknown), {} out ({} dropped); "
                             "{} commands ({} refused), {} missions loaded ({} refused)\n",
                             c.frames_in, parser.counts().bad_checksum, parser.counts().unknown_message, c.frames_out,
                             c.frames_dropped, c.commands, c.commands_refused, c.missions_loaded, c.missions_refused);
    const double flown_s = simulation.time_s() - flown_from_s;
    std::cerr << fmt::format("mavoid sim: pace: {:.1f} s flown at {} x real time; stepping took {:.1f} ms of the wall clock "
                             "({:.0f} x real time spare); {} of {} ticks more than 20 ms late, the latest {:.1f} ms\n",
                             flown_s, live.speed, 1000.0 * stepping_s, stepping_s > 0.0 ? flown_s / stepping_s : 0.0, ticks_late, ticks,
                             1000.0 * worst_late_s);
  }
  return simulation.take_result();
}

// The aircraft's tracking trial (sim::fly_tracking_trial) for a course this long.
sim::TrackingTrial run_tracking_trial(const io::Scenario& sc, const planning::FlightConstraints& flight, double course_m) {
  sim::TrackingTrialParams p;
  p.course_m = std::clamp(course_m, 500.0, 1.0e6);
  const sim::TrackingTrial t = sim::fly_tracking_trial(sc.sim, flight, p);
  if (t.status != sim::SimStatus::kOk) throw BadInput{t.message};
  return t;
}

}  // namespace

void add_fly_options(CLI::App& app, FlyOptions& o) {
  o.plan.out_dir = "out/fly";
  add_plan_options(app, o.plan);
  app.add_option("--scenario", o.scenario_file, "scenario file (YAML, scenarios/*.yaml); options given here override it");
  app.add_option("--waypoints", o.waypoints, "fly these waypoints instead of planning: N,E,ALT:N,E,ALT:... (m)");
  app.add_option("--path", o.path_file, "fly the path of a path.json written by mavoid plan, with the constraints it was planned under")
      ->excludes("--waypoints");
  app.add_option("--model", o.model, "aircraft model: the 6-DOF rigid body or the guidance model of eqs. 2-6")
      ->check(CLI::IsMember({"6dof", "guidance"}));
  app.add_option("--wind", o.wind, "steady wind N,E,D in m/s (the direction it blows towards)");
  app.add_option("--gusts", o.gusts, "Dryden gusts (Beard and McLain Table 4.1): light, moderate or off; "
                 "--gusts alone is light (default: the scenario's, else off)")
      ->expected(0, 1)->default_str("light");
  app.add_option("--airspeed", o.airspeed_mps, "commanded airspeed, m/s (default 20)");
  app.add_option("--airframe", o.airframe, "aerosonde, zagi, ultrastick25e, or an airframe file (airframes/*.yaml)");
  app.add_option("--max-time", o.max_time_s, "stop the flight after this many simulated seconds (default: 3 x the path at airspeed + 60 s)");
  app.add_option("--telemetry-rate", o.telemetry_rate_hz, "telemetry rows per simulated second (default 10)");
  app.add_option("--laser-hz", o.laser_hz, "fly with the laser ranger scanning at this rate (paper: 2-3 Hz; shots go to events.jsonl)");
  app.add_option("--laser-range", o.laser_range_m, "the laser's range limit, m (default 400)");
  app.add_flag("--laser-fixed", o.laser_fixed_forward, "the laser fixed forward, as on the hardware (10 Hz unless --laser-hz)");
  app.add_option("--popup", o.popups, "a pop-up obstacle the map does not hold: a box N,E,WIDTH_N,WIDTH_E,HEIGHT (m, "
                 "centred at N,E, HEIGHT above the ground); repeatable; turns the laser on")
      ->allow_extra_args(false);
  app.add_option("--popup-on-path", o.popups_on_path,
                 "a pop-up box FRACTION,WIDTH_N,WIDTH_E,HEIGHT centred on the mission's path at this fraction of its "
                 "length (once planned); repeatable")
      ->allow_extra_args(false);
  app.add_option("--triangle-length", o.triangle_length_m, "the reactive planner's triangle_length, m (default 90; paper §IV.B)");
  app.add_option("--triangle-width", o.triangle_width_m, "the reactive planner's triangle_width, m (default 35; Fig. 12 used 55)");
  app.add_option("--reactive-turn-radius", o.reactive_turn_radius_m,
                 "r_t, the turn radius the reactive planner assumes, m (default: the mission's)");
  app.add_flag("--as-asked", o.as_asked,
               "when planning, keep --turn-radius and --clearance even when the aircraft cannot hold them in this wind "
               "(default: plan with the radius it holds and the clearance its tracking trial needs, and say so)");
  app.add_flag("--no-reactive", o.no_reactive, "fly the same run blind: the laser scans and records, the aircraft never turns away");
  app.add_flag("--no-replan", o.no_replan, "never replan in flight round the obstacles the laser found");
  app.add_flag("--no-escape", o.no_escape,
               "no last resort: with no side clear of the map and no replan, fly the least bad side (with --no-replan: "
               "the paper's reactive planner alone)");
  app.add_flag("--real-time", o.real_time, "pace the simulation by the wall clock instead of running as fast as possible");
}

namespace {

// mavoid fly (live null) and mavoid sim: one flow, the flight batch or live.
int run_flight(const FlyOptions& o, const CLI::App& cmd, const LiveOptions* live) {
  const std::string who = live ? "mavoid sim" : "mavoid fly";
  return run_command(live ? "sim" : "fly", [&]() -> int {
    // The scenario: a file, or the paper's city planned corner to corner.
    io::Scenario sc;
    if (!o.scenario_file.empty()) {
      io::ScenarioLoad load = io::load_scenario(o.scenario_file);
      if (!load.ok()) throw BadInput{load.error};
      sc = std::move(*load.scenario);
    } else {
      sc.name = "default";
      sc.world_kind = io::Scenario::WorldKind::kCity;
      sc.city = world::CityParams{};
      sc.flight.altitude_m = 50.0;
      sc.planner.max_iterations = o.plan.planner.max_iterations;
    }
    ground::WorldSources world_options = ground::world_sources_of(sc);
    apply_world_overrides(world_options, o.plan.world, cmd);
    if (!world_options.world_file.empty() || !world_options.dem_files.empty() || !world_options.buildings_file.empty())
      for (const char* name : kCityOptions)
        if (given(cmd, name))
          throw BadInput{fmt::format("{} shapes a generated city, and this run's world is read from {}", name,
                                     !world_options.world_file.empty() ? world_options.world_file
                                     : !world_options.dem_files.empty() ? world_options.dem_files.front()
                                                                        : world_options.buildings_file)};
    apply_plan_overrides(sc, o.plan, cmd);
    apply_sim_overrides(sc, o, cmd);
    if (sc.sim.model == aircraft::ModelKind::kGuidance && given(cmd, "--airframe") && given(cmd, "--model"))
      throw BadInput{"--airframe is not used by --model guidance (aircraft.guidance sets its responses); "
                     "give one or the other"};
    if (!o.waypoints.empty()) {
      sc.waypoints = parse_waypoints(o.waypoints);
      if (!given(cmd, "--mode")) {
        // Waypoints at different altitudes are a climbing path unless a mode says otherwise.
        bool level = true;
        for (const Vec3& p : sc.waypoints) level = level && p.z() == sc.waypoints.front().z();
        sc.flight.mode = level ? planning::AltitudeMode::kConstantAltitude : planning::AltitudeMode::kConstantClimb;
      }
      if (!given(cmd, "--altitude")) sc.flight.altitude_m = 0.0;   // the waypoints' own
      if (!given(cmd, "--height-agl")) sc.flight.height_agl_m = 0.0;
    }
    if (!o.path_file.empty()) {
      const io::PathRead path = io::read_path_json(o.path_file);
      if (!path.ok()) throw BadInput{"--path " + path.error};
      sc.waypoints = path.waypoints;
      sc.flight = path.flight;  // fly the corners the planner checked
    }
    if (std::string why = planning::validate(sc.planner); !why.empty()) throw BadInput{why};
    check_time_limit(sc.planner_time_limit_s);
    if (std::string why = sim::validate(sc.sim); !why.empty()) throw BadInput{why};

    ground::LoadedWorld lw = ground::load_world(world_options);
    if (!lw.error.empty()) throw BadInput{lw.error};
    check_planning_grid(lw, sc.flight.mode);
    const world::World& w = *lw.world;
    if (!o.plan.quiet)
      for (const std::string& n : lw.notes) std::cerr << who << ": note: " << n << "\n";
    if (sc.sim.model == aircraft::ModelKind::kGuidance && given(cmd, "--airframe") && !o.plan.quiet)
      std::cerr << who << ": note: --airframe is not used by the guidance model (aircraft.guidance sets its responses)\n";
    if (sc.sim.model == aircraft::ModelKind::kSixDof && sc.sim.airframe.name == "zagi" && !o.plan.quiet)
      std::cerr << who << ": note: the Zagi as published has almost no directional stability and no rudder;"
                   " it cannot hold a banked turn; ultrastick25e is the small airframe that can (docs/flight-simulation.md)\n";

    std::vector<std::string> inputs = lw.inputs;
    for (const std::string& f : {o.scenario_file, o.path_file}) inputs.push_back(f);
    if (!aircraft::builtin_airframe(sc.airframe)) inputs.push_back(sc.airframe);
    OutputFolder out(o.plan.out_dir, inputs, o.plan.force);
    out.write("world.json", io::world_to_json(w, lw.generator));
    const world::GeoOrigin origin = w.origin() ? *w.origin() : ground::kDefaultOrigin;
    const world::LocalFrame frame(origin);

    // The mission: given waypoints, or a plan from start to goal.
    sim::Mission mission;
    mission.flight = sc.flight;
    std::optional<planning::PlanResult> plan;
    std::optional<double> turn_radius_asked_m, clearance_asked_m;
    std::optional<sim::TrackingTrial> trial;
    if (!sc.waypoints.empty()) {
      mission = ground::given_mission(sc.waypoints, sc.flight, w.terrain());
      const ground::GivenPathCheck check = ground::check_given_path(lw.planning_world(), mission);
      if (!check.cannot_fly.empty()) throw BadInput{fmt::format("the path cannot be flown: {}", check.cannot_fly)};
      if (!check.breaks_rules.empty() && !o.plan.quiet)
        std::cerr << who << ": note: the given path breaks the planner's rules here (flying it anyway): " << check.breaks_rules
                  << "\n";
    } else {
      const ground::Endpoints ends = ground::plan_endpoints(sc, lw.generator);
      if (!ends.error.empty()) throw BadInput{ends.error};
      const Vec3& start = ends.start;
      const Vec3& goal = ends.goal;
      // Plan for the aircraft that flies it: at least the turn radius it holds in this wind, and
      // a clearance that covers the errors its tracking trial measures.
      planning::FlightConstraints& f = sc.planner.flight;
      const double asked_radius_m = f.turn_radius_m, asked_clearance_m = f.clearance_m;
      const sim::AircraftPlanning fit = sim::plan_for_aircraft(
          sc.sim, f, (geometry::horizontal(goal) - geometry::horizontal(start)).norm(), geometry::altitude_of(start),
          geometry::altitude_of(start) - w.terrain().height_at(geometry::horizontal(start)), o.as_asked);
      if (fit.holds_no_turn && !o.as_asked)
        throw BadInput{fmt::format("the {} holds no banked turn at {:.0f} m/s short of its stall stop (angle of attack "
                                   "{:.1f} deg): fly it faster, or --as-asked plans with --turn-radius anyway",
                                   sc.sim.airframe.name, sc.sim.autopilot.airspeed_mps,
                                   geometry::rad_to_deg(sc.sim.airframe.alpha0_rad - sc.sim.autopilot.stall_margin_rad))};
      if (fit.status != sim::SimStatus::kOk) throw BadInput{fit.message};
      trial = fit.trial;
      f = fit.flight;
      if (fit.radius_raised && !o.plan.quiet)
        std::cerr << who << fmt::format(": note: planning with a {:.0f} m turn radius, the tightest the aircraft holds "
                                 "downwind in this wind (asked {:.0f} m; --as-asked plans with it)\n",
                                 f.turn_radius_m, asked_radius_m);
      if (fit.clearance_raised && !o.plan.quiet)
        std::cerr << who << fmt::format(": note: planning with a {:.1f} m clearance: in its tracking trial the aircraft "
                                 "strayed up to {:.1f} m from the path and {:.1f} m from the altitude (asked {:.1f} m; "
                                 "--as-asked plans with it)\n",
                                 f.clearance_m, trial->max_cross_track_m, trial->max_altitude_error_m, asked_clearance_m);
      turn_radius_asked_m = asked_radius_m;
      clearance_asked_m = asked_clearance_m;
      const TimedPlan timed = plan_within(lw.planning_world(), start, goal, sc.planner, sc.planner_seed, sc.planner_time_limit_s);
      plan = timed.result;
      nlohmann::json extra;
      extra["planning_time_s"] = timed.planning_s;
      extra["seed"] = sc.planner_seed;
      extra["scenario"] = sc.name;
      out.write("path.json", io::path_json(*plan, sc.planner, extra));
      report::SvgOptions svg;
      svg.title = fmt::format("{}: plan {}", who, planning::to_string(plan->status));
      out.write("plan.svg", report::render_plan_svg(w, *plan, plan->flight, svg));
      if (!plan->found()) {
        const bool written = out.commit(io::RunOutcome::kFailed);
        std::cout << fmt::format("{}: {}\nno flight: nothing to fly\n", planning::to_string(plan->status), plan->message);
        if (f.turn_radius_m > asked_radius_m || f.clearance_m > asked_clearance_m)
          std::cout << fmt::format("(planned for the aircraft with a {:.0f} m turn radius and a {:.1f} m clearance, asked {:.0f} m "
                                   "and {:.1f} m: a wider street, a larger --max-iterations or --time-limit, or --as-asked "
                                   "to fly what it cannot hold)\n",
                                   f.turn_radius_m, f.clearance_m, asked_radius_m, asked_clearance_m);
        if (!written)
          std::cout << "kept the earlier output in " << out.target().string() << " as it was: a failed run replaces none\n";
        return plan->status == planning::PlanStatus::kInvalidParameters ? 2 : 1;
      }
      mission.waypoints = plan->waypoints;
      mission.flight = plan->flight;  // the altitude and height targets the planner resolved
    }
    // Before take-off: where the plan asks more than this aircraft can do.
    if (!trial) trial = run_tracking_trial(sc, mission.flight, planning::path_length_m(mission.waypoints));
    const std::vector<std::string> beyond = ground::plan_beyond_aircraft(sc.sim, mission, w, *trial);
    if (!o.plan.quiet)
      for (const std::string& b : beyond) std::cerr << who << ": warning: " << b << "\n";
    {
      const io::MissionFiles files = io::mission_files(mission.waypoints, mission.flight, w.terrain(), frame);
      out.write("path.plan", files.plan);
      if (!files.plan_amsl.empty()) out.write("path-amsl.plan", files.plan_amsl);
    }

    const auto wall0 = std::chrono::steady_clock::now();
    for (const sim::PopupBox& b : ground::popups_on_path(mission.waypoints, sc.popups_on_path)) sc.popups.push_back(b);
    const world::World truth = sc.popups.empty() ? w : sim::with_popups(w, sc.popups);
    const sim::FlightResult result =
        live ? run_live_simulation(truth, w, mission, sc.sim, frame, *live, live->end_with_mission, o.plan.quiet)
             : run_simulation(truth, w, mission, sc.sim, sc.real_time, o.plan.quiet);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (result.status != sim::SimStatus::kOk) throw BadInput{result.message};

    io::FlightInfo info = io::flight_info(sc, mission.waypoints);
    ground::FlightSetup setup;
    setup.wall_time_s = wall_s;
    setup.plan_beyond_aircraft = beyond;
    setup.flight = mission.flight;
    setup.turn_radius_asked_m = turn_radius_asked_m;
    setup.clearance_asked_m = clearance_asked_m;
    setup.trial = *trial;
    setup.popups = sc.popups;
    const nlohmann::json summary = ground::flight_summary_json(result, info, sc.sim, setup);
    out.write("telemetry.csv", io::telemetry_csv(result));
    out.write("events.jsonl", io::events_jsonl(result));
    out.write("summary.json", summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    report::GroundTrackOptions track;
    track.title = fmt::format("{}: {}", who, sc.name);
    if (mission.flight.mode == planning::AltitudeMode::kConstantAltitude) {
      track.flight_altitude_m = geometry::altitude_of(mission.waypoints.front());
      track.clearance_m = mission.flight.clearance_m;
    }
    track.info = info;
    track.popups = sc.popups;
    out.write("ground_track.svg", report::render_ground_track_svg(w, result, mission.waypoints, track));
    report::AltitudeProfileOptions profile;
    profile.title = fmt::format("{}: {} (altitude)", who, sc.name);
    profile.info = info;
    profile.popups = sc.popups;
    out.write("altitude_profile.svg", report::render_altitude_profile_svg(w, result, mission.waypoints, profile));
    report::ReportPage page;
    page.title = fmt::format("{}: {}", who, sc.name);
    page.pictures = {"ground_track.svg", "altitude_profile.svg", plan ? "plan.svg" : ""};
    page.data_files = {"summary.json", "telemetry.csv", "events.jsonl", "path.plan", "world.json"};
    if (plan) page.data_files.push_back("path.json");
    out.write("report.html", report::report_html(summary, page));
    out.commit();

    if (!o.plan.quiet) {
      const sim::FlightSummary& s = result.summary;
      std::cout << fmt::format("flew {} waypoints with the {} model: {}, {:.1f} s, {:.0f} m; min clearance {:.1f} m, max cross-track {:.1f} m{}\n",
                               mission.waypoints.size(), to_string(sc.sim.model), s.end_reason, s.flight_time_s,
                               s.distance_flown_m, s.min_clearance_m, s.max_cross_track_m,
                               s.collision ? fmt::format("; COLLISION with {} at t = {:.1f} s", s.collision->obstacle, s.collision->t_s) : "");
      if (!s.tracking_held) {
        std::string what;
        for (const std::string& e : s.tracking_exceeded) what += (what.empty() ? "" : "; ") + e;
        std::cout << "tracking: NOT HELD: " << what << "\n";
      }
      if (sc.sim.laser_enabled)
        std::cout << fmt::format("laser: {} shots, {} on unmapped obstacles; reactive planner {}: {} avoidance(s), {} resumed{}; "
                                 "{} replan(s) in flight{}\n",
                                 s.laser_shots, s.obstacle_returns, sc.sim.reactive.avoid ? "on" : "off (--no-reactive)",
                                 s.avoidances, s.resumes,
                                 s.untrackable ? fmt::format(", {} begun on a side not trackable in time", s.untrackable) : "",
                                 s.replans, sc.sim.reactive.replan.enabled ? fmt::format(" ({} found none)", s.replans_failed)
                                                                           : std::string(" (off: --no-replan)"))
                << (s.escapes + s.climbs ? fmt::format("last resort taken {} time(s): no side clear of the map and no replan{}\n",
                                                       s.escapes + s.climbs,
                                                       s.climbs ? fmt::format(" ({} a climb: {} over the map's buildings, {} over a "
                                                                              "pop-up the probe found low enough)",
                                                                              s.climbs, s.climbs - s.climbs_over_popups,
                                                                              s.climbs_over_popups)
                                                                : std::string())
                                         : std::string());
      std::cout << "wrote " << out.target().string()
                << "/{world.json," << (plan ? "path.json,plan.svg," : "")
                << (mission.flight.mode == planning::AltitudeMode::kConstantHeight ? "path.plan,path-amsl.plan," : "path.plan,")
                << "telemetry.csv,events.jsonl,summary.json,ground_track.svg,altitude_profile.svg,report.html,manifest.json}\n";
    }
    return 0;
  });
}

}  // namespace

int run_fly(const FlyOptions& o, const CLI::App& cmd) { return run_flight(o, cmd, nullptr); }

int run_sim(const SimOptions& o, const CLI::App& cmd) {
  std::string error;
  if (!parse_udp_endpoint(o.live.mavlink, error)) {
    std::cerr << "mavoid sim: --mavlink " << error << "\n";
    return 2;
  }
  if (o.fly.real_time) {
    std::cerr << "mavoid sim: --real-time: a live flight is always paced by the wall clock (--speed sets how fast)\n";
    return 2;
  }
  return run_flight(o.fly, cmd, &o.live);
}

void add_sim_options(CLI::App& app, SimOptions& o) {
  add_fly_options(app, o.fly);
  o.fly.plan.out_dir = "out/sim";
  app.add_option("--mavlink", o.live.mavlink,
                 "the MAVLink endpoint: udpout:HOST:PORT sends to a ground station listening there (QGroundControl: "
                 "udpout:127.0.0.1:14550), udpin:HOST:PORT listens for one")
      ->capture_default_str();
  app.add_option("--speed", o.live.speed, "simulated seconds per wall-clock second")
      ->check(CLI::Range(0.01, 1000.0))->capture_default_str();
  app.add_option("--duration", o.live.duration_s, "stop after this many wall-clock seconds (default: at the flight's end)")
      ->check(CLI::Range(0.1, 1e6));
  app.add_option("--sysid", o.live.system_id, "the vehicle's MAVLink system id")->check(CLI::Range(1, 254))->capture_default_str();
  app.add_flag("--end-with-mission", o.live.end_with_mission,
               "end the flight when the mission is flown (default: circle past its end until stopped, commanded or "
               "--max-time)");
}

}  // namespace mavoid::apps
