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
  // The raster's own posts, unchanged but for the origin's height; for a raster with a CRS
  // they stay in its own grid and `placement` puts them in the local frame (the grid's local
  // position and spacing are then nominal). terrain() is the surface every part of mavoid uses.
  std::optional<world::HeightGrid> grid;
  std::optional<world::GridPlacement> placement;
  std::optional<world::GeoOrigin> origin;    // the origin the grid is tied to, if any
  std::string error;                         // names the file(s) and what is wrong
  std::vector<std::string> warnings;         // e.g. edge rows and columns cropped
  [[nodiscard]] bool ok() const { return grid.has_value(); }
  [[nodiscard]] world::Terrain terrain() const;
};

// Reads band 1 of one raster, or of several adjacent tiles mosaicked together (same CRS).
//
// A georeferenced raster (with a CRS) keeps its own grid and values: nothing is warped or
// resampled, so the surface between posts is the raster's own bilinear one and at each post
// it is the post's value. The posts are placed in the local frame (world::LocalFrame: the
// azimuthal equidistant projection about the origin) by a GridPlacement lattice within 1 mm
// of the exact transform. The origin defaults to the centre of the posts kept (after any crop) at sea level. Heights
// become local altitudes, value - origin.alt_m, taking the raster's vertical datum to be mean
// sea level, as SRTM's, the Copernicus DEM's and national DEMs' are.
//
// A raster without a CRS is taken to be in local metres already (x east, y north, values
// local altitudes); the origin passes through unchanged and may be absent.
//
// Nodata and mosaic gaps are accepted only in a band that reaches the edge (a tile's nodata
// frame); the grid is then cropped to the largest fully valid rectangle and a warning says
// how much was cut. Nodata enclosed by valid cells, NaN values, rotated or sheared
// geotransforms, unreadable files and empty rasters give an error. GDAL's own messages go
// into error and warnings, never to stderr.
DemLoadResult load_dem(const std::vector<std::string>& paths, std::optional<world::GeoOrigin> origin);

}  // namespace mavoid::io
