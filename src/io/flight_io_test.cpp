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

#include "mavoid/io/flight_report.hpp"
#include "mavoid/io/scenario.hpp"
#include "mavoid/planning/kappa.hpp"
#include "mavoid/world/city.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace mavoid;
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

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }
bool starts(const std::string& text, const std::string& what) { return text.rfind(what, 0) == 0; }
// The text round the first occurrence of what, for failure messages.
std::string around(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  if (at == std::string::npos) return {};
  const std::size_t from = at > 200 ? at - 200 : 0;
  return text.substr(from, 400);
}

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
                                   "           resume_margin_m: 10}\n");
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
  EXPECT_EQ(sc.sim.laser.range_max_m, 300.0);
  EXPECT_TRUE(sc.sim.laser.fixed_forward);
  EXPECT_NEAR(sc.sim.laser.fixed_elevation_rad, geometry::deg_to_rad(-9.5), 1e-12);
  EXPECT_NEAR(sc.sim.laser.azimuth_limit_rad, geometry::deg_to_rad(45.0), 1e-12);
  EXPECT_NEAR(sc.sim.laser.elevation_min_rad, geometry::deg_to_rad(-30.0), 1e-12);
  EXPECT_NEAR(sc.sim.laser.elevation_max_rad, geometry::deg_to_rad(10.0), 1e-12);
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

sim::TelemetrySample sample(double t, double n, double e, double alt) {
  sim::TelemetrySample s;
  s.t_s = t;
  s.position_ned_m = geometry::ned_from(n, e, alt);
  s.airspeed_mps = 13.0;
  s.groundspeed_mps = 13.5;
  s.course_rad = deg_to_rad(45.0);
  s.heading_rad = deg_to_rad(40.0);
  s.roll_rad = deg_to_rad(-10.0);
  s.pitch_rad = deg_to_rad(2.5);
  s.climb_rate_mps = 0.25;
  s.throttle = 0.61234;
  s.cross_track_m = -1.5;
  s.altitude_cmd_m = alt + 1.0;
  s.active_waypoint = 1;
  s.path_kind = flight::PathKind::kLine;
  s.clearance_m = 20.0;
  s.terrain_height_m = 0.0;
  s.wind_ned_mps = Vec3(0.0, 3.9, 0.1);
  s.alpha_rad = deg_to_rad(6.5);
  s.beta_rad = deg_to_rad(-1.25);
  s.elevator_rad = deg_to_rad(-7.0);
  s.aileron_rad = deg_to_rad(2.0);
  s.rudder_rad = deg_to_rad(0.5);
  return s;
}

// A flight along two legs of a square, by hand: straight north, a quarter turn, east.
sim::FlightResult hand_flight(bool collided) {
  sim::FlightResult r;
  const std::vector<Vec3> wp{geometry::ned_from(0, 0, 50), geometry::ned_from(400, 0, 50), geometry::ned_from(400, 400, 50)};
  r.planned_trajectory = planning::flown_path(wp, 50.0, 1.0);
  for (int i = 0; i <= 300; ++i) {
    const double t = 0.1 * i;
    Vec2 p;
    if (i <= 150) {  // north up the first leg, wandering a little
      p = Vec2(2.4 * i, 0.3 * std::sin(0.1 * i));
    } else if (i <= 250) {  // a right quarter turn of 40 m radius round (360, 40)
      const double a = 0.5 * geometry::kPi * (i - 150) / 100.0;
      p = Vec2(360.0 + 40.0 * std::sin(a), 40.0 - 40.0 * std::cos(a));
    } else {  // east
      p = Vec2(400.0, 40.0 + 2.4 * (i - 250));
    }
    sim::TelemetrySample s = sample(t, p.x(), p.y(), 50.0 + 0.5 * std::sin(0.05 * i));
    s.active_waypoint = i <= 150 ? 1 : 2;
    s.path_kind = (i > 150 && i < 250) ? flight::PathKind::kOrbit : flight::PathKind::kLine;
    r.telemetry.push_back(s);
  }
  auto event = [&](double t, sim::EventKind k, std::size_t wpi, const std::string& detail) {
    sim::Event e;
    e.t_s = t;
    e.kind = k;
    e.position_ned_m = r.telemetry[static_cast<std::size_t>(t * 10)].position_ned_m;
    e.waypoint = wpi;
    e.detail = detail;
    r.events.push_back(e);
  };
  event(0.0, sim::EventKind::kStart, 1, "start at waypoint 0");
  event(15.0, sim::EventKind::kWaypointSwitch, 2, "corner at waypoint 1, \"arc\" 0");
  sim::FlightSummary& s = r.summary;
  s.min_clearance_m = 12.5;
  s.min_clearance_t_s = 20.0;
  s.min_clearance_position_ned_m = r.telemetry[200].position_ned_m;
  s.max_cross_track_m = 2.25;
  s.rms_cross_track_m = 0.75;
  s.flight_time_s = 30.0;
  s.distance_flown_m = 420.0;
  s.waypoints_reached = 2;
  if (collided) {
    s.collided = true;
    s.collision = sim::Collision{25.0, r.telemetry[250].position_ned_m, "building 12"};
    s.end_reason = "collision";
    event(25.0, sim::EventKind::kCollision, 2, "building 12");
  } else {
    s.completed = true;
    s.end_reason = "finished";
    event(30.0, sim::EventKind::kFinished, 3, "past the last waypoint");
  }
  return r;
}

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

// ------------------------------------------------------------------------------ pictures

bool looks_like_svg(const std::string& s) {
  return (s.rfind("<svg", 0) == 0 || s.rfind("<?xml", 0) == 0) && contains(s, "</svg>");
}

world::World small_city() {
  world::CityParams p;
  p.blocks_per_side = 5;
  return world::generate_city(p);
}

const std::vector<Vec3> kSquare{geometry::ned_from(0, 0, 50), geometry::ned_from(400, 0, 50), geometry::ned_from(400, 400, 50)};

TEST(Pictures, GroundTrack) {
  const world::World w = small_city();
  io::GroundTrackOptions opt;
  opt.title = "hand flight";
  opt.flight_altitude_m = 50.0;
  opt.clearance_m = 5.0;
  io::FlightInfo info;
  info.model = "6dof";
  info.wind_steady_ned_mps = Vec3(0, 3.9, 0);
  opt.info = info;
  const std::string ok = io::render_ground_track_svg(w, hand_flight(false), kSquare, opt);
  EXPECT_TRUE(looks_like_svg(ok));
  EXPECT_TRUE(contains(ok, "<polyline id=\"track\""));
  EXPECT_TRUE(contains(ok, "id=\"planned-legs\""));
  EXPECT_TRUE(contains(ok, "id=\"planned-trajectory\""));
  EXPECT_TRUE(contains(ok, " A "));  // the corner drawn as an SVG arc
  EXPECT_TRUE(contains(ok, "id=\"min-clearance\""));
  EXPECT_TRUE(contains(ok, "id=\"wind-arrow\""));
  EXPECT_TRUE(contains(ok, "id=\"buildings\""));
  EXPECT_TRUE(contains(ok, "id=\"scale-bar\""));
  EXPECT_TRUE(contains(ok, "id=\"north-arrow\""));
  EXPECT_TRUE(contains(ok, "id=\"legend\""));
  EXPECT_FALSE(contains(ok, "id=\"collision\""));

  const std::string hit = io::render_ground_track_svg(w, hand_flight(true), kSquare, opt);
  EXPECT_TRUE(looks_like_svg(hit));
  EXPECT_TRUE(contains(hit, "id=\"collision\""));
  EXPECT_TRUE(contains(hit, "building 12"));

  // No wind anywhere: no arrow.
  sim::FlightResult calm = hand_flight(false);
  for (sim::TelemetrySample& s : calm.telemetry) s.wind_ned_mps = Vec3::Zero();
  EXPECT_FALSE(contains(io::render_ground_track_svg(w, calm, kSquare, {}), "id=\"wind-arrow\""));
}

TEST(Pictures, TheArcTurnsTheWayTheAircraftTurns) {
  // A right turn (north, then east) is clockwise on a north-up map: SVG sweep-flag 1.
  const world::World w = small_city();
  sim::FlightResult r;
  r.planned_trajectory = planning::flown_path(kSquare, 50.0, 1.0);
  const std::string svg = io::render_ground_track_svg(w, r, kSquare, {});
  const std::size_t at = svg.find(" A ");
  ASSERT_NE(at, std::string::npos);
  std::istringstream in(svg.substr(at + 3));
  double rx = 0, ry = 0, rot = 0;
  int large = -1, sweep = -1;
  in >> rx >> ry >> rot >> large >> sweep;
  EXPECT_EQ(sweep, 1);
  // And a left turn counter-clockwise.
  const std::vector<Vec3> left{geometry::ned_from(0, 400, 50), geometry::ned_from(400, 400, 50), geometry::ned_from(400, 0, 50)};
  r.planned_trajectory = planning::flown_path(left, 50.0, 1.0);
  const std::string svg2 = io::render_ground_track_svg(w, r, left, {});
  std::istringstream in2(svg2.substr(svg2.find(" A ") + 3));
  in2 >> rx >> ry >> rot >> large >> sweep;
  EXPECT_EQ(sweep, 0);
}

TEST(Pictures, AltitudeProfile) {
  const world::World w = small_city();
  io::AltitudeProfileOptions opt;
  opt.title = "hand flight";
  const std::string ok = io::render_altitude_profile_svg(w, hand_flight(false), kSquare, opt);
  EXPECT_TRUE(looks_like_svg(ok));
  EXPECT_TRUE(contains(ok, "<polyline id=\"altitude\""));
  EXPECT_TRUE(contains(ok, "id=\"altitude-cmd\""));
  EXPECT_TRUE(contains(ok, "id=\"terrain\""));
  EXPECT_TRUE(contains(ok, "id=\"axes\""));
  EXPECT_TRUE(contains(ok, "id=\"legend\""));
  EXPECT_TRUE(contains(ok, "id=\"waypoint-switches\""));
  EXPECT_TRUE(contains(ok, "distance along the ground track (m)"));
  EXPECT_FALSE(contains(ok, "id=\"collision\""));
  const std::string hit = io::render_altitude_profile_svg(w, hand_flight(true), kSquare, opt);
  EXPECT_TRUE(contains(hit, "id=\"collision\""));

  // A track straight over a building shows its roof.
  const world::Building& b = w.buildings().front();
  const Vec2 c = b.footprint.centroid();
  sim::FlightResult over;
  for (int i = 0; i <= 100; ++i) over.telemetry.push_back(sample(0.1 * i, c.x() - 50.0 + i, c.y(), b.top_alt_m + 20.0));
  const std::string roofs = io::render_altitude_profile_svg(w, over, {}, opt);
  EXPECT_TRUE(contains(roofs, "id=\"roofs\""));
  EXPECT_TRUE(contains(roofs, b.id));
}

TEST(Pictures, NeverThrowAndWriteNoNonFiniteText) {
  const world::World w = small_city();
  // Empty result, empty world.
  const world::World empty;
  for (const world::World* which : {&w, &empty}) {
    const world::World& ww = *which;
    const std::string a = io::render_ground_track_svg(ww, sim::FlightResult{}, {}, {});
    const std::string b = io::render_altitude_profile_svg(ww, sim::FlightResult{}, {}, {});
    EXPECT_TRUE(looks_like_svg(a));
    EXPECT_TRUE(looks_like_svg(b));
    EXPECT_FALSE(contains(a, "id=\"collision\""));
    EXPECT_FALSE(contains(a, "nan") || contains(a, "inf")) << a;
    EXPECT_FALSE(contains(b, "nan") || contains(b, "inf")) << b;
  }
  // NaN everywhere.
  sim::FlightResult r = hand_flight(true);
  for (std::size_t i = 0; i < r.telemetry.size(); i += 7) {
    r.telemetry[i].position_ned_m.x() = kNaN;
    r.telemetry[i].altitude_cmd_m = kNaN;
    r.telemetry[i].terrain_height_m = std::numeric_limits<double>::infinity();
  }
  r.telemetry[3].position_ned_m.z() = kNaN;
  r.telemetry[4].t_s = kNaN;
  r.summary.min_clearance_m = kNaN;
  r.summary.distance_flown_m = std::numeric_limits<double>::infinity();
  r.summary.collision->t_s = kNaN;
  r.planned_trajectory.front().segment.a.x() = kNaN;
  r.events[1].t_s = kNaN;
  std::vector<Vec3> wp = kSquare;
  wp[1].x() = kNaN;
  io::GroundTrackOptions g;
  g.flight_altitude_m = kNaN;
  g.clearance_m = kNaN;
  io::FlightInfo info;
  info.airspeed_mps = kNaN;
  info.wind_steady_ned_mps = Vec3(kNaN, 1, 0);
  info.dt_s = kNaN;
  g.info = info;
  io::AltitudeProfileOptions p;
  p.info = info;
  p.width_px = kNaN;
  const std::string a = io::render_ground_track_svg(w, r, wp, g);
  const std::string b = io::render_altitude_profile_svg(w, r, wp, p);
  EXPECT_TRUE(looks_like_svg(a));
  EXPECT_TRUE(looks_like_svg(b));
  EXPECT_TRUE(contains(a, "id=\"track\""));
  EXPECT_TRUE(contains(a, "id=\"collision\""));
  EXPECT_FALSE(contains(a, "nan")) << around(a, "nan");
  EXPECT_FALSE(contains(a, "inf")) << around(a, "inf");
  EXPECT_FALSE(contains(b, "nan")) << around(b, "nan");
  EXPECT_FALSE(contains(b, "inf")) << around(b, "inf");
}

TEST(Pictures, LongTracksAreDecimated) {
  const world::World w = small_city();
  sim::FlightResult r;
  for (int i = 0; i < 60000; ++i) r.telemetry.push_back(sample(0.01 * i, 0.013 * i, 100.0 + 50.0 * std::sin(0.001 * i), 50.0));
  const std::string a = io::render_ground_track_svg(w, r, {}, {});
  const std::size_t track = a.find("<polyline id=\"track\"");
  ASSERT_NE(track, std::string::npos);
  const std::size_t start = a.find("points=\"", track) + 8;
  const std::string pts = a.substr(start, a.find('"', start) - start);
  EXPECT_GT(pts.size(), 1000u);
  EXPECT_LE(static_cast<std::size_t>(std::count(pts.begin(), pts.end(), ' ')), 5001u);
  EXPECT_LT(io::render_altitude_profile_svg(w, r, {}, {}).size(), 600000u);
}

// ------------------------------------------------------------------------------ reactive pictures

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// The points of the first polyline of this class.
std::size_t polyline_points(const std::string& svg, const std::string& cls) {
  const std::size_t at = svg.find("class=\"" + cls + "\" points=\"");
  if (at == std::string::npos) return 0;
  const std::size_t start = svg.find("points=\"", at) + 8;
  const std::string pts = svg.substr(start, svg.find('"', start) - start);
  return pts.empty() ? 0 : static_cast<std::size_t>(std::count(pts.begin(), pts.end(), ' ')) + 1;
}

// The number written after the first key at or after from (NaN when there is none).
double number_after(const std::string& svg, const std::string& key, std::size_t from = 0) {
  const std::size_t at = svg.find(key, from);
  if (at == std::string::npos) return kNaN;
  return std::stod(svg.substr(at + key.size()));
}

// Where the track starts on the page: the same when the map shows the same part of the world.
std::string map_placement(const std::string& svg) {
  const std::size_t at = svg.find("<circle id=\"track-start\"");
  return at == std::string::npos ? std::string() : svg.substr(at, svg.find(" r=", at) - at);
}

sim::LaserRecord shot(double t, Vec2 from, Vec2 to, bool hit, flight::ReturnKind seen) {
  sim::LaserRecord l;
  l.t_s = t;
  l.origin_ned_m = geometry::ned_from(from.x(), from.y(), 50.0);
  l.end_ned_m = geometry::ned_from(to.x(), to.y(), 45.0);
  l.hit = hit;
  l.seen_as = seen;
  return l;
}

reactive::AvoidanceSide side_of(std::uint32_t point, int side, Vec2 apex, Vec2 end, bool crossed, bool trackable) {
  reactive::AvoidanceSide s;
  s.apex = apex;
  s.end = end;
  s.point = point;
  s.side = side;
  s.crossed = crossed;
  s.trackable = trackable;
  s.track_point = apex + 0.6 * (end - apex);
  s.cost_m = (s.track_point - apex).norm();
  return s;
}

// The hand flight with a pop-up at (200, 0) on the first leg: seen by the laser, avoided to the
// right from t = 6 s (samples 60..100 avoiding), resumed at t = 10 s.
sim::FlightResult reactive_hand_flight() {
  sim::FlightResult r = hand_flight(false);
  for (int i = 60; i <= 100; ++i) {
    sim::TelemetrySample& s = r.telemetry[static_cast<std::size_t>(i)];
    s.position_ned_m.y() += 35.0 * std::sin(geometry::kPi * (i - 60) / 40.0);
    s.avoiding = true;
  }
  using flight::ReturnKind;
  const Vec2 a(120, 0);
  // Three returns from the pop-up's south face, two from mapped buildings, two from below
  // the flight, two misses (one of them a long beam far out of the world) and a dropout.
  r.laser.push_back(shot(5.0, a, Vec2(190, -5), true, ReturnKind::kObstacle));
  r.laser.push_back(shot(5.3, a, Vec2(190, 0), true, ReturnKind::kObstacle));
  r.laser.push_back(shot(5.6, a, Vec2(190, 6), true, ReturnKind::kObstacle));
  r.laser.push_back(shot(5.9, a, Vec2(150, 60), true, ReturnKind::kKnown));
  r.laser.push_back(shot(6.2, a, Vec2(160, -60), true, ReturnKind::kKnown));
  r.laser.push_back(shot(6.5, a, Vec2(170, 20), true, ReturnKind::kBelow));
  r.laser.push_back(shot(6.8, a, Vec2(175, -20), true, ReturnKind::kBelow));
  r.laser.push_back(shot(7.1, a, Vec2(320, 0), false, ReturnKind::kMiss));
  r.laser.push_back(shot(7.4, a, Vec2(3000, 2500), false, ReturnKind::kMiss));
  sim::LaserRecord drop = shot(7.7, a, Vec2(400, 30), false, ReturnKind::kMiss);
  drop.dropout = true;
  r.laser.push_back(drop);

  sim::DecisionRecord avoid;
  avoid.decision.kind = flight::ReactiveDecision::Kind::kAvoid;
  avoid.decision.t_s = 6.0;
  avoid.decision.position_ne_m = Vec2(144, 0);
  avoid.decision.points_considered = 3;
  avoid.points = {Vec2(190, -5), Vec2(190, 0), Vec2(190, 6)};
  const Vec2 apex(100, 0);
  avoid.sides = {side_of(0, -1, apex + Vec2(0, -5), Vec2(190, -32.5), false, true),   // weighed
                 side_of(0, +1, apex + Vec2(0, -5), Vec2(190, 22.5), true, false),    // crossed
                 side_of(1, -1, apex, Vec2(190, -27.5), true, false),                 // crossed
                 side_of(2, -1, apex + Vec2(0, 6), Vec2(190, -21.5), false, false),   // too late
                 side_of(2, +1, apex + Vec2(0, 6), Vec2(190, 33.5), false, true)};    // flown
  avoid.decision.has_side = true;
  avoid.decision.side = avoid.sides.back();
  r.decisions.push_back(avoid);
  sim::DecisionRecord resume;
  resume.decision.kind = flight::ReactiveDecision::Kind::kResume;
  resume.decision.t_s = 10.0;
  resume.decision.position_ne_m = Vec2(240, 0);
  r.decisions.push_back(resume);
  return r;
}

sim::PopupBox popup_at(Vec2 c, double wn, double we, double h) {
  sim::PopupBox p;
  p.center_ne_m = c;
  p.width_n_m = wn;
  p.width_e_m = we;
  p.height_m = h;
  return p;
}

TEST(Pictures, GroundTrackShowsWhyTheAircraftTurned) {
  const world::World w = small_city();
  const sim::FlightResult r = reactive_hand_flight();
  io::GroundTrackOptions opt;
  opt.popups = {popup_at(Vec2(200, 0), 20, 20, 60)};
  const std::string svg = io::render_ground_track_svg(w, r, kSquare, opt);
  ASSERT_TRUE(looks_like_svg(svg));

  // The pop-up, over the map's buildings, named and in the legend.
  EXPECT_EQ(occurrences(svg, "class=\"popup\""), 1u);
  EXPECT_GT(svg.find("id=\"popups\""), svg.find("id=\"buildings\""));
  EXPECT_TRUE(contains(svg, "popup 1: pop-up (not on the map), 20.0 x 20.0 m, roof 60.0 m"));
  EXPECT_TRUE(contains(svg, ">pop-up (not on the map)</text>"));

  // Every beam (the dropout dashed), a dot per return by kind, none for misses and the dropout.
  EXPECT_EQ(occurrences(svg, "class=\"laser-beam"), 10u);
  EXPECT_EQ(occurrences(svg, "class=\"laser-beam dropout\""), 1u);
  EXPECT_EQ(occurrences(svg, "class=\"laser-hit obstacle\""), 3u);
  EXPECT_EQ(occurrences(svg, "class=\"laser-hit known\""), 2u);
  EXPECT_EQ(occurrences(svg, "class=\"laser-hit below\""), 2u);
  EXPECT_EQ(occurrences(svg, "class=\"laser-hit "), 7u);
  EXPECT_TRUE(contains(svg, ">return: new obstacle (3)</text>"));
  EXPECT_TRUE(contains(svg, ">return: on the map</text>"));
  EXPECT_TRUE(contains(svg, ">return: below flight</text>"));
  EXPECT_TRUE(contains(svg, ">laser beam</text>"));

  // The sides weighed, each once, the flown one bold with its r, and the two decisions labelled.
  EXPECT_EQ(occurrences(svg, "class=\"avoid-side\""), 1u);
  EXPECT_EQ(occurrences(svg, "class=\"avoid-side crossed\""), 2u);
  EXPECT_EQ(occurrences(svg, "class=\"avoid-side untrackable\""), 1u);
  EXPECT_EQ(occurrences(svg, "class=\"avoid-side chosen\""), 1u);
  EXPECT_EQ(occurrences(svg, "class=\"avoid-side"), 5u);
  EXPECT_EQ(occurrences(svg, "class=\"track-point\""), 1u);
  EXPECT_EQ(occurrences(svg, "class=\"decision avoid\""), 1u);
  EXPECT_EQ(occurrences(svg, "class=\"decision resume\""), 1u);
  EXPECT_EQ(occurrences(svg, "class=\"decision "), 2u);
  EXPECT_TRUE(contains(svg, ">avoid 6.0 s</text>"));
  EXPECT_TRUE(contains(svg, ">resume 10.0 s</text>"));
  // The flown side's r is where the record says, measured from the pop-up's west edge (east -10 m).
  const reactive::AvoidanceSide& flown = r.decisions[0].decision.side;
  const double cx = number_after(svg, "class=\"track-point\" cx=\"");
  const std::size_t rect = svg.find("class=\"popup\" x=\"");
  ASSERT_NE(rect, std::string::npos);
  const double popup_x = number_after(svg, "x=\"", rect);
  const double scale = number_after(svg, "width=\"", rect) / 20.0;  // px per metre
  EXPECT_NEAR(cx - popup_x, (flown.track_point.y() + 10.0) * scale, 0.2);

  // The stretch flown while avoiding, drawn over the track from the sample before it.
  EXPECT_EQ(occurrences(svg, "class=\"track-avoiding\""), 1u);
  EXPECT_EQ(polyline_points(svg, "track-avoiding"), 42u);
  EXPECT_GT(svg.find("class=\"track-avoiding\""), svg.find("id=\"track\""));
  EXPECT_TRUE(contains(svg, ">flown while avoiding</text>"));
  EXPECT_FALSE(contains(svg, "nan"));

  // The 3.9 km beam does not widen the map; the pop-up does when it stands outside the world.
  sim::FlightResult no_laser = r;
  no_laser.laser.clear();
  EXPECT_EQ(map_placement(svg), map_placement(io::render_ground_track_svg(w, no_laser, kSquare, opt)));
  const std::string plain = io::render_ground_track_svg(w, hand_flight(false), kSquare, {});
  ASSERT_FALSE(map_placement(plain).empty());
  io::GroundTrackOptions far = opt;
  far.popups.push_back(popup_at(Vec2(1500, 1500), 30, 30, 40));
  const std::string wide = io::render_ground_track_svg(w, r, kSquare, far);
  EXPECT_NE(map_placement(wide), map_placement(plain));
  EXPECT_EQ(occurrences(wide, "class=\"popup\""), 2u);
  // Nor when the world has no bounds to clip to: the map is the track's.
  const world::World empty;
  EXPECT_EQ(map_placement(io::render_ground_track_svg(empty, r, kSquare, {})),
            map_placement(io::render_ground_track_svg(empty, no_laser, kSquare, {})));

  // Nothing of it without the record: no pop-ups, shots, sides, decisions or avoiding.
  for (const std::string& none : {plain, io::render_ground_track_svg(empty, sim::FlightResult{}, {}, {})}) {
    for (const char* what : {"class=\"popup\"", "laser-beam", "laser-hit", "avoid-side", "class=\"decision", "track-point",
                             "track-avoiding", "id=\"popups\"", "id=\"decisions\"", "pop-up", "return:", "laser beam",
                             "flown while avoiding"})
      EXPECT_FALSE(contains(none, what)) << what;
  }
}

TEST(Pictures, DecisionLabelsDoNotOverprintEachOther) {
  const world::World w = small_city();
  sim::FlightResult r = hand_flight(false);
  // Three decisions a metre apart and one far away: two labels.
  for (const double north : {100.0, 101.0, 102.0, 300.0}) {
    sim::DecisionRecord d;
    d.decision.kind = flight::ReactiveDecision::Kind::kSwitch;
    d.decision.t_s = north / 10.0;
    d.decision.position_ne_m = Vec2(north, 0);
    r.decisions.push_back(d);
  }
  const std::string svg = io::render_ground_track_svg(w, r, kSquare);
  EXPECT_EQ(occurrences(svg, "class=\"decision switch\""), 4u);
  EXPECT_EQ(occurrences(svg, "decision-label"), 2u);
  EXPECT_TRUE(contains(svg, ">switch 10.0 s</text>"));
  EXPECT_TRUE(contains(svg, ">switch 30.0 s</text>"));
}

TEST(Pictures, ManyDecisionsAndShotsStayLegible) {
  const world::World w = small_city();
  sim::FlightResult r = hand_flight(false);
  // 25 decisions with three sides each: all 25 flown sides, the others for the first six only.
  for (int k = 0; k < 25; ++k) {
    sim::DecisionRecord d;
    d.decision.kind = k == 0 ? flight::ReactiveDecision::Kind::kAvoid : flight::ReactiveDecision::Kind::kSwitch;
    d.decision.t_s = 1.0 + 0.5 * k;
    d.decision.position_ne_m = Vec2(60.0 * k, 0);  // far enough apart that their labels do not overlap
    const Vec2 apex(60.0 * k, 0);
    d.sides = {side_of(0, -1, apex, apex + Vec2(90, -27.5), true, false), side_of(0, +1, apex, apex + Vec2(90, 27.5), false, false),
               side_of(1, +1, apex, apex + Vec2(90, 30), false, true)};
    d.decision.has_side = true;
    d.decision.side = d.sides.back();
    r.decisions.push_back(d);
  }
  // 1000 shots, every other one an obstacle return, the rest returns from the map.
  for (int i = 0; i < 1000; ++i)
    r.laser.push_back(shot(0.03 * i, Vec2(0.3 * i, 0), Vec2(0.3 * i + 100, 10.0 * std::sin(i)), true,
                           i % 2 == 0 ? flight::ReturnKind::kObstacle : flight::ReturnKind::kKnown));
  io::GroundTrackOptions opt;
  opt.max_laser_beams = 100;
  const std::string svg = io::render_ground_track_svg(w, r, kSquare, opt);
  EXPECT_EQ(occurrences(svg, "class=\"avoid-side chosen\""), 25u);
  EXPECT_EQ(occurrences(svg, "class=\"avoid-side crossed\""), 6u);
  EXPECT_EQ(occurrences(svg, "class=\"avoid-side untrackable\""), 6u);
  EXPECT_EQ(occurrences(svg, "class=\"track-point\""), 25u);
  EXPECT_EQ(occurrences(svg, "class=\"decision switch\""), 24u);
  EXPECT_EQ(occurrences(svg, "decision-label"), 6u);
  EXPECT_TRUE(contains(svg, ">switch 3.5 s</text>"));
  EXPECT_FALSE(contains(svg, ">switch 4.0 s</text>"));
  // Beams every tenth shot; every obstacle return, the map's returns only with their beams.
  EXPECT_EQ(occurrences(svg, "class=\"laser-beam\""), 100u);
  EXPECT_EQ(occurrences(svg, "class=\"laser-hit obstacle\""), 500u);
  EXPECT_EQ(occurrences(svg, "class=\"laser-hit known\""), 0u);  // the tenth shots are all even
  // Non-finite records are left out, and write no "nan".
  r.laser[0].end_ned_m.x() = kNaN;
  r.laser[10].origin_ned_m.y() = std::numeric_limits<double>::infinity();
  r.decisions[0].decision.position_ne_m.x() = kNaN;
  r.decisions[1].decision.side.track_point.y() = kNaN;
  r.decisions[2].sides[0].end.x() = kNaN;
  r.decisions[3].decision.course_rad = kNaN;
  r.decisions[4].decision.t_s = kNaN;
  opt.popups = {popup_at(Vec2(kNaN, 0), 20, 20, 60), popup_at(Vec2(50, 50), -3, 20, 60)};
  const std::string bad = io::render_ground_track_svg(w, r, kSquare, opt);
  EXPECT_TRUE(looks_like_svg(bad));
  EXPECT_FALSE(contains(bad, "nan")) << around(bad, "nan");
  EXPECT_FALSE(contains(bad, "inf")) << around(bad, "inf");
  EXPECT_EQ(occurrences(bad, "class=\"popup\""), 0u);
  EXPECT_EQ(occurrences(bad, "class=\"laser-beam\""), 98u);
  EXPECT_EQ(occurrences(bad, "class=\"laser-hit obstacle\""), 499u);
  EXPECT_EQ(occurrences(bad, "class=\"decision "), 24u);
  EXPECT_EQ(occurrences(bad, "class=\"track-point\""), 24u);
  EXPECT_EQ(occurrences(bad, "class=\"avoid-side crossed\""), 5u);
}

TEST(Pictures, AltitudeProfileShowsPopUpsAndAvoiding) {
  const world::World empty;  // flat ground at 0
  sim::FlightResult r;
  for (int i = 0; i <= 100; ++i) {
    sim::TelemetrySample s = sample(0.1 * i, 2.0 * i, 0.0, 80.0);
    s.avoiding = i >= 30 && i <= 70;
    r.telemetry.push_back(s);
  }
  io::AltitudeProfileOptions opt;
  opt.popups = {popup_at(Vec2(100, 0), 20, 20, 60), popup_at(Vec2(100, 300), 20, 20, 90)};  // one under the track
  const std::string svg = io::render_altitude_profile_svg(empty, r, {}, opt);
  EXPECT_TRUE(looks_like_svg(svg));
  EXPECT_EQ(occurrences(svg, "class=\"popup-roof\""), 1u);
  EXPECT_TRUE(contains(svg, "popup 1: pop-up, roof 60.0 m"));
  EXPECT_FALSE(contains(svg, "popup 2"));
  EXPECT_TRUE(contains(svg, ">pop-up under the track</text>"));
  EXPECT_FALSE(contains(svg, ">building under the track</text>"));
  EXPECT_EQ(occurrences(svg, "class=\"avoiding\""), 1u);
  EXPECT_TRUE(contains(svg, ">flown while avoiding</text>"));
  // The pop-up's block spans the samples inside it: north 90..110 m, x from 89 to 111 m.
  const std::size_t at = svg.find("class=\"popup-roof\" x=\"");
  ASSERT_NE(at, std::string::npos);
  const double x = number_after(svg, "x=\"", at);
  const double width = number_after(svg, "width=\"", at);
  const std::size_t shade = svg.find("class=\"avoiding\" x=\"");
  ASSERT_NE(shade, std::string::npos);
  const double sx = number_after(svg, "x=\"", shade);
  const double sw = number_after(svg, "width=\"", shade);
  // Both in the plot's pixels, 200 m long: the shade spans 59..141 m, the roof 89..111 m.
  EXPECT_NEAR(width / sw, 22.0 / 82.0, 0.01);
  EXPECT_NEAR((x - sx) / sw, 30.0 / 82.0, 0.01);

  // None of it without pop-ups and avoiding.
  for (sim::TelemetrySample& s : r.telemetry) s.avoiding = false;
  const std::string plain = io::render_altitude_profile_svg(empty, r, {}, {});
  EXPECT_FALSE(contains(plain, "popup-roof"));
  EXPECT_FALSE(contains(plain, "class=\"avoiding\""));
  EXPECT_FALSE(contains(plain, "pop-up"));
  EXPECT_FALSE(contains(plain, "flown while avoiding"));
}

}  // namespace
