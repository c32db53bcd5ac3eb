#pragma once
// `mavoid plan`: the a priori planner of paper §III from the command line.
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mavoid/ground/world_sources.hpp"
#include "mavoid/planning/rrt.hpp"
#include "mavoid/world/city.hpp"

namespace mavoid::apps {

// Where the world comes from, as given on the command line (shared with later commands);
// ground::WorldSources once parsed.
struct WorldOptions {
  std::string world_file;                 // --world
  std::vector<std::string> dem_files;     // --dem (repeatable: adjacent tiles)
  std::string buildings_file;             // --buildings (GeoJSON, GeoPackage, OSM)
  std::string origin;                     // --origin LAT,LON[,ALT]
  double dem_spacing_m = 0.0;
  double default_building_height_m = 10.0;
  world::CityParams city;                 // --street-width ... --city-seed
};

struct PlanOptions {
  WorldOptions world;
  std::string start;  // N,E,ALT
  std::string goal;
  std::string mode = planning::to_string(planning::AltitudeMode::kConstantAltitude);
  // Unset: the planner's defaults. Set: used as given (0 is a value, not "the default").
  std::optional<double> max_turn_deg;
  std::optional<double> max_climb_deg;
  std::optional<double> max_descent_deg;
  std::optional<double> start_heading_deg;
  planning::PlannerParams planner;
  std::uint64_t seed = 1;
  double time_limit_s = 1.0;
  std::string out_dir = "out/plan";
  bool force = false;  // --force: replace a folder or file that is not mavoid's output
  bool quiet = false;
};

void add_world_options(CLI::App& app, WorldOptions& o);
// The options that shape a generated city, which apply to no other world.
extern const std::vector<const char*> kCityOptions;
void add_plan_options(CLI::App& app, PlanOptions& o);

// Exit codes: 0 path found; 1 no path (start or goal invalid, or none within the budget);
// 2 bad input (options or files), with a message on stderr naming what and where.
int run_plan(const PlanOptions& o);

// The planner's wall-clock budget: (0, kMaxTimeLimitS] s (about 11.6 days); throws BadInput.
inline constexpr double kMaxTimeLimitS = 1e6;
void check_time_limit(double time_limit_s);

// The planner run against the wall clock: a time budget, and when the first path came.
struct TimedPlan {
  planning::PlanResult result;
  double planning_s = 0.0;
  double first_path_s = -1.0;  // -1: no path
};
TimedPlan plan_within(const world::World& w, const geometry::Vec3& start, const geometry::Vec3& goal,
                      const planning::PlannerParams& params, std::uint64_t seed, double time_limit_s);

// --origin LAT,LON[,ALT]; throws BadInput naming the option.
world::GeoOrigin parse_origin(const std::string& text);
// The world's sources as given, the origin parsed.
ground::WorldSources world_sources(const WorldOptions& o);
// A planning grid (--dem-spacing) does not go with a height-above-ground mission; throws BadInput.
void check_planning_grid(const ground::LoadedWorld& lw, planning::AltitudeMode mode);

}  // namespace mavoid::apps
