#pragma once
// The world a run flies in, assembled from its sources: a world file (with the rasters it
// names), terrain rasters and building footprints read through GDAL, or a generated city of
// the paper's kind (§VI.A). The same assembly serves the command line and the scenario files,
// and any ground station that loads a world.
#include <optional>
#include <string>
#include <vector>

#include "mavoid/io/scenario.hpp"
#include "mavoid/world/city.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::ground {

// BYU campus, Provo, Utah, where the paper flew (§VII): the origin of generated cities, so that
// their waypoints can be written as GPS coordinates.
inline constexpr world::GeoOrigin kDefaultOrigin{40.2466, -111.6493, 1400.0};

// Where the world comes from. At most one of world_file and (dem_files, buildings_file); with
// neither, the generated city.
struct WorldSources {
  std::string world_file;                  // world JSON, as written to OUT/world.json
  std::vector<std::string> dem_files;      // terrain rasters (adjacent tiles)
  std::string buildings_file;              // footprints: GeoJSON, GeoPackage, OSM
  std::optional<world::GeoOrigin> origin;  // WGS-84 origin of the local frame; |lat| <= 90, |lon| <= 180
  // > 0: the planner flies over a grid of posts this far apart that bounds the DEM from above;
  // 0 plans over the DEM itself. [0, 10000] m, for a DEM only.
  double dem_spacing_m = 0.0;
  double default_building_height_m = 10.0;  // footprints with neither a height nor levels
  world::CityParams city;                   // the generated city's shape
};

// The world source a scenario names.
WorldSources world_sources_of(const io::Scenario& scenario);

// A world built from its sources, or the reason it could not be.
struct LoadedWorld {
  std::optional<world::World> world;  // the truth: what the simulator flies in
  // With dem_spacing_m, the same world over a coarser terrain that bounds the raster from
  // above (world::upper_bound_grid), for the planner; else empty and the planner uses world.
  std::optional<world::World> planning;
  [[nodiscard]] const world::World& planning_world() const { return planning ? *planning : *world; }
  std::optional<world::CityParams> generator;  // set when the world is a generated city
  std::string error;                           // names the file, field or option, and the range
  std::vector<std::string> notes;
  std::vector<std::string> inputs;  // every file read, so that no output folder swallows one
};

// Never throws for bad input: the reason is in error.
LoadedWorld load_world(const WorldSources& sources);

}  // namespace mavoid::ground
