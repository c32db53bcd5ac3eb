#pragma once
// A map of a plan as an SVG picture: north up, equal scale, buildings shaded by roof altitude,
// terrain underneath, the RRT tree, the raw and smoothed paths and the kappa-trajectory the
// aircraft flies (paper §III.C), with title, legend, scale bar and north arrow.
#include <cstddef>
#include <string>

#include "mavoid/planning/rrt.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::report {

struct SvgOptions {
  double map_size_px = 1000.0;        // the map's longer side
  double margin_px = 40.0;            // round the map
  std::string title;                  // first title line; a summary of the plan follows it
  bool draw_tree = true;
  std::size_t max_tree_edges = 50000; // the first this many parent-child edges are drawn
  bool draw_raw_path = true;
  bool number_waypoints = true;
  std::size_t max_terrain_cells = 200;  // per side of the terrain raster
};

// flight gives the turn radius and kappa of the flown trajectory (planning::flown_path) and,
// in constant-altitude mode, the flight altitude (altitude_m, or when that is 0 the first
// waypoint's altitude): buildings whose roof plus clearance_m lies below it are drawn pale and
// hatched, as ones the aircraft may overfly. Never throws; non-finite points are skipped.
std::string render_plan_svg(const world::World& world, const planning::PlanResult& result,
                            const planning::FlightConstraints& flight, const SvgOptions& options = {});

}  // namespace mavoid::report
