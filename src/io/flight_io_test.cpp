// Scenario and airframe files, flight reports and flight pictures. FlightResults are built by
// hand here: nothing depends on how the simulator flies.
#include <gtest/gtest.h>

#include "test_temp_dir.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "mavoid/fixtures/text.hpp"
#include "mavoid/fixtures/hand_made.hpp"
#include "mavoid/io/flight_records.hpp"
#include "mavoid/io/scenario.hpp"
#include "mavoid/planning/kappa.hpp"
#include "mavoid/world/city.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace mavoid;
using fixtures::contains;
using geometry::deg_to_rad;
using geometry::Vec2;
using geometry::Vec3;

const fs::path kSource = MAVOID_SOURCE_DIR;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

io::ScenarioLoad parse(const std::string& text) { return io::parse_scenario(text, "test.yaml", "/base/dir"); }

// The error of a text that must not parse.
std::string error_of(const std::string& text) {
  const io::ScenarioLoad r = parse(text);
  EXPECT_FALSE(r.ok()) << "parsed, but should not have:\n" << text;
  return r.error;
}

const std::string kMinimal =
    "world:\n"
    "  city: {}\n"
    "mission:\n"
    "  waypoints: [[0, 0, 50], [400, 0, 50]]\n";

using io::testing::TempDir;
using fixtures::hand_flight;
using fixtures::sample;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool starts(const std::string& text, const std::string& what) { return text.rfind(what, 0) == 0; }

// ------------------------------------------------------------------------------ scenarios

TEST(Scenario, EverySectionReadsBack) {
  const std::string text = R"(
name: everything
description: every section and field
seed: 42
world:
  city: {street_width_m: 25, building_width_m: 40, mean_height_m: 55, height_sd_m: 20, blocks_per_side: 4,
         built_fraction: 0.5, min_height_m: 4, seed: 9, headroom_m: 120}
  origin: [40.25, -111.65, 1400]
mission:
  start: [10, 20, 50]
  goal: [300, 310, 60]
  mode: constant-climb
  altitude_m: 55
  height_agl_m: 30
  turn_radius_m: 40
  kappa: 0.5
  clearance_m: 7
  max_turn_deg: 100
  max_climb_deg: 12
  max_descent_deg: 10
  start_heading_deg: 90
planner:
  step_m: 70
  goal_bias: 0.1
  max_iterations: 5000
  time_limit_s: 2.5
  anytime: true
  smooth: false
  seed: 7
aircraft:
  model: guidance
  airframe: zagi
  airspeed_mps: 15
  guidance: {alpha_airspeed_per_s: 2, alpha_roll_per_s: 4, altitude_b_h: 0.5, altitude_b_hdot: 1.2, roll_limit_deg: 40,
             max_climb_rate_mps: 4, max_descent_rate_mps: 5, min_airspeed_mps: 8, max_airspeed_mps: 22}
autopilot:
  roll_limit_deg: 35
  pitch_limit_deg: 15
  roll_error_max_deg: 25
  roll_damping: 0.8
  course_bandwidth_separation: 9
  course_damping: 1.1
  pitch_error_max_deg: 12
  pitch_damping: 0.6
  altitude_bandwidth_separation: 11
  altitude_damping: 0.9
  course_max_natural_freq_radps: 0.7
  altitude_max_natural_freq_radps: 0.6
  dutch_roll_damping_min: 0.5
  yaw_damper_washout_s: 2
  stall_margin_deg: 4
  airspeed_natural_freq_radps: 1.5
  airspeed_damping: 0.95
  follower: {course_inf_deg: 50, k_line_per_m: 0.03, k_orbit: 2.5}
wind:
  steady_ned_mps: [1, 2, 0.5]
  gusts: {sigma_u_mps: 1.5, sigma_v_mps: 1.4, sigma_w_mps: 0.9, length_u_m: 250, length_v_m: 240, length_w_m: 60}
sensors:
  gps_rate_hz: 10
  gps_sigma_ne_m: 0.3
  gps_sigma_d_m: 0.5
  gps_time_constant_s: 900
  gps_velocity_sigma_mps: 0.1
  gyro_sigma_deg_s: 0.2
  attitude_sigma_deg: 0.3
  pitot_sigma_pa: 3
  baro_sigma_pa: 12
  air_density_kgm3: 1.2
  rangefinder_sigma_m: 0.2
  rangefinder_max_m: 120
sim:
  dt_s: 0.005
  max_time_s: 300
  telemetry_rate_hz: 20
  clearance_rate_hz: 5
  clearance_search_m: 80
  stop_on_collision: false
  real_time: true
)";
  const io::ScenarioLoad r = parse(text);
  ASSERT_TRUE(r.ok()) << r.error;
  const io::Scenario& s = *r.scenario;
  EXPECT_EQ(s.name, "everything");
  EXPECT_EQ(s.description, "every section and field");
  EXPECT_EQ(s.file, "test.yaml");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.sim.seed, 42u);

  ASSERT_EQ(s.world_kind, io::Scenario::WorldKind::kCity);
  ASSERT_TRUE(s.city.has_value());
  EXPECT_EQ(s.city->street_width_m, 25.0);
  EXPECT_EQ(s.city->building_width_m, 40.0);
  EXPECT_EQ(s.city->mean_height_m, 55.0);
  EXPECT_EQ(s.city->height_sd_m, 20.0);
  EXPECT_EQ(s.city->blocks_per_side, 4);
  EXPECT_EQ(s.city->built_fraction, 0.5);
  EXPECT_EQ(s.city->min_height_m, 4.0);
  EXPECT_EQ(s.city->seed, 9u);
  EXPECT_EQ(s.city->headroom_m, 120.0);
  ASSERT_TRUE(s.origin.has_value());
  EXPECT_EQ(s.origin->lat_deg, 40.25);
  EXPECT_EQ(s.origin->lon_deg, -111.65);
  EXPECT_EQ(s.origin->alt_m, 1400.0);

  EXPECT_TRUE(s.needs_plan());
  EXPECT_TRUE(s.waypoints.empty());
  ASSERT_TRUE(s.start && s.goal);
  EXPECT_EQ(*s.start, Vec3(10, 20, -50));  // NED: z = -altitude
  EXPECT_EQ(*s.goal, Vec3(300, 310, -60));
  const planning::FlightConstraints& f = s.flight;
  EXPECT_EQ(f.mode, planning::AltitudeMode::kConstantClimb);
  EXPECT_EQ(f.altitude_m, 55.0);
  EXPECT_EQ(f.height_agl_m, 30.0);
  EXPECT_EQ(f.turn_radius_m, 40.0);
  EXPECT_EQ(f.kappa, 0.5);
  EXPECT_EQ(f.clearance_m, 7.0);
  EXPECT_DOUBLE_EQ(f.max_turn_rad, deg_to_rad(100));
  EXPECT_DOUBLE_EQ(f.max_climb_rad, deg_to_rad(12));
  EXPECT_DOUBLE_EQ(f.max_descent_rad, deg_to_rad(10));
  EXPECT_DOUBLE_EQ(f.start_heading_rad, deg_to_rad(90));

  EXPECT_EQ(s.planner.flight.turn_radius_m, 40.0);  // the flight is copied into the planner
  EXPECT_EQ(s.planner.flight.mode, planning::AltitudeMode::kConstantClimb);
  EXPECT_EQ(s.planner.step_m, 70.0);
  EXPECT_EQ(s.planner.goal_bias, 0.1);
  EXPECT_EQ(s.planner.max_iterations, 5000u);
  EXPECT_TRUE(s.planner.anytime);
  EXPECT_FALSE(s.planner.smooth);
  EXPECT_EQ(s.planner_time_limit_s, 2.5);
  EXPECT_EQ(s.planner_seed, 7u);

  EXPECT_EQ(s.sim.model, aircraft::ModelKind::kGuidance);
  EXPECT_EQ(s.airframe, "zagi");
  EXPECT_EQ(s.sim.airframe.name, "zagi");
  EXPECT_EQ(s.sim.autopilot.airspeed_mps, 15.0);
  const aircraft::GuidanceParams& g = s.sim.guidance;
  EXPECT_EQ(g.alpha_airspeed_per_s, 2.0);
  EXPECT_EQ(g.alpha_roll_per_s, 4.0);
  EXPECT_EQ(g.altitude_b_h, 0.5);
  EXPECT_EQ(g.altitude_b_hdot, 1.2);
  EXPECT_DOUBLE_EQ(g.roll_limit_rad, deg_to_rad(40));
  EXPECT_EQ(g.max_climb_rate_mps, 4.0);
  EXPECT_EQ(g.max_descent_rate_mps, 5.0);
  EXPECT_EQ(g.min_airspeed_mps, 8.0);
  EXPECT_EQ(g.max_airspeed_mps, 22.0);

  const flight::AutopilotParams& a = s.sim.autopilot;
  EXPECT_DOUBLE_EQ(a.roll_limit_rad, deg_to_rad(35));
  EXPECT_DOUBLE_EQ(a.pitch_limit_rad, deg_to_rad(15));
  EXPECT_DOUBLE_EQ(a.roll_error_max_rad, deg_to_rad(25));
  EXPECT_EQ(a.roll_damping, 0.8);
  EXPECT_EQ(a.course_bandwidth_separation, 9.0);
  EXPECT_EQ(a.course_damping, 1.1);
  EXPECT_DOUBLE_EQ(a.pitch_error_max_rad, deg_to_rad(12));
  EXPECT_EQ(a.pitch_damping, 0.6);
  EXPECT_EQ(a.altitude_bandwidth_separation, 11.0);
  EXPECT_EQ(a.altitude_damping, 0.9);
  EXPECT_EQ(a.course_max_natural_freq_radps, 0.7);
  EXPECT_EQ(a.altitude_max_natural_freq_radps, 0.6);
  EXPECT_EQ(a.dutch_roll_damping_min, 0.5);
  EXPECT_EQ(a.yaw_damper_washout_s, 2.0);
  EXPECT_NEAR(a.stall_margin_rad, deg_to_rad(4.0), 1e-15);
  EXPECT_EQ(a.airspeed_natural_freq_radps, 1.5);
  EXPECT_EQ(a.airspeed_damping, 0.95);
  EXPECT_DOUBLE_EQ(a.follower.course_inf_rad, deg_to_rad(50));
  EXPECT_EQ(a.follower.k_line_per_m, 0.03);
  EXPECT_EQ(a.follower.k_orbit, 2.5);

  const aircraft::WindParams& w = s.sim.wind;
  EXPECT_EQ(w.steady_ned_mps, Vec3(1, 2, 0.5));
  EXPECT_TRUE(w.gusts.enabled);
  EXPECT_EQ(s.gusts, "custom");
  EXPECT_EQ(w.gusts.sigma_u_mps, 1.5);
  EXPECT_EQ(w.gusts.sigma_v_mps, 1.4);
  EXPECT_EQ(w.gusts.sigma_w_mps, 0.9);
  EXPECT_EQ(w.gusts.length_u_m, 250.0);
  EXPECT_EQ(w.gusts.length_v_m, 240.0);
  EXPECT_EQ(w.gusts.length_w_m, 60.0);

  const aircraft::SensorParams& n = s.sim.sensors;
  EXPECT_EQ(n.gps_rate_hz, 10.0);
  EXPECT_EQ(n.gps_sigma_ne_m, 0.3);
  EXPECT_EQ(n.gps_sigma_d_m, 0.5);
  EXPECT_EQ(n.gps_time_constant_s, 900.0);
  EXPECT_EQ(n.gps_velocity_sigma_mps, 0.1);
  EXPECT_DOUBLE_EQ(n.gyro_sigma_radps, deg_to_rad(0.2));
  EXPECT_DOUBLE_EQ(n.attitude_sigma_rad, deg_to_rad(0.3));
  EXPECT_EQ(n.pitot_sigma_pa, 3.0);
  EXPECT_EQ(n.baro_sigma_pa, 12.0);
  EXPECT_EQ(n.air_density_kgm3, 1.2);
  EXPECT_EQ(n.rangefinder_sigma_m, 0.2);
  EXPECT_EQ(n.rangefinder_max_m, 120.0);

  EXPECT_EQ(s.sim.dt_s, 0.005);
  EXPECT_EQ(s.sim.max_time_s, 300.0);
  EXPECT_DOUBLE_EQ(s.sim.telemetry_period_s, 0.05);
  EXPECT_DOUBLE_EQ(s.sim.clearance_period_s, 0.2);
  EXPECT_EQ(s.sim.clearance_search_m, 80.0);
  EXPECT_FALSE(s.sim.stop_on_collision);
  EXPECT_TRUE(s.real_time);

  // The built-in airframes by name.
  for (const aircraft::Airframe& built_in : {aircraft::aerosonde_airframe(), aircraft::zagi_airframe()}) {
    SCOPED_TRACE(built_in.name);
    const io::ScenarioLoad b = parse(kMinimal + "aircraft: {airframe: " + built_in.name + ", airspeed_mps: 15}\n");
    ASSERT_TRUE(b.ok()) << b.error;
    EXPECT_EQ(b.scenario->airframe, built_in.name);
    EXPECT_EQ(b.scenario->sim.airframe.name, built_in.name);
    EXPECT_EQ(b.scenario->sim.airframe.mass_kg, built_in.mass_kg);
    EXPECT_EQ(b.scenario->sim.airframe.has_rudder, built_in.has_rudder);
  }
}

TEST(Scenario, DefaultsAreTheStructsDefaults) {
  const io::ScenarioLoad r = io::parse_scenario(kMinimal, "dir/my-flight.yaml", "");
  ASSERT_TRUE(r.ok()) << r.error;
  const io::Scenario& s = *r.scenario;
  EXPECT_EQ(s.name, "my-flight");  // the file's stem
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.planner_seed, 1u);
  ASSERT_TRUE(s.city.has_value());
  const world::CityParams city;
  EXPECT_EQ(s.city->street_width_m, city.street_width_m);
  EXPECT_EQ(s.city->blocks_per_side, city.blocks_per_side);
  EXPECT_EQ(s.city->seed, city.seed);
  EXPECT_FALSE(s.needs_plan());
  ASSERT_EQ(s.waypoints.size(), 2u);
  EXPECT_EQ(s.waypoints[1], Vec3(400, 0, -50));

  const planning::FlightConstraints f;
  EXPECT_EQ(s.flight.mode, f.mode);
  EXPECT_EQ(s.flight.turn_radius_m, f.turn_radius_m);
  EXPECT_EQ(s.flight.kappa, f.kappa);
  EXPECT_EQ(s.flight.max_turn_rad, f.max_turn_rad);
  EXPECT_EQ(s.flight.max_climb_rad, f.max_climb_rad);
  EXPECT_EQ(s.flight.clearance_m, f.clearance_m);
  EXPECT_FALSE(s.flight.has_start_heading());
  const planning::PlannerParams p;
  EXPECT_EQ(s.planner.step_m, p.step_m);
  EXPECT_EQ(s.planner.goal_bias, p.goal_bias);
  EXPECT_EQ(s.planner.max_iterations, p.max_iterations);
  EXPECT_EQ(s.planner.smooth, p.smooth);

  const sim::SimParams sp;
  EXPECT_EQ(s.sim.dt_s, sp.dt_s);
  EXPECT_EQ(s.sim.max_time_s, sp.max_time_s);
  EXPECT_EQ(s.sim.telemetry_period_s, sp.telemetry_period_s);
  EXPECT_EQ(s.sim.stop_on_collision, sp.stop_on_collision);
  EXPECT_EQ(s.sim.model, sp.model);
  EXPECT_EQ(s.airframe, "aerosonde");  // the default 6-DOF airframe
  EXPECT_EQ(s.sim.airframe.name, "aerosonde");
  EXPECT_EQ(s.sim.airframe.mass_kg, aircraft::aerosonde_airframe().mass_kg);
  EXPECT_EQ(s.sim.autopilot.airspeed_mps, flight::AutopilotParams{}.airspeed_mps);
  EXPECT_EQ(s.sim.autopilot.roll_limit_rad, flight::AutopilotParams{}.roll_limit_rad);
  EXPECT_EQ(s.sim.guidance.alpha_roll_per_s, aircraft::GuidanceParams{}.alpha_roll_per_s);
  EXPECT_EQ(s.sim.sensors.gps_sigma_ne_m, aircraft::SensorParams{}.gps_sigma_ne_m);
  EXPECT_EQ(s.sim.wind.steady_ned_mps, Vec3::Zero());
  EXPECT_FALSE(s.sim.wind.gusts.enabled);
  EXPECT_EQ(s.gusts, "off");
  EXPECT_FALSE(s.real_time);
}

TEST(Scenario, SeedsAndPresets) {
  const io::ScenarioLoad r = parse(kMinimal + "seed: 17\nwind: {gusts: moderate}\nsensors: {perfect: true}\n");
  ASSERT_TRUE(r.ok()) << r.error;
  const io::Scenario& s = *r.scenario;
  EXPECT_EQ(s.planner_seed, 17u);  // defaults to the experiment's seed
  EXPECT_EQ(s.sim.seed, 17u);
  // Beard and McLain Table 4.1, low altitude, moderate.
  EXPECT_TRUE(s.sim.wind.gusts.enabled);
  EXPECT_EQ(s.gusts, "moderate");
  EXPECT_EQ(s.sim.wind.gusts.sigma_u_mps, 2.12);
  EXPECT_EQ(s.sim.wind.gusts.sigma_v_mps, 2.12);
  EXPECT_EQ(s.sim.wind.gusts.sigma_w_mps, 1.4);
  EXPECT_EQ(s.sim.wind.gusts.length_u_m, 200.0);
  EXPECT_EQ(s.sim.wind.gusts.length_w_m, 50.0);
  const aircraft::SensorParams& n = s.sim.sensors;
  EXPECT_EQ(n.gps_sigma_ne_m + n.gps_sigma_d_m + n.gps_velocity_sigma_mps + n.gyro_sigma_radps + n.attitude_sigma_rad +
                n.pitot_sigma_pa + n.baro_sigma_pa + n.rangefinder_sigma_m,
            0.0);
  EXPECT_EQ(n.gps_rate_hz, aircraft::SensorParams{}.gps_rate_hz);  // rates untouched

  const io::ScenarioLoad big = parse(kMinimal + "planner: {max_iterations: 1e5}\nseed: 12.0\n");
  ASSERT_TRUE(big.ok()) << big.error;
  EXPECT_EQ(big.scenario->planner.max_iterations, 100000u);
  EXPECT_EQ(big.scenario->seed, 12u);

  const io::ScenarioLoad light = parse(kMinimal + "wind: {gusts: light}\n");
  ASSERT_TRUE(light.ok()) << light.error;
  EXPECT_EQ(light.scenario->sim.wind.gusts.sigma_u_mps, 1.06);
  EXPECT_EQ(light.scenario->sim.wind.gusts.sigma_w_mps, 0.7);
  const io::ScenarioLoad off = parse(kMinimal + "wind: {gusts: off}\n");
  ASSERT_TRUE(off.ok()) << off.error;
  EXPECT_FALSE(off.scenario->sim.wind.gusts.enabled);
}

TEST(Scenario, WorldPathsResolveAgainstTheScenarioFolder) {
  io::ScenarioLoad r = parse("world: {file: worlds/w.json}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]]}\n");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.scenario->world_kind, io::Scenario::WorldKind::kFile);
  EXPECT_EQ(r.scenario->world_file, "/base/dir/worlds/w.json");

  r = parse("world:\n  dem: [../data/a.tif, /abs/b.tif]\n  buildings: b.osm\n  dem_spacing_m: 10\n"
            "  default_building_height_m: 12\n  origin: [37.79, -122.40]\n"
            "mission: {start: [0, 0, 80], goal: [100, 100, 80], mode: constant-height, height_agl_m: 80}\n");
  ASSERT_TRUE(r.ok()) << r.error;
  const io::Scenario& s = *r.scenario;
  EXPECT_EQ(s.world_kind, io::Scenario::WorldKind::kImport);
  ASSERT_EQ(s.dem_paths.size(), 2u);
  EXPECT_EQ(s.dem_paths[0], "/base/data/a.tif");
  EXPECT_EQ(s.dem_paths[1], "/abs/b.tif");
  EXPECT_EQ(s.buildings_file, "/base/dir/b.osm");
  EXPECT_EQ(s.dem_spacing_m, 10.0);
  EXPECT_EQ(s.default_building_height_m, 12.0);
  ASSERT_TRUE(s.origin.has_value());
  EXPECT_EQ(s.origin->alt_m, 0.0);
  EXPECT_EQ(s.flight.mode, planning::AltitudeMode::kConstantHeight);
}

// Every number in every shipped scenario, replaced in the file's text by a value that lies in
// no field's range: the scenario must be refused, naming the field. The numbers are found by
// walking the parsed files, so a field added to a shipped scenario is tested without this test
// changing.
struct NumberInFile {
  std::string path;   // "mission.start[0]"
  std::size_t offset;  // where its text starts in the file
  std::size_t length;
};

void each_number(const YAML::Node& node, const std::string& path, std::vector<NumberInFile>& out) {
  if (node.IsScalar()) {
    const std::string text = node.Scalar();
    char* end = nullptr;
    std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size())
      out.push_back({path, static_cast<std::size_t>(node.Mark().pos), text.size()});
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) each_number(node[i], fmt::format("{}[{}]", path, i), out);
  } else if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it)
      each_number(it->second, path.empty() ? it->first.as<std::string>() : path + "." + it->first.as<std::string>(), out);
  }
}

TEST(ScenarioErrors, EveryNumberOfEveryShippedScenarioRefusesValuesOutsideAnyRange) {
  std::size_t checked = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();
    std::vector<NumberInFile> numbers;
    each_number(YAML::Load(text), "", numbers);
    ASSERT_FALSE(numbers.empty()) << entry.path();
    for (const NumberInFile& n : numbers) {
      ASSERT_EQ(YAML::Load(text.substr(n.offset, n.length)).Scalar(), text.substr(n.offset, n.length)) << n.path;
      const std::string last = n.path.substr(n.path.find_last_of('.') + 1);
      const std::string field = last.substr(0, last.find('['));
      for (const char* bad : {".nan", ".inf", "-.inf", "1e309", "1e300", "-1e300", "''", "abc"}) {
        std::string changed = text;
        changed.replace(n.offset, n.length, bad);
        const io::ScenarioLoad r = io::parse_scenario(changed, "s.yaml", (kSource / "scenarios").string());
        EXPECT_FALSE(r.ok()) << entry.path().filename() << ": " << n.path << " = " << bad << " was accepted";
        if (!r.ok()) {
          EXPECT_NE(r.error.find(field), std::string::npos) << n.path << " = " << bad << ": " << r.error;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100u);
}

TEST(ScenarioErrors, AFileWithSeveralDocumentsIsRefused) {
  EXPECT_EQ(error_of(kMinimal + "---\n" + kMinimal),
            "test.yaml: holds 2 YAML documents (separated by '---'); a file holds one");
  EXPECT_TRUE(parse("---\n" + kMinimal).ok());  // one document with its start marker
  EXPECT_TRUE(parse("# comment\n---\n" + kMinimal + "...\n# end\n").ok());
  EXPECT_EQ(error_of(kMinimal + "...\n" + kMinimal), "test.yaml: holds 2 YAML documents (separated by '---'); a file holds one");
  EXPECT_EQ(error_of("--- 1\n---\n" + kMinimal),
            "test.yaml: holds 2 YAML documents (separated by '---'); a file holds one");
  // fuzz_scenario found a text on which yaml-cpp 0.7's LoadAll never returns; it must be refused.
  const std::string stray = "# comment\n,#stray comma at the start of a line\nworld: {city: {}}\n";
  EXPECT_FALSE(parse(stray).ok());
}

TEST(ScenarioErrors, WrongTypeNamesFileAndField) {
  EXPECT_EQ(error_of(kMinimal + "aircraft: {airspeed_mps: fast}\n"), "test.yaml: aircraft.airspeed_mps: expected a number, got 'fast'");
  EXPECT_EQ(error_of(kMinimal + "aircraft: {airspeed_mps: '13'}\n"),
            "test.yaml: aircraft.airspeed_mps: expected a number, got a quoted string");
  EXPECT_EQ(error_of(kMinimal + "sim: {dt_s: [0.01]}\n"), "test.yaml: sim.dt_s: expected a number, got a list");
  EXPECT_EQ(error_of(kMinimal + "sim: {real_time: maybe}\n"), "test.yaml: sim.real_time: expected true or false, got 'maybe'");
  EXPECT_EQ(error_of(kMinimal + "planner: {max_iterations: 2.5}\n"),
            "test.yaml: planner.max_iterations: expected a whole number, got '2.5'");
  EXPECT_EQ(error_of(kMinimal + "wind: 5\n"), "test.yaml: wind: expected a mapping, got a scalar");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [1, 2]]}\n"),
            "test.yaml: mission.waypoints[1]: expected [N, E, ALT] (three numbers, metres), got a list of 2");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [100, 0, .nan]]}\n"),
            "test.yaml: mission.waypoints[1][2]: expected a finite number, got .nan");
  EXPECT_EQ(error_of(kMinimal + "aircraft: {model: 3dof}\n"), "test.yaml: aircraft.model = '3dof' is not one of: 6dof, guidance");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [1, 0, 5]], mode: level}\n"),
            "test.yaml: mission.mode = 'level' is not one of: constant-climb, constant-altitude, constant-height");
}

TEST(ScenarioErrors, OutOfRangeNamesFileFieldValueAndRange) {
  EXPECT_EQ(error_of(kMinimal + "aircraft: {airspeed_mps: 75}\n"), "test.yaml: aircraft.airspeed_mps = 75 is out of range (0, 60]");
  EXPECT_EQ(error_of(kMinimal + "sim: {dt_s: 0.5}\n"), "test.yaml: sim.dt_s = 0.5 is out of range (0, 0.1]");
  EXPECT_EQ(error_of(kMinimal + "sim: {telemetry_rate_hz: 0}\n"), "test.yaml: sim.telemetry_rate_hz = 0 is out of range (0, 1000]");
  EXPECT_EQ(error_of(kMinimal + "sim: {max_time_s: -1}\n"), "test.yaml: sim.max_time_s = -1 is out of range [0, 1000000]");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]], kappa: 1.5}\n"),
            "test.yaml: mission.kappa = 1.5 is out of range [0, 1]");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]], turn_radius_m: 0}\n"),
            "test.yaml: mission.turn_radius_m = 0 is out of range (0, 10000]");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]], clearance_m: 2000}\n"),
            "test.yaml: mission.clearance_m = 2000 is out of range [0, 1000]");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]], max_climb_deg: 70}\n"),
            "test.yaml: mission.max_climb_deg = 70 is out of range [0, 60]");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]], max_turn_deg: 0}\n"),
            "test.yaml: mission.max_turn_deg = 0 is out of range (0, 171)");
  EXPECT_EQ(error_of(kMinimal + "autopilot: {roll_limit_deg: 85}\n"), "test.yaml: autopilot.roll_limit_deg = 85 is out of range (0, 80]");
  EXPECT_EQ(error_of(kMinimal + "autopilot: {pitch_limit_deg: 50}\n"), "test.yaml: autopilot.pitch_limit_deg = 50 is out of range (0, 45]");
  EXPECT_EQ(error_of(kMinimal + "wind: {gusts: {sigma_w_mps: 11}}\n"), "test.yaml: wind.gusts.sigma_w_mps = 11 is out of range [0, 10]");
  EXPECT_EQ(error_of(kMinimal + "wind: {steady_ned_mps: [30, 10, 0]}\n"),
            "test.yaml: wind.steady_ned_mps magnitude = 31.622776601683793 is out of range [0, 30]");
  EXPECT_TRUE(starts(error_of(kMinimal + "world2: 1\n"), "test.yaml: unknown key 'world2' (expected one of: "));
  // In range for the file, outside the model's envelope.
  const aircraft::Airframe aerosonde = aircraft::aerosonde_airframe();  // the default
  EXPECT_EQ(error_of(kMinimal + "aircraft: {airspeed_mps: 10}\n"),
            fmt::format("test.yaml: aircraft.airspeed_mps = 10 is out of range [{}, {}] (the envelope of airframe 'aerosonde')",
                        aerosonde.min_airspeed_mps, aerosonde.max_airspeed_mps));
  EXPECT_TRUE(parse(kMinimal + "aircraft: {model: guidance, airspeed_mps: 10}\n").ok());
  const aircraft::Airframe zagi = aircraft::zagi_airframe();
  EXPECT_EQ(error_of(kMinimal + "aircraft: {airframe: zagi, airspeed_mps: 25}\n"),
            fmt::format("test.yaml: aircraft.airspeed_mps = 25 is out of range [{}, {}] (the envelope of airframe 'zagi')",
                        zagi.min_airspeed_mps, zagi.max_airspeed_mps));
  EXPECT_TRUE(parse(kMinimal + "aircraft: {model: guidance, airspeed_mps: 25}\n").ok());
  EXPECT_EQ(error_of(kMinimal + "aircraft: {airframe: ''}\n"),
            "test.yaml: aircraft.airframe: expected one of aerosonde, zagi, ultrastick25e or the path of an airframe file, got an empty string");
  EXPECT_EQ(error_of(kMinimal + "world: {city: {blocks_per_side: 0}}\n"), "test.yaml: world: given twice");
  EXPECT_EQ(error_of("world: {city: {blocks_per_side: 0}}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]]}\n"),
            "test.yaml: world.city.blocks_per_side = 0 is out of range [1, 1000]");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]]}\nseed: -3\n"),
            "test.yaml: seed = -3 is out of range [0, 18446744073709551615]");
}

TEST(ScenarioErrors, UnknownKeysAtEveryLevel) {
  EXPECT_EQ(error_of(kMinimal + "wnd: {}\n"),
            "test.yaml: unknown key 'wnd' (expected one of: name, description, seed, world, mission, planner, aircraft, "
            "autopilot, wind, sensors, sim, popups, popups_on_path, laser, reactive)");
  EXPECT_EQ(error_of(kMinimal + "wind: {stedy_ned_mps: [0, 1, 0]}\n"),
            "test.yaml: wind: unknown key 'stedy_ned_mps' (expected one of: steady_ned_mps, gusts)");
  EXPECT_EQ(error_of(kMinimal + "autopilot: {follower: {k_lin: 1}}\n"),
            "test.yaml: autopilot.follower: unknown key 'k_lin' (expected one of: course_inf_deg, k_line_per_m, k_orbit)");
  EXPECT_TRUE(starts(error_of("world: {city: {streets: 3}}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]]}\n"),
                     "test.yaml: world.city: unknown key 'streets' (expected one of: street_width_m, "));
  EXPECT_TRUE(contains(error_of(kMinimal + "aircraft: {guidance: {roll_limit_rad: 0.5}}\n"),
                       "test.yaml: aircraft.guidance: unknown key 'roll_limit_rad' (expected one of: "));
  // Radians are not accepted where the file speaks degrees.
  EXPECT_TRUE(contains(error_of(kMinimal + "sensors: {gyro_sigma_radps: 0.01}\n"), "sensors: unknown key 'gyro_sigma_radps'"));
  EXPECT_EQ(error_of(kMinimal + "sim: {dt_s: 0.01, dt_s: 0.02}\n"), "test.yaml: sim.dt_s: given twice");
}

TEST(Scenario, PopupsLaserAndReactiveReadBack) {
  const io::ScenarioLoad l = parse(kMinimal +
                                   "popups:\n"
                                   "  - {center_ne_m: [200, 5], size_m: [20, 30], height_m: 60, id: tower}\n"
                                   "  - {center_ne_m: [300, -5], size_m: [35, 35], height_m: 50}\n"
                                   "popups_on_path: [{fraction: 0.25, size_m: [10, 12], height_m: 70}]\n"
                                   "laser: {rate_hz: 10, range_m: 300, fixed_forward: true, fixed_elevation_deg: -9.5,\n"
                                   "        azimuth_limit_deg: 45,\n"
                                   "        elevation_min_deg: -30, elevation_max_deg: 10, range_sigma_m: 0.5,\n"
                                   "        dropout_probability: 0.1}\n"
                                   "reactive: {triangle_length_m: 120, triangle_width_m: 55, turn_radius_m: 40,\n"
                                   "           point_capacity: 64, map_tolerance_m: 2, map_clearance_m: 4, below_margin_m: 5,\n"
                                   "           resume_margin_m: 10, climb_angle_deg: 6, max_climb_m: 30,\n"
                                   "           climb_over_popups: false, probe_depth_m: 20,\n"
                                   "           replan_bounds_margin_m: 150, replan_kept_hits: 32, replan_kept_hit_spacing_m: 8,\n"
                                   "           replan_deep_iterations: 30000, replan_deep_iterations_per_plan: 6000,\n"
                                   "           replan_deep_retry_failed_s: 2.5}\n");
  ASSERT_TRUE(l.ok()) << l.error;
  const io::Scenario& sc = *l.scenario;
  ASSERT_EQ(sc.popups.size(), 2u);
  EXPECT_EQ(sc.popups[0].center_ne_m, Vec2(200, 5));
  EXPECT_EQ(sc.popups[0].width_n_m, 20.0);
  EXPECT_EQ(sc.popups[0].width_e_m, 30.0);
  EXPECT_EQ(sc.popups[0].height_m, 60.0);
  EXPECT_EQ(sc.popups[0].id, "tower");
  EXPECT_EQ(sc.popups[1].id, "");
  ASSERT_EQ(sc.popups_on_path.size(), 1u);
  EXPECT_EQ(sc.popups_on_path[0].fraction, 0.25);
  EXPECT_EQ(sc.popups_on_path[0].width_n_m, 10.0);
  EXPECT_EQ(sc.popups_on_path[0].width_e_m, 12.0);
  EXPECT_EQ(sc.popups_on_path[0].height_m, 70.0);
  EXPECT_TRUE(sc.sim.laser_enabled);
  EXPECT_EQ(sc.sim.laser.rate_hz, 10.0);
  EXPECT_EQ(sc.sim.laser.reach.range_m, 300.0);
  EXPECT_TRUE(sc.sim.laser.fixed_forward);
  EXPECT_NEAR(sc.sim.laser.fixed_elevation_rad, geometry::deg_to_rad(-9.5), 1e-12);
  EXPECT_NEAR(sc.sim.laser.reach.azimuth_limit_rad, geometry::deg_to_rad(45.0), 1e-12);
  EXPECT_NEAR(sc.sim.laser.reach.elevation_min_rad, geometry::deg_to_rad(-30.0), 1e-12);
  EXPECT_NEAR(sc.sim.laser.reach.elevation_max_rad, geometry::deg_to_rad(10.0), 1e-12);
  EXPECT_EQ(sc.sim.laser.range_sigma_m, 0.5);
  EXPECT_EQ(sc.sim.laser.dropout_probability, 0.1);
  EXPECT_TRUE(sc.sim.reactive.avoid);
  EXPECT_EQ(sc.sim.reactive.avoidance.triangle_length_m, 120.0);
  EXPECT_EQ(sc.sim.reactive.avoidance.triangle_width_m, 55.0);
  EXPECT_EQ(sc.sim.reactive.avoidance.turn_radius_m, 40.0);
  EXPECT_EQ(sc.sim.reactive.point_capacity, 64u);
  EXPECT_EQ(sc.sim.reactive.map_tolerance_m, 2.0);
  EXPECT_EQ(sc.sim.reactive.map_clearance_m, 4.0);
  EXPECT_EQ(sc.sim.reactive.below_margin_m, 5.0);
  EXPECT_EQ(sc.sim.reactive.resume_margin_m, 10.0);
  EXPECT_NEAR(sc.sim.reactive.climb_angle_rad, geometry::deg_to_rad(6.0), 1e-12);
  EXPECT_EQ(sc.sim.reactive.max_climb_m, 30.0);
  EXPECT_FALSE(sc.sim.reactive.climb_over_popups);
  EXPECT_EQ(sc.sim.reactive.probe_depth_m, 20.0);
  EXPECT_EQ(sc.sim.reactive.replan.bounds_margin_m, 150.0);
  EXPECT_EQ(sc.sim.reactive.replan.kept_hits, 32u);
  EXPECT_EQ(sc.sim.reactive.replan.kept_hit_spacing_m, 8.0);
  EXPECT_EQ(sc.sim.reactive.replan.deep_retry_failed_s, 2.5);
  // Left out, a replan stays within the map's bounds (they are the user's geofence).
  EXPECT_EQ(parse(kMinimal + "laser: {}\nreactive: {}\n").scenario->sim.reactive.replan.bounds_margin_m, 0.0);
  // Left out, the climb angle is the simulation's to set from the airframe (negative).
  EXPECT_LT(parse(kMinimal + "laser: {}\nreactive: {triangle_length_m: 90}\n").scenario->sim.reactive.climb_angle_rad, 0.0);
  // Without the sections: no laser, no pop-ups.
  const io::ScenarioLoad bare = parse(kMinimal);
  ASSERT_TRUE(bare.ok());
  EXPECT_FALSE(bare.scenario->sim.laser_enabled);
  EXPECT_TRUE(bare.scenario->popups.empty());
}

TEST(ScenarioErrors, PopupsLaserAndReactive) {
  EXPECT_EQ(error_of(kMinimal + "popups: [{center_ne_m: [1, 2], size_m: [0, 3], height_m: 9}]\n"),
            "test.yaml: popups[0].size_m[0] = 0 is out of range (0, 10000]");
  EXPECT_EQ(error_of(kMinimal + "popups: [{center_ne_m: [1, 2], size_m: [3, 3]}]\n"), "test.yaml: popups[0].height_m: required");
  EXPECT_EQ(error_of(kMinimal + "popups: {center_ne_m: [1, 2]}\n"),
            "test.yaml: popups: expected a list of {center_ne_m, size_m, height_m}, got a mapping");
  EXPECT_EQ(error_of(kMinimal + "popups_on_path: [{fraction: 1.5, size_m: [3, 3], height_m: 9}]\n"),
            "test.yaml: popups_on_path[0].fraction = 1.5 is out of range [0, 1]");
  EXPECT_EQ(error_of(kMinimal + "laser: {rate_hz: 0}\n"), "test.yaml: laser.rate_hz = 0 is out of range (0, 1000]");
  EXPECT_EQ(error_of(kMinimal + "laser: {dropout_probability: 1}\n"),
            "test.yaml: laser.dropout_probability = 1 is out of range [0, 1)");
  EXPECT_EQ(error_of(kMinimal + "reactive: {triangle_length_m: 90}\n"),
            "test.yaml: reactive: needs the laser (add a laser section, or set reactive.enabled: false)");
  EXPECT_EQ(error_of(kMinimal + "laser: {}\nreactive: {triangle_width_m: -1}\n"),
            "test.yaml: reactive.triangle_width_m = -1 is out of range (0, 1000]");
  EXPECT_TRUE(starts(error_of(kMinimal + "laser: {}\nreactive: {width: 3}\n"), "test.yaml: reactive: unknown key 'width'"));
  EXPECT_EQ(error_of(kMinimal + "laser: {}\nreactive: {climb_angle_deg: 50}\n"),
            "test.yaml: reactive.climb_angle_deg = 50 is out of range [0, 45]");
  EXPECT_EQ(error_of(kMinimal + "laser: {}\nreactive: {probe_depth_m: 0}\n"),
            "test.yaml: reactive.probe_depth_m = 0 is out of range (0, 1000]");
  EXPECT_TRUE(starts(error_of(kMinimal + "laser: {}\nreactive: {climb_over_popups: 3}\n"), "test.yaml: reactive.climb_over_popups"));
  EXPECT_EQ(error_of(kMinimal + "laser: {}\nreactive: {replan_bounds_margin_m: -5}\n"),
            "test.yaml: reactive.replan_bounds_margin_m = -5 is out of range [0, 10000]");
  EXPECT_EQ(error_of(kMinimal + "laser: {}\nreactive: {replan_kept_hit_spacing_m: 0}\n"),
            "test.yaml: reactive.replan_kept_hit_spacing_m = 0 is out of range (0, 1000]");
  EXPECT_EQ(error_of(kMinimal + "laser: {}\nreactive: {replan_kept_hits: 200000}\n"),
            "test.yaml: reactive.replan_kept_hits = 200000 is out of range [0, 10000]");
  EXPECT_EQ(error_of(kMinimal + "laser: {}\nreactive: {replan_deep_iterations: 2000000}\n"),
            "test.yaml: reactive.replan_deep_iterations = 2000000 is out of range [0, 1000000]");
  // A first pass raised past the second's default needs no second key (it then has no second pass).
  const io::ScenarioLoad raised = parse(kMinimal + "laser: {}\nreactive: {replan_iterations: 50000}\n");
  EXPECT_TRUE(raised.ok()) << raised.error;
  EXPECT_EQ(error_of(kMinimal + "laser: {}\nreactive: {replan_deep_iterations_per_plan: 50000}\n"),
            "test.yaml: reactive.replan_deep_iterations_per_plan = 50000 is out of range [1, replan_deep_iterations = "
            "40000]");
  EXPECT_EQ(error_of(kMinimal + "laser: {}\nreactive: {replan_deep_retry_failed_s: 61}\n"),
            "test.yaml: reactive.replan_deep_retry_failed_s = 61 is out of range [0, 60]");
  EXPECT_EQ(error_of(kMinimal + "laser: {}\nreactive: {replan_deep_iterations: -1}\n"),
            "test.yaml: reactive.replan_deep_iterations = -1 is out of range [0, 1000000]");
}

TEST(ScenarioErrors, WorldAndMission) {
  EXPECT_EQ(error_of("world: {city: {}}\n"),
            "test.yaml: mission: missing (required): give mission.waypoints, or mission.start and mission.goal");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {mode: constant-climb}\n"),
            "test.yaml: mission: no route: give mission.waypoints, or mission.start and mission.goal");
  EXPECT_TRUE(starts(error_of("mission: {waypoints: [[0, 0, 50], [100, 0, 50]]}\n"),
                     "test.yaml: world: missing (required): give one of world.file, world.city, world.dem"));
  EXPECT_TRUE(starts(error_of("world: {city: {}, file: w.json}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]]}\n"),
                     "test.yaml: world: world.file and world.city are both given; exactly one world source is allowed"));
  EXPECT_TRUE(contains(error_of("world: {dem: [a.tif], file: w.json}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]]}\n"),
                       "world.file and world.dem are both given"));
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50]]}\n"),
            "test.yaml: mission.waypoints: 1 waypoint given, at least 2 are needed");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {start: [0, 0, 50]}\n"), "test.yaml: mission.goal: missing (required with mission.start)");
  EXPECT_TRUE(contains(error_of("world: {city: {}}\nmission: {start: [0, 0, 50], goal: [1, 1, 50], waypoints: [[0, 0, 1], [1, 0, 1]]}\n"),
                       "test.yaml: mission: mission.waypoints and mission.start are both given"));
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [0, 0, 60]]}\n"),
            "test.yaml: mission.waypoints[1]: at the horizontal position of mission.waypoints[0]; a leg needs length");
  EXPECT_EQ(error_of("world: {city: {}, dem_spacing_m: 5}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]]}\n"),
            "test.yaml: world.dem_spacing_m: only meaningful with world.dem");
  EXPECT_EQ(error_of("world: {dem: []}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]]}\n"),
            "test.yaml: world.dem: expected a list of raster paths, got an empty list");
  EXPECT_EQ(error_of("world: {city: {}}\nmission: {waypoints: [[0, 0, 50], [100, 0, 50]]}\nsensors: {perfect: true, baro_sigma_pa: 3}\n"),
            "test.yaml: sensors.baro_sigma_pa: cannot be given with sensors.perfect: true (which zeroes every sigma)");
  EXPECT_EQ(error_of(""), "test.yaml: the file is empty (a scenario needs at least world and mission)");
  EXPECT_EQ(error_of("- 1\n- 2\n"), "test.yaml: expected a mapping, got a list");
}

TEST(ScenarioErrors, YamlSyntaxErrorGivesTheLine) {
  const std::string e = error_of("world:\n  city: {}\nmission:\n  waypoints: [[0, 0, 50], [100, 0, 50]\nsim: {dt_s: 0.01}\n");
  EXPECT_EQ(e.rfind("test.yaml:", 0), 0u) << e;
  EXPECT_TRUE(contains(e, ": YAML syntax error: ")) << e;
  // The line number follows the file name.
  const std::string after = e.substr(std::string("test.yaml:").size());
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(after[0]))) << e;
  EXPECT_EQ(error_of("a: 1\n\tb: 2\n"), "test.yaml:2: YAML syntax error: illegal tab when looking for indentation (column 1)");
}

TEST(ScenarioErrors, CrossFieldChecks) {
  EXPECT_EQ(error_of(kMinimal + "aircraft: {model: guidance, guidance: {min_airspeed_mps: 20, max_airspeed_mps: 15}}\n"),
            "test.yaml: aircraft.guidance.max_airspeed_mps = 15 must be above aircraft.guidance.min_airspeed_mps = 20");
}

TEST(Scenario, ShippedScenariosParse) {
  std::size_t n = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(kSource / "scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    const io::ScenarioLoad r = io::load_scenario(e.path().string());
    EXPECT_TRUE(r.ok()) << e.path() << ": " << r.error;
    if (r.ok()) {
      EXPECT_FALSE(r.scenario->name.empty());
      EXPECT_FALSE(r.scenario->description.empty()) << e.path();
    }
  }
  EXPECT_GE(n, 4u);

  const io::ScenarioLoad city = io::load_scenario((kSource / "scenarios/paper-city.yaml").string());
  ASSERT_TRUE(city.ok()) << city.error;
  EXPECT_TRUE(city.scenario->needs_plan());
  EXPECT_EQ(*city.scenario->start, geometry::ned_from(0, 0, 50));
  EXPECT_EQ(*city.scenario->goal, geometry::ned_from(800, 800, 50));
  EXPECT_EQ(city.scenario->flight.turn_radius_m, 50.0);
  EXPECT_EQ(city.scenario->airframe, "aerosonde");
  EXPECT_EQ(city.scenario->sim.autopilot.airspeed_mps, 20.0);

  const io::ScenarioLoad wind = io::load_scenario((kSource / "scenarios/paper-city-wind.yaml").string());
  ASSERT_TRUE(wind.ok()) << wind.error;
  EXPECT_EQ(wind.scenario->airframe, "aerosonde");
  EXPECT_EQ(wind.scenario->sim.autopilot.airspeed_mps, 20.0);
  EXPECT_NEAR(wind.scenario->sim.wind.steady_ned_mps.norm(), 0.3 * wind.scenario->sim.autopilot.airspeed_mps, 1e-9);
  EXPECT_EQ(wind.scenario->sim.wind.steady_ned_mps, Vec3(0, 6, 0));  // from the west
  EXPECT_TRUE(wind.scenario->sim.wind.gusts.enabled);

  const io::ScenarioLoad dem = io::load_scenario((kSource / "scenarios/terrain-height.yaml").string());
  ASSERT_TRUE(dem.ok()) << dem.error;
  ASSERT_EQ(dem.scenario->dem_paths.size(), 1u);
  EXPECT_EQ(fs::path(dem.scenario->dem_paths[0]).lexically_normal(), (kSource / "test-data/elevation1.tif").lexically_normal());
  EXPECT_EQ(dem.scenario->flight.mode, planning::AltitudeMode::kConstantHeight);

  const io::ScenarioLoad square = io::load_scenario((kSource / "scenarios/waypoints-square.yaml").string());
  ASSERT_TRUE(square.ok()) << square.error;
  EXPECT_EQ(square.scenario->waypoints.size(), 5u);
  EXPECT_EQ(square.scenario->sim.model, aircraft::ModelKind::kGuidance);
}

TEST(Scenario, MissingFileIsAnError) {
  const io::ScenarioLoad r = io::load_scenario("/nonexistent/dir/s.yaml");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error, "/nonexistent/dir/s.yaml: no such file");
}

// ------------------------------------------------------------------------------ airframes

void expect_same_airframe(const aircraft::Airframe& a, const aircraft::Airframe& b) {
#define MAVOID_SAME(f) EXPECT_EQ(a.f, b.f) << #f
  MAVOID_SAME(name);
  MAVOID_SAME(source);
  MAVOID_SAME(mass_kg);
  MAVOID_SAME(jx_kgm2);
  MAVOID_SAME(jy_kgm2);
  MAVOID_SAME(jz_kgm2);
  MAVOID_SAME(jxz_kgm2);
  MAVOID_SAME(wing_area_m2);
  MAVOID_SAME(wingspan_m);
  MAVOID_SAME(chord_m);
  MAVOID_SAME(air_density_kgm3);
  MAVOID_SAME(oswald_efficiency);
  MAVOID_SAME(prop_area_m2);
  MAVOID_SAME(c_prop);
  MAVOID_SAME(k_motor);
  MAVOID_SAME(k_tp);
  MAVOID_SAME(k_omega);
  MAVOID_SAME(propulsion);
  MAVOID_SAME(propeller.diameter_m);
  MAVOID_SAME(propeller.c_t);
  MAVOID_SAME(propeller.c_p);
  MAVOID_SAME(propeller.motor_power_w);
  MAVOID_SAME(propeller.max_speed_rps);
  MAVOID_SAME(c_l0);
  MAVOID_SAME(c_l_alpha);
  MAVOID_SAME(c_l_q);
  MAVOID_SAME(c_l_delta_e);
  MAVOID_SAME(c_d0);
  MAVOID_SAME(c_d_alpha);
  MAVOID_SAME(c_d_q);
  MAVOID_SAME(c_d_delta_e);
  MAVOID_SAME(c_d_p);
  MAVOID_SAME(c_m0);
  MAVOID_SAME(c_m_alpha);
  MAVOID_SAME(c_m_q);
  MAVOID_SAME(c_m_delta_e);
  MAVOID_SAME(m_blend);
  MAVOID_SAME(alpha0_rad);
  MAVOID_SAME(epsilon);
  MAVOID_SAME(c_y0);
  MAVOID_SAME(c_y_beta);
  MAVOID_SAME(c_y_p);
  MAVOID_SAME(c_y_r);
  MAVOID_SAME(c_y_delta_a);
  MAVOID_SAME(c_y_delta_r);
  MAVOID_SAME(c_ell0);
  MAVOID_SAME(c_ell_beta);
  MAVOID_SAME(c_ell_p);
  MAVOID_SAME(c_ell_r);
  MAVOID_SAME(c_ell_delta_a);
  MAVOID_SAME(c_ell_delta_r);
  MAVOID_SAME(c_n0);
  MAVOID_SAME(c_n_beta);
  MAVOID_SAME(c_n_p);
  MAVOID_SAME(c_n_r);
  MAVOID_SAME(c_n_delta_a);
  MAVOID_SAME(c_n_delta_r);
  MAVOID_SAME(elevator_limit_rad);
  MAVOID_SAME(aileron_limit_rad);
  MAVOID_SAME(rudder_limit_rad);
  MAVOID_SAME(has_rudder);
  MAVOID_SAME(min_airspeed_mps);
  MAVOID_SAME(max_airspeed_mps);
#undef MAVOID_SAME
}

TEST(Airframe, ZagiFileIsTheBuiltInZagi) {
  const io::AirframeLoad r = io::load_airframe((kSource / "airframes/zagi.yaml").string());
  ASSERT_TRUE(r.ok()) << r.error;
  expect_same_airframe(*r.airframe, aircraft::zagi_airframe());
}

TEST(Airframe, AerosondeFileIsTheBuiltInAerosonde) {
  const io::AirframeLoad r = io::load_airframe((kSource / "airframes/aerosonde.yaml").string());
  ASSERT_TRUE(r.ok()) << r.error;
  expect_same_airframe(*r.airframe, aircraft::aerosonde_airframe());
}

TEST(Airframe, UltraStickFileIsTheBuiltInUltraStick) {
  const io::AirframeLoad r = io::load_airframe((kSource / "airframes/ultrastick25e.yaml").string());
  ASSERT_TRUE(r.ok()) << r.error;
  expect_same_airframe(*r.airframe, aircraft::ultrastick25e_airframe());
}

TEST(Airframe, EveryBuiltInNameIsABuiltIn) {
  for (const char* name : {"aerosonde", "zagi", "ultrastick25e"}) {
    const std::optional<aircraft::Airframe> a = aircraft::builtin_airframe(name);
    ASSERT_TRUE(a.has_value()) << name;
    EXPECT_EQ(a->name, name);
    EXPECT_TRUE(std::string(aircraft::builtin_airframe_names()).find(name) != std::string::npos) << name;
  }
  EXPECT_FALSE(aircraft::builtin_airframe("cessna").has_value());
  // What --airframe takes: a built-in name, else a file.
  const io::AirframeLoad by_name = io::builtin_or_file_airframe("ultrastick25e");
  ASSERT_TRUE(by_name.ok()) << by_name.error;
  EXPECT_EQ(by_name.airframe->name, "ultrastick25e");
  const io::AirframeLoad by_file = io::builtin_or_file_airframe((kSource / "airframes/zagi.yaml").string());
  ASSERT_TRUE(by_file.ok()) << by_file.error;
  expect_same_airframe(*by_file.airframe, aircraft::zagi_airframe());
  EXPECT_FALSE(io::builtin_or_file_airframe("cessna").ok());
}

// The propulsion section: each model's keys are refused with the other's, and the
// propeller's are checked by name and range.
TEST(Airframe, PropulsionErrorsNameTheField) {
  const std::string stick = read_text(kSource / "airframes/ultrastick25e.yaml");
  const std::string zagi = read_text(kSource / "airframes/zagi.yaml");
  ASSERT_FALSE(stick.empty());
  ASSERT_FALSE(zagi.empty());
  auto error_of = [](const std::string& text) {
    const io::AirframeLoad r = io::parse_airframe(text, "us.yaml");
    EXPECT_FALSE(r.ok());
    return r.error;
  };
  auto replaced = [](std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  };
  std::string e = error_of(stick + "k_motor: 20\n");
  EXPECT_TRUE(contains(e, "us.yaml") && contains(e, "k_motor") && contains(e, "beard_mclain")) << e;
  e = error_of(replaced(stick, "propulsion: propeller_polynomial", "propulsion: jet"));
  EXPECT_TRUE(contains(e, "propulsion") && contains(e, "propeller_polynomial")) << e;
  e = error_of(replaced(stick, "  diameter_m: 0.3048", "  diameter_m: -1"));
  EXPECT_TRUE(contains(e, "propeller.diameter_m")) << e;
  e = error_of(replaced(stick, "  c_t: [0.0604, 0.1089, -0.896, 1.08, -0.4314]", "  c_t: [0.06, 1, 2, 3, 4, 5, 6, 7]"));
  EXPECT_TRUE(contains(e, "propeller.c_t") && contains(e, "1 to 7")) << e;
  e = error_of(replaced(stick, "  c_p: [0.0223, 0.01664, 0.0412, -0.5304, 0.5054]", "  c_p: [0.0223, 0.01]"));
  EXPECT_TRUE(contains(e, "propeller.c_p") && contains(e, "windmilling")) << e;
  e = error_of(replaced(stick, "  c_t: [0.0604,", "  c_t: [-0.0604,"));
  EXPECT_TRUE(contains(e, "propeller.c_t[0]")) << e;
  e = error_of(replaced(stick, "  motor_power_w: [-4.39, 70.135, 174.46]", "  motor_power_w: [0, 0, 0]"));
  EXPECT_TRUE(contains(e, "motor_power_w")) << e;
  e = error_of(replaced(stick, "  max_speed_rps: 199.89860852342056", ""));
  EXPECT_TRUE(contains(e, "propeller.max_speed_rps") && contains(e, "missing")) << e;
  e = error_of(replaced(stick, "propulsion: propeller_polynomial", "propulsion: beard_mclain"));
  EXPECT_TRUE(contains(e, "propeller") && contains(e, "propeller_polynomial")) << e;
  // Eq. 4.18's airframes need their five numbers.
  e = error_of(replaced(zagi, "k_motor: 20.0", ""));
  EXPECT_TRUE(contains(e, "k_motor") && contains(e, "missing")) << e;
}

TEST(Airframe, ErrorsNameFileAndField) {
  const std::string zagi = read_text(kSource / "airframes/zagi.yaml");
  ASSERT_FALSE(zagi.empty());
  auto without = [&](const std::string& key) {
    std::istringstream in(zagi);
    std::string line, out;
    while (std::getline(in, line))
      if (line.rfind(key + ":", 0) != 0) out += line + "\n";
    return out;
  };
  EXPECT_EQ(io::parse_airframe(without("c_m_q"), "a.yaml").error, "a.yaml: c_m_q: missing (required)");
  EXPECT_TRUE(starts(io::parse_airframe(zagi + "c_m_qq: 1\n", "a.yaml").error, "a.yaml: unknown key 'c_m_qq' (expected one of: name, "));
  EXPECT_EQ(io::parse_airframe(without("mass_kg") + "mass_kg: heavy\n", "a.yaml").error,
            "a.yaml: mass_kg: expected a number, got 'heavy'");
  // validate(Airframe) applies.
  EXPECT_EQ(io::parse_airframe(without("mass_kg") + "mass_kg: -1\n", "a.yaml").error,
            "a.yaml: airframe 'zagi': mass_kg = -1 is out of range (must be > 0)");
  EXPECT_EQ(io::parse_airframe(without("aileron_limit_deg") + "aileron_limit_deg: 100\n", "a.yaml").error,
            "a.yaml: aileron_limit_deg = 100 is out of range [0, 90]");
}

TEST(Airframe, ScenarioReadsAnAirframeFileBesideIt) {
  TempDir dir;
  std::string zagi = read_text(kSource / "airframes/zagi.yaml");
  zagi.replace(zagi.find("name: zagi"), 10, "name: heavy-zagi");
  zagi.replace(zagi.find("mass_kg: 1.56"), 13, "mass_kg: 2.0");
  fs::create_directories(dir.path() / "airframes");
  dir.write("airframes/heavy.yaml", zagi);
  dir.write("s.yaml", kMinimal + "aircraft: {airframe: airframes/heavy.yaml}\n");
  const io::ScenarioLoad r = io::load_scenario((dir.path() / "s.yaml").string());
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.scenario->sim.airframe.name, "heavy-zagi");
  EXPECT_EQ(r.scenario->sim.airframe.mass_kg, 2.0);
  EXPECT_EQ(r.scenario->airframe, (dir.path() / "airframes/heavy.yaml").string());

  dir.write("t.yaml", kMinimal + "aircraft: {airframe: airframes/none.yaml}\n");
  const io::ScenarioLoad bad = io::load_scenario((dir.path() / "t.yaml").string());
  EXPECT_EQ(bad.error, fmt::format("{}: aircraft.airframe: {}: no such file", (dir.path() / "t.yaml").string(),
                                   (dir.path() / "airframes/none.yaml").string()));
}

// ------------------------------------------------------------------------------ reports

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(line);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

TEST(Report, TelemetryCsvHeaderAndValues) {
  const sim::FlightResult r = hand_flight(false);
  const std::string csv = io::telemetry_csv(r);
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "t_s,north_m,east_m,alt_m,airspeed_mps,groundspeed_mps,course_deg,heading_deg,roll_deg,pitch_deg,climb_rate_mps,"
            "throttle,cross_track_m,altitude_cmd_m,active_waypoint,path_kind,clearance_m,terrain_m,wind_n_mps,wind_e_mps,"
            "wind_d_mps,avoiding,alpha_deg,sideslip_deg,elevator_deg,aileron_deg,rudder_deg");
  const std::size_t columns = split(header, ',').size();
  ASSERT_EQ(columns, 27u);
  std::string line;
  std::size_t rows = 0;
  std::vector<std::string> row200;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line, ',');
    ASSERT_EQ(cells.size(), columns) << line;
    if (rows == 200) row200 = cells;
    ++rows;
  }
  EXPECT_EQ(rows, r.telemetry.size());
  ASSERT_EQ(row200.size(), columns);
  // Read the numbers back with a stream (classic locale) and compare.
  auto value = [&](std::size_t k) {
    std::istringstream cell(row200[k]);
    cell.imbue(std::locale::classic());
    double v = kNaN;
    cell >> v;
    EXPECT_TRUE(cell.eof() && !cell.fail()) << row200[k];
    return v;
  };
  const sim::TelemetrySample& s = r.telemetry[200];
  EXPECT_NEAR(value(0), s.t_s, 5e-4);
  EXPECT_NEAR(value(1), s.position_ned_m.x(), 5e-4);
  EXPECT_NEAR(value(2), s.position_ned_m.y(), 5e-4);
  EXPECT_NEAR(value(3), -s.position_ned_m.z(), 5e-4);
  EXPECT_NEAR(value(4), 13.0, 5e-4);
  EXPECT_NEAR(value(5), 13.5, 5e-4);
  EXPECT_NEAR(value(6), 45.0, 5e-4);
  EXPECT_NEAR(value(7), 40.0, 5e-4);
  EXPECT_NEAR(value(8), -10.0, 5e-4);
  EXPECT_NEAR(value(9), 2.5, 5e-4);
  EXPECT_NEAR(value(10), 0.25, 5e-4);
  EXPECT_NEAR(value(11), 0.6123, 5e-5);
  EXPECT_NEAR(value(12), -1.5, 5e-4);
  EXPECT_NEAR(value(13), s.altitude_cmd_m, 5e-4);
  EXPECT_EQ(row200[14], "2");
  EXPECT_EQ(row200[15], "orbit");
  EXPECT_NEAR(value(16), 20.0, 5e-4);
  EXPECT_NEAR(value(17), 0.0, 5e-4);
  EXPECT_NEAR(value(18), 0.0, 5e-4);
  EXPECT_NEAR(value(19), 3.9, 5e-4);
  EXPECT_NEAR(value(20), 0.1, 5e-4);
  EXPECT_EQ(row200[21], "0");
  EXPECT_NEAR(value(22), 6.5, 5e-3);
  EXPECT_NEAR(value(23), -1.25, 5e-3);
  EXPECT_NEAR(value(24), -7.0, 5e-3);
  EXPECT_NEAR(value(25), 2.0, 5e-3);
  EXPECT_NEAR(value(26), 0.5, 5e-3);
  std::istringstream again(csv);
  std::getline(again, line);
  std::getline(again, line);
  EXPECT_EQ(split(line, ',')[15], "line");  // the first sample is on a leg
}

TEST(Report, TelemetryCsvWritesNonFiniteAsEmptyCells) {
  sim::FlightResult r;
  sim::TelemetrySample s = sample(1.0, 0, 0, 50);
  s.clearance_m = std::numeric_limits<double>::infinity();
  s.cross_track_m = kNaN;
  s.roll_rad = -0.0;
  r.telemetry.push_back(s);
  const std::string csv = io::telemetry_csv(r);
  EXPECT_FALSE(contains(csv, "nan"));
  EXPECT_FALSE(contains(csv, "inf"));
  const std::string row = csv.substr(csv.find('\n') + 1);
  const std::vector<std::string> cells = split(row.substr(0, row.size() - 1), ',');
  ASSERT_EQ(cells.size(), 27u);
  EXPECT_EQ(cells[12], "");
  EXPECT_EQ(cells[16], "");
  EXPECT_EQ(cells[8], "0.000");  // not "-0.000"
  EXPECT_EQ(cells[21], "0");  // not avoiding
  EXPECT_EQ(io::telemetry_csv(sim::FlightResult{}).find('\n'), io::telemetry_csv(sim::FlightResult{}).size() - 1);
}

TEST(Report, EventsJsonLinesParse) {
  const sim::FlightResult r = hand_flight(true);
  const std::string text = io::events_jsonl(r);
  std::istringstream in(text);
  std::string line;
  std::vector<json> events;
  while (std::getline(in, line)) {
    ASSERT_FALSE(line.empty());
    events.push_back(json::parse(line));  // throws (fails the test) when not JSON
  }
  ASSERT_EQ(events.size(), r.events.size());
  for (const json& e : events) {
    for (const char* k : {"t_s", "event", "north_m", "east_m", "alt_m", "waypoint", "detail"}) EXPECT_TRUE(e.contains(k)) << k;
  }
  EXPECT_EQ(events[0]["event"], "start");
  EXPECT_EQ(events[1]["event"], sim::to_string(sim::EventKind::kWaypointSwitch));
  EXPECT_EQ(events[1]["waypoint"], 2);
  EXPECT_EQ(events[1]["detail"], "corner at waypoint 1, \"arc\" 0");
  EXPECT_DOUBLE_EQ(events[1]["t_s"].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(events[1]["north_m"].get<double>(), r.events[1].position_ned_m.x());
  EXPECT_DOUBLE_EQ(events[1]["alt_m"].get<double>(), -r.events[1].position_ned_m.z());
  EXPECT_EQ(events[2]["event"], "collision");
}

TEST(Report, SummaryJson) {
  io::FlightInfo info;
  info.scenario = "hand";
  info.model = "6dof";
  info.seed = 5;
  info.airspeed_mps = 13.0;
  info.wind_steady_ned_mps = Vec3(0, 3.9, 0);
  info.gusts = true;
  info.gusts_preset = "light";
  info.dt_s = 0.01;
  info.planned_path_length_m = 800.0;
  info.waypoint_count = 3;

  const json ok = io::summary_json(hand_flight(false), info);
  EXPECT_EQ(ok["collided"], false);
  EXPECT_TRUE(ok["collision"].is_null());
  EXPECT_EQ(ok["completed"], true);
  EXPECT_EQ(ok["end_reason"], "finished");
  EXPECT_EQ(ok["status"], "ok");
  EXPECT_DOUBLE_EQ(ok["min_clearance_m"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(ok["min_clearance_at"]["t_s"].get<double>(), 20.0);
  for (const char* k : {"north_m", "east_m", "alt_m"}) EXPECT_TRUE(ok["min_clearance_at"][k].is_number()) << k;
  EXPECT_DOUBLE_EQ(ok["max_cross_track_m"].get<double>(), 2.25);
  EXPECT_DOUBLE_EQ(ok["rms_cross_track_m"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(ok["flight_time_s"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(ok["distance_flown_m"].get<double>(), 420.0);
  EXPECT_EQ(ok["waypoints_reached"], 2);
  EXPECT_EQ(ok["waypoint_count"], 3);
  EXPECT_EQ(ok["scenario"], "hand");
  EXPECT_EQ(ok["model"], "6dof");
  EXPECT_EQ(ok["seed"], 5);
  EXPECT_DOUBLE_EQ(ok["airspeed_mps"].get<double>(), 13.0);
  EXPECT_EQ(ok["wind_steady_ned_mps"], json::array({0.0, 3.9, 0.0}));
  EXPECT_EQ(ok["gusts"], true);
  EXPECT_DOUBLE_EQ(ok["dt_s"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(ok["planned_path_length_m"].get<double>(), 800.0);
  EXPECT_EQ(ok["telemetry_samples"], 301);

  const sim::FlightResult hit = hand_flight(true);
  const json bad = io::summary_json(hit, info);
  EXPECT_EQ(bad["collided"], true);
  ASSERT_TRUE(bad["collision"].is_object());
  EXPECT_DOUBLE_EQ(bad["collision"]["t_s"].get<double>(), 25.0);
  EXPECT_DOUBLE_EQ(bad["collision"]["north_m"].get<double>(), hit.summary.collision->position_ned_m.x());
  EXPECT_DOUBLE_EQ(bad["collision"]["east_m"].get<double>(), hit.summary.collision->position_ned_m.y());
  EXPECT_DOUBLE_EQ(bad["collision"]["alt_m"].get<double>(), -hit.summary.collision->position_ned_m.z());
  EXPECT_EQ(bad["collision"]["obstacle"], "building 12");
  EXPECT_EQ(bad["end_reason"], "collision");

  // Non-finite numbers are null.
  sim::FlightResult odd = hand_flight(false);
  odd.summary.min_clearance_m = std::numeric_limits<double>::infinity();
  odd.summary.rms_cross_track_m = kNaN;
  io::FlightInfo no_info;
  const json j = io::summary_json(odd, no_info);
  EXPECT_TRUE(j["min_clearance_m"].is_null());
  EXPECT_TRUE(j["rms_cross_track_m"].is_null());
  EXPECT_TRUE(j["airspeed_mps"].is_null());
  EXPECT_TRUE(j["planned_path_length_m"].is_null());
  EXPECT_FALSE(contains(j.dump(), "nan"));
}

TEST(Report, FlightInfoFromScenario) {
  const io::ScenarioLoad r = parse(kMinimal + "seed: 3\nwind: {steady_ned_mps: [0, 3.9, 0], gusts: light}\n");
  ASSERT_TRUE(r.ok()) << r.error;
  const io::FlightInfo i = io::flight_info(*r.scenario, r.scenario->waypoints);
  EXPECT_EQ(i.scenario, "test");
  EXPECT_EQ(i.model, "6dof");
  EXPECT_EQ(i.seed, 3u);
  EXPECT_EQ(i.airspeed_mps, flight::AutopilotParams{}.airspeed_mps);
  EXPECT_EQ(i.wind_steady_ned_mps, Vec3(0, 3.9, 0));
  EXPECT_TRUE(i.gusts);
  EXPECT_EQ(i.gusts_preset, "light");
  EXPECT_EQ(i.dt_s, 0.01);
  EXPECT_DOUBLE_EQ(i.planned_path_length_m, 400.0);
  EXPECT_EQ(i.waypoint_count, 2u);
}

}  // namespace
