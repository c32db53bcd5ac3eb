#pragma once
// The world file: bounds, optional geodetic origin, terrain and buildings as JSON.
//
//   {"format": "mavoid-world", "version": 1,
//    "description": "free text (optional)",
//    "bounds": {"north_min_m", "north_max_m", "east_min_m", "east_max_m", "alt_min_m", "alt_max_m"},
//    "origin": {"lat_deg", "lon_deg", "alt_m"},                        (optional)
//    "terrain": {"type": "flat", "height_m": 0}
//             | {"type": "grid", "north_of_row0_m", "east_of_col0_m", "spacing_north_m",
//                "spacing_east_m", "rows", "cols", "heights_m": [rows * cols, row 0 north]}
//             | {"type": "dem", "paths": ["tile1.tif", ...]},
//    "buildings": [{"id", "footprint": [[north_m, east_m], ...], "base_alt_m", "top_alt_m"}],
//    "generator": {"type": "city", <every CityParams field>}}          (optional)
//
// Altitudes are up, in metres of the local frame (world::GeoOrigin::alt_m is its zero).
// Unknown fields are errors, so that a misspelt name is not silently ignored.
#include <optional>
#include <string>
#include <vector>

#include "mavoid/world/city.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::io {

// Largest |coordinate| or |altitude| accepted, metres: beyond a few thousand kilometres a
// local tangent plane means nothing, and the bound keeps the spatial index's arithmetic finite
// on hostile input.
inline constexpr double kMaxWorldCoordinate_m = 1.0e7;

// Text of the world file. generator, when given, records the parameters that made the world,
// so that the file says how to make it again.
std::string world_to_json(const world::World& world,
                          const std::optional<world::CityParams>& generator = std::nullopt);

struct WorldReadResult {
  // Set on success. For a "dem" terrain the world has flat terrain at 0, standing in until
  // the caller loads the rasters, and has not been checked against any terrain: the caller loads dem_paths with io::load_dem,
  // builds World(bounds, Terrain::from_grid(grid), buildings, origin) and calls
  // world::validate on it.
  std::optional<world::World> world;
  // Empty on success; otherwise "<file>: <field path>: <what is wrong and the allowed range>".
  std::string error;
  // The DEM tiles of a "dem" terrain, as written (read_world_json) or resolved against the
  // world file's folder (load_world_file); empty for flat and grid terrain.
  std::vector<std::string> dem_paths;
  // The "generator" block, when present and valid.
  std::optional<world::CityParams> generator;
  [[nodiscard]] bool ok() const { return world.has_value(); }
};

// Parses and validates the text of a world file; file_name only labels the messages. Never
// throws, whatever the input.
WorldReadResult read_world_json(const std::string& text, const std::string& file_name);

// Reads the file at path and parses it; relative DEM paths are taken relative to the file's
// folder. Never throws.
WorldReadResult load_world_file(const std::string& path);

}  // namespace mavoid::io
