#pragma once
// Building footprints from vector files (GeoJSON, GeoPackage, OpenStreetMap XML/PBF, anything
// GDAL's OGR reads) into the world layer's prisms.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mavoid/world/building.hpp"
#include "mavoid/world/terrain.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::io {

struct FootprintImportParams {
  double default_height_m = 10.0;    // when a footprint says nothing about its height
  double metres_per_level = 3.0;     // storey height for the levels attribute
  std::string height_attribute = "height";          // OSM key height=*
  std::string levels_attribute = "building:levels";  // OSM key building:levels=*
  // Keep only features tagged as buildings (a "building" attribute that is set and not "no"),
  // when the file has such an attribute at all; a file without one is taken to hold nothing
  // but footprints.
  bool only_buildings = true;
};

struct FootprintLoadResult {
  std::vector<world::Building> buildings;
  std::optional<world::GeoOrigin> origin;  // the origin the footprints are tied to, if any
  std::string error;                       // names the file and what is wrong
  std::size_t skipped = 0;                 // rings dropped, each with a warning
  std::vector<std::string> warnings;
  // Where each building's height came from.
  std::size_t heights_from_attribute = 0;
  std::size_t heights_from_levels = 0;
  std::size_t heights_by_default = 0;
  [[nodiscard]] bool ok() const { return error.empty(); }
};

// Reads every polygon feature of every layer (for OSM files only the "multipolygons" layer).
// Geometry in a CRS goes to WGS-84 and then to the local frame of the origin; when no origin
// is given it is the centre of the bounding box of all footprints, at altitude 0. A layer
// without a CRS is taken to be in local metres (x east, y north) and the origin passes
// through unchanged.
//
// Height: the height attribute when it parses as a length (parse_length_m), else levels x
// metres_per_level, else default_height_m. Attributes are looked up as fields first, then in
// OSM's "other_tags" field. Base altitude: the terrain's height at the footprint's centroid
// when terrain is given, else 0; top = base + height.
//
// Each outer ring of a (multi)polygon becomes one building; holes (courtyards) are dropped,
// since the world layer's prisms have simple footprints without holes, so a courtyard is
// treated as built up. Rings with fewer than 3 distinct vertices, no area, or crossing edges
// are skipped with a warning.
FootprintLoadResult load_footprints(const std::string& path,
                                    std::optional<world::GeoOrigin> origin,
                                    const world::Terrain* terrain,
                                    const FootprintImportParams& params = {});

// A length in metres from text such as "12", "12.5 m", "12,5", "40 ft", "40'", "12'6\"" (the
// forms of the OSM wiki's "Map features/Units"); nullopt when the text is not a length.
std::optional<double> parse_length_m(std::string_view text);

// The key-value pairs of GDAL's OSM "other_tags" field, "k1"=>"v1","k2"=>"v2", where a
// backslash inside the quotes escapes the next character.
std::map<std::string, std::string> parse_osm_other_tags(std::string_view text);

}  // namespace mavoid::io
