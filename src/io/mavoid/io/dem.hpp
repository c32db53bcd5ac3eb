#pragma once
// Digital elevation models from raster files (GeoTIFF, ESRI ASCII grid, anything GDAL reads)
// into the world layer's HeightGrid.
#include <optional>
#include <string>
#include <vector>

#include "mavoid/world/terrain.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::io {

// The most posts a terrain may hold (native or resampled): 4e7, about 640 MB while loading;
// a 1-arc-second tile of 3601 x 3601 posts is 1.3e7.
inline constexpr double kMaxDemCells = 4e7;

struct DemLoadResult {
  std::optional<world::HeightGrid> grid;     // set on success
  std::optional<world::GeoOrigin> origin;    // the origin the grid is tied to, if any
  std::string error;                         // names the file(s) and what is wrong
  std::vector<std::string> warnings;         // e.g. edge rows and columns cropped
  [[nodiscard]] bool ok() const { return grid.has_value(); }
};

// Reads band 1 of one raster, or of several adjacent tiles mosaicked together (same CRS).
//
// Georeferenced rasters (with a CRS) are warped, bilinear, into an azimuthal equidistant
// projection centred on the origin, whose metres east and north are the local frame's to
// within millimetres over tens of kilometres. The origin defaults to the raster's centre at
// altitude 0. Heights become local altitudes: value - origin.alt_m, taking the DEM's vertical
// datum to be the ellipsoid (the geoid undulation, tens of metres, is not applied).
//
// A raster without a CRS is taken to be in local metres already (x east, y north, values
// local altitudes); the origin passes through unchanged and may be absent.
//
// spacing_m = 0 keeps the native post spacing (for warped rasters GDAL's estimate of it);
// otherwise the grid is resampled, bilinear, to square posts spaced spacing_m apart.
//
// Nodata and mosaic gaps are accepted only in a band that reaches the edge (a tile's nodata
// frame, the corners a warp leaves empty); the grid is then cropped to the largest fully
// valid rectangle and a warning says how much was cut. Nodata enclosed by valid cells, NaN
// values, rotated or sheared geotransforms, unreadable files and empty rasters give an error.
// GDAL's own messages go into error and warnings, never to stderr.
DemLoadResult load_dem(const std::vector<std::string>& paths,
                       std::optional<world::GeoOrigin> origin, double spacing_m = 0.0);

}  // namespace mavoid::io
