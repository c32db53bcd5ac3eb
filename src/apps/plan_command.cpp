#include "plan_command.hpp"

#include "cli_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mavoid/io/atomic_file.hpp"
#include "mavoid/world/geodetic.hpp"
#include "mavoid/io/path_export.hpp"
#include "mavoid/io/world_json.hpp"
#include "mavoid/report/plan_svg.hpp"

namespace mavoid::apps {

namespace fs = std::filesystem;
using geometry::deg_to_rad;
using geometry::Box2;
using geometry::Vec2;
using geometry::Vec3;

const std::vector<const char*> kCityOptions = {"--street-width", "--building-width", "--blocks", "--mean-height",
                                               "--height-sd", "--built-fraction", "--city-seed"};

void add_world_options(CLI::App& app, WorldOptions& o) {
  CLI::Option* world_file =
      app.add_option("--world", o.world_file, "world file (JSON, as written to OUT/world.json)");
  CLI::Option* dem = app.add_option("--dem", o.dem_files,
                                    "terrain raster read by GDAL (GeoTIFF, ESRI ASCII grid, ...); repeat for adjacent tiles");
  CLI::Option* buildings =
      app.add_option("--buildings", o.buildings_file, "building footprints read by GDAL/OGR (GeoJSON, GeoPackage, OSM)");
  world_file->excludes(dem)->excludes(buildings);
  app.add_option("--origin", o.origin, "WGS-84 origin of the local frame, LAT,LON[,ALT] in degrees and metres")
      ->check(CLI::Validator(
          [](const std::string& text) { return text.empty() ? std::string("expected LAT,LON[,ALT], not an empty value") : std::string(); },
          "LAT,LON[,ALT]"));
  app.add_option("--dem-spacing", o.dem_spacing_m,
                 "plan over a grid of posts this many metres apart that bounds the DEM from above (faster, never "
                 "optimistic; the simulator still flies the DEM itself); 0 plans over the DEM");
  app.add_option("--default-building-height", o.default_building_height_m,
                 "height of footprints with neither a height nor a levels attribute, m")->capture_default_str();
  world::CityParams& c = o.city;
  app.add_option("--street-width", c.street_width_m, "generated city: street width, m")->capture_default_str();
  app.add_option("--building-width", c.building_width_m, "generated city: building width, m")->capture_default_str();
  app.add_option("--blocks", c.blocks_per_side, "generated city: blocks per side")->capture_default_str();
  app.add_option("--mean-height", c.mean_height_m, "generated city: mean building height, m")->capture_default_str();
  app.add_option("--height-sd", c.height_sd_m, "generated city: building height standard deviation, m")->capture_default_str();
  app.add_option("--built-fraction", c.built_fraction, "generated city: fraction of blocks built, 0..1")->capture_default_str();
  app.add_option("--city-seed", c.seed, "generated city: seed")->capture_default_str();
  // A city option beside a world read from files would be silently ignored: refuse the pair.
  for (const char* name : kCityOptions)
    for (CLI::Option* from_file : {world_file, dem, buildings}) from_file->excludes(app.get_option(name));
}

void add_plan_options(CLI::App& app, PlanOptions& o) {
  add_world_options(app, o.world);
  planning::PlannerParams& p = o.planner;
  app.add_option("--start", o.start, "start N,E,ALT in metres (default: the city's south-west intersection at 50 m)");
  app.add_option("--goal", o.goal, "goal N,E,ALT in metres (default: the city's north-east intersection at 50 m)");
  app.add_option("--mode", o.mode, "altitude mode (§III.D)")
      ->check(CLI::IsMember([] {
        std::vector<std::string> names;
        for (const planning::AltitudeMode m : planning::kAltitudeModes) names.emplace_back(planning::to_string(m));
        return names;
      }()))
      ->capture_default_str();
  app.add_option("--turn-radius", p.flight.turn_radius_m, "minimum turn radius, m")->capture_default_str();
  app.add_option("--kappa", p.flight.kappa, "kappa of the corner trajectories, 0 (over the waypoint) to 1 (fillet)")->capture_default_str();
  app.add_option("--max-turn", o.max_turn_deg, "largest heading change at a waypoint, deg (default 114.6)");
  app.add_option("--max-climb", o.max_climb_deg, "steepest climb, deg (default 14.9)");
  app.add_option("--max-descent", o.max_descent_deg, "steepest descent, deg (default 14.9)");
  app.add_option("--start-heading", o.start_heading_deg,
                 "heading at the start, deg from north towards east (default: none, the first leg is free)");
  app.add_option("--clearance", p.flight.clearance_m, "margin kept from obstacles round every leg and corner, m")->capture_default_str();
  app.add_option("--altitude", p.flight.altitude_m, "constant-altitude mode: altitude, m (default: the start's)");
  app.add_option("--height-agl", p.flight.height_agl_m, "constant-height mode: height above ground, m (default: the start's)");
  app.add_option("--step", p.step_m, "RRT step, m (default: two turn radii)");
  app.add_option("--goal-bias", p.goal_bias, "probability of sampling the goal")->capture_default_str();
  app.add_option("--max-iterations", p.max_iterations, "iteration budget")->capture_default_str();
  app.add_option("--seed", o.seed, "planner seed")->capture_default_str();
  app.add_option("--time-limit", o.time_limit_s, "time budget, s, in (0, 1e6]")->capture_default_str();
  app.add_flag("--anytime", p.anytime, "keep improving until the budget ends; return the shortest path found");
  app.add_flag("--no-smooth", [&p](std::int64_t) { p.smooth = false; }, "skip path smoothing (§III.D)");
  app.add_option("--out", o.out_dir, "output folder: new, empty, or an earlier output of mavoid's (its manifest.json)")
      ->capture_default_str();
  app.add_flag("--force", o.force, "replace --out even when it is a folder or file that mavoid did not write "
                                   "(never a folder that holds this run's inputs)");
  app.add_flag("--quiet", o.quiet, "print nothing but errors");
}

world::GeoOrigin parse_origin(const std::string& text) {
  const auto v = parse_numbers(text, 2, 3);
  if (!v || std::abs((*v)[0]) > 90.0 || std::abs((*v)[1]) > 180.0)
    throw BadInput{fmt::format("--origin '{}': expected LAT,LON[,ALT] with |LAT| <= 90 and |LON| <= 180", text)};
  return world::GeoOrigin{(*v)[0], (*v)[1], v->size() > 2 ? (*v)[2] : 0.0};
}

ground::WorldSources world_sources(const WorldOptions& o) {
  ground::WorldSources w;
  w.world_file = o.world_file;
  w.dem_files = o.dem_files;
  w.buildings_file = o.buildings_file;
  if (!o.origin.empty()) w.origin = parse_origin(o.origin);
  w.dem_spacing_m = o.dem_spacing_m;
  w.default_building_height_m = o.default_building_height_m;
  w.city = o.city;
  return w;
}

void check_planning_grid(const ground::LoadedWorld& lw, planning::AltitudeMode mode) {
  if (lw.planning && mode == planning::AltitudeMode::kConstantHeight)
    throw BadInput{"--dem-spacing does not apply to --mode constant-height: the aircraft holds its height over the "
                   "raster itself, so a planning grid above the raster would check the buildings beside its path too "
                   "high; plan over the raster (leave --dem-spacing out)"};
}

void check_time_limit(double time_limit_s) {
  if (!(time_limit_s > 0.0 && time_limit_s <= kMaxTimeLimitS))
    throw BadInput{fmt::format("--time-limit {} is out of range (0, {:g}] s", time_limit_s, kMaxTimeLimitS)};
}

TimedPlan plan_within(const world::World& w, const Vec3& start, const Vec3& goal,
                      const planning::PlannerParams& params, std::uint64_t seed, double time_limit_s) {
  geometry::Rng rng(seed);
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  // Bounded so that the deadline cannot overflow the clock's 64-bit nanoseconds (2.9e2 years).
  const double budget_s = std::min(time_limit_s, kMaxTimeLimitS);
  const Clock::time_point deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget_s));
  TimedPlan out;
  planning::PlanBudget budget{[&] { return Clock::now() >= deadline; },
                              [&] { out.first_path_s = std::chrono::duration<double>(Clock::now() - t0).count(); }};
  out.result = planning::plan_path(w, start, goal, params, rng, budget);
  out.planning_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

int run_plan(const PlanOptions& o) {
  return run_command("plan", [&]() -> int {
    ground::LoadedWorld lw = ground::load_world(world_sources(o.world));
    if (!lw.error.empty()) {
      std::cerr << "mavoid plan: " << lw.error << "\n";
      return 2;
    }
    const world::World& w = *lw.world;
    if (!o.quiet)
      for (const std::string& n : lw.notes) std::cerr << "mavoid plan: note: " << n << "\n";

    planning::PlannerParams params = o.planner;
    params.flight.mode = planning::altitude_mode_from_name(o.mode).value();  // the option took only a mode's name
    if (o.max_turn_deg) params.flight.max_turn_rad = deg_to_rad(*o.max_turn_deg);
    if (o.max_climb_deg) params.flight.max_climb_rad = deg_to_rad(*o.max_climb_deg);
    if (o.max_descent_deg) params.flight.max_descent_rad = deg_to_rad(*o.max_descent_deg);
    if (o.start_heading_deg) {
      if (!std::isfinite(*o.start_heading_deg)) throw BadInput{"--start-heading: expected a finite angle in degrees"};
      params.flight.start_heading_rad = deg_to_rad(*o.start_heading_deg);
    }
    check_time_limit(o.time_limit_s);
    check_planning_grid(lw, params.flight.mode);
    if (std::string why = planning::validate(params); !why.empty()) {
      std::cerr << "mavoid plan: " << why << "\n";
      return 2;
    }
    params.step_m = planning::step_used_m(params);  // so that path.json records the step used

    Vec3 start, goal;
    if (!o.start.empty()) {
      start = parse_point(o.start, "--start");
    } else if (lw.generator) {
      start = world::city_default_start(*lw.generator);
    } else {
      throw BadInput{"--start is required unless the world is a generated city"};
    }
    if (!o.goal.empty()) {
      goal = parse_point(o.goal, "--goal");
    } else if (lw.generator) {
      goal = world::city_default_goal(*lw.generator);
    } else {
      throw BadInput{"--goal is required unless the world is a generated city"};
    }

    OutputFolder out(o.out_dir, lw.inputs, o.force);
    const TimedPlan timed = plan_within(lw.planning_world(), start, goal, params, o.seed, o.time_limit_s);
    const planning::PlanResult& result = timed.result;
    const double planning_s = timed.planning_s;
    const double first_path_s = timed.first_path_s;

    const world::GeoOrigin origin = w.origin() ? *w.origin() : ground::kDefaultOrigin;
    const world::LocalFrame frame(origin);
    nlohmann::json extra;
    extra["planning_time_s"] = planning_s;
    extra["time_to_first_path_s"] = first_path_s >= 0.0 ? nlohmann::json(first_path_s) : nlohmann::json(nullptr);
    extra["seed"] = o.seed;
    extra["time_limit_s"] = o.time_limit_s;
    extra["world"] = o.world.world_file.empty() ? (lw.generator ? "generated city" : "imported") : o.world.world_file;
    extra["origin"] = {{"lat_deg", origin.lat_deg}, {"lon_deg", origin.lon_deg}, {"alt_m", origin.alt_m}};
    out.write("world.json", io::world_to_json(w, lw.generator));
    out.write("path.json", io::path_json(result, params, extra));
    report::SvgOptions svg;
    svg.title = fmt::format("mavoid plan: {}", planning::to_string(result.status));
    out.write("plan.svg", report::render_plan_svg(w, result, result.flight, svg));
    std::string exported;
    if (result.found()) {
      const io::MissionFiles files = io::mission_files(result.waypoints, result.flight, w.terrain(), frame);
      out.write("path.plan", files.plan);
      exported = ",path.plan";
      if (!files.plan_amsl.empty()) {
        out.write("path-amsl.plan", files.plan_amsl);
        exported += ",path-amsl.plan";
        if (!o.quiet)
          std::cerr << fmt::format("mavoid plan: note: path.plan holds the waypoints at {:g} m above the ground (terrain "
                                   "frame, for autopilots with terrain data); path-amsl.plan holds them above mean sea "
                                   "level with {} more points where a straight leg would pass closer than {:g} m to the "
                                   "ground{}\n",
                                   result.flight.height_agl_m, files.amsl_points_added, result.flight.clearance_m,
                                   files.amsl_legs_lifted > 0 ? fmt::format(" ({} short legs raised above it)", files.amsl_legs_lifted) : "");
      }
      out.write("path.kml", files.kml);
      exported += ",path.kml";
    }
    const bool written = out.commit(result.found() ? io::RunOutcome::kSucceeded : io::RunOutcome::kFailed);
    if (!o.quiet) {
      if (result.found()) {
        std::cout << fmt::format("found a path: {} waypoints (the tree's path had {}), {:.1f} m, in {:.2f} ms; tree of {} nodes\n",
                                 result.waypoints.size(), result.raw_waypoints.size(), result.length_m,
                                 1e3 * planning_s, result.tree.size());
      } else {
        std::cout << fmt::format("{}: {}\n", planning::to_string(result.status), result.message);
      }
      if (written)
        std::cout << "wrote " << out.target().string() << "/{world.json,path.json,plan.svg" << exported << ",manifest.json}\n";
      else
        std::cout << "kept the earlier output in " << out.target().string() << " as it was: a failed run replaces none\n";
    }
    if (result.status == planning::PlanStatus::kInvalidParameters) return 2;
    return result.found() ? 0 : 1;
  });
}

}  // namespace mavoid::apps
