#include "mavoid/io/dem.hpp"
#include "mavoid/io/input_file.hpp"

#include <cpl_error.h>
#include <cpl_vsi.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <fmt/format.h>
#include <memory>
#include <mutex>
#include <utility>

#include "gdal_support.hpp"
#include "mavoid/world/geodetic.hpp"

namespace mavoid::io {
namespace {

using detail::GdalErrorCapture;
using geometry::Box2;
using geometry::Vec2;
using geometry::Vec3;
using detail::register_gdal_once;

// A raster read into memory: band 1 as doubles, validity per cell, north-up geotransform.
struct Raster {
  std::size_t rows = 0;
  std::size_t cols = 0;
  double gt[6] = {0, 1, 0, 0, 0, -1};
  std::vector<double> values;
  std::vector<std::uint8_t> valid;
};

struct CellCount {
  std::size_t count = 0;
  std::size_t first_row = 0;
  std::size_t first_col = 0;
};

std::string join_paths(const std::vector<std::string>& paths) {
  std::string out;
  for (const auto& p : paths) {
    if (!out.empty()) out += ", ";
    out += p;
  }
  return out;
}

// Reads band 1; NaN and the band's nodata value become invalid cells.
std::string read_raster(GDALDataset& ds, Raster& out, CellCount& nan_cells) {
  out.cols = static_cast<std::size_t>(ds.GetRasterXSize());
  out.rows = static_cast<std::size_t>(ds.GetRasterYSize());
  if (ds.GetGeoTransform(out.gt) != CE_None) return "has no geotransform (cell size unknown)";
  GDALRasterBand* band = ds.GetRasterBand(1);
  const std::size_t n = out.rows * out.cols;
  out.values.assign(n, 0.0);
  if (band->RasterIO(GF_Read, 0, 0, ds.GetRasterXSize(), ds.GetRasterYSize(), out.values.data(),
                     ds.GetRasterXSize(), ds.GetRasterYSize(), GDT_Float64, 0, 0,
                     nullptr) != CE_None) {
    return "cannot read band 1";
  }
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  const bool nodata_is_nan = has_nodata != 0 && std::isnan(nodata);
  out.valid.assign(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = out.values[i];
    if (!std::isfinite(v)) {
      out.valid[i] = 0;
      if (!(nodata_is_nan && std::isnan(v))) {
        if (nan_cells.count++ == 0) {
          nan_cells.first_row = i / out.cols;
          nan_cells.first_col = i % out.cols;
        }
      }
    } else if (has_nodata != 0 && v == nodata) {
      out.valid[i] = 0;
    }
  }
  return {};
}

// Makes row 0 the northern-most row for rasters stored south-up (positive gt[5]).
void make_north_up(Raster& r) {
  if (r.gt[5] <= 0.0) return;
  for (std::size_t top = 0, bottom = r.rows - 1; top < bottom; ++top, --bottom) {
    for (std::size_t c = 0; c < r.cols; ++c) {
      std::swap(r.values[top * r.cols + c], r.values[bottom * r.cols + c]);
      std::swap(r.valid[top * r.cols + c], r.valid[bottom * r.cols + c]);
    }
  }
  r.gt[3] += static_cast<double>(r.rows) * r.gt[5];
  r.gt[5] = -r.gt[5];
}

// Invalid cells that no path of invalid cells joins to the raster's border, a path stepping to
// any of the 8 neighbours: the nodata round an irregular outline (a country, a coastline)
// meets the outside only diagonally at the outline's inner corners.
CellCount enclosed_invalid(const Raster& r) {
  std::vector<std::uint8_t> reached(r.valid.size(), 0);
  std::vector<std::size_t> stack;
  auto push = [&](std::size_t row, std::size_t col) {
    const std::size_t i = row * r.cols + col;
    if (r.valid[i] == 0 && reached[i] == 0) {
      reached[i] = 1;
      stack.push_back(i);
    }
  };
  for (std::size_t c = 0; c < r.cols; ++c) {
    push(0, c);
    push(r.rows - 1, c);
  }
  for (std::size_t row = 0; row < r.rows; ++row) {
    push(row, 0);
    push(row, r.cols - 1);
  }
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    const std::size_t row = i / r.cols;
    const std::size_t col = i % r.cols;
    for (std::size_t nr = row > 0 ? row - 1 : 0; nr <= std::min(row + 1, r.rows - 1); ++nr)
      for (std::size_t nc = col > 0 ? col - 1 : 0; nc <= std::min(col + 1, r.cols - 1); ++nc) push(nr, nc);
  }
  CellCount enclosed;
  for (std::size_t i = 0; i < r.valid.size(); ++i) {
    if (r.valid[i] == 0 && reached[i] == 0 && enclosed.count++ == 0) {
      enclosed.first_row = i / r.cols;
      enclosed.first_col = i % r.cols;
    }
  }
  return enclosed;
}

struct Window {
  std::size_t row0 = 0, rows = 0, col0 = 0, cols = 0;
};

// Largest all-valid axis-aligned rectangle (the classic histogram-and-stack method, O(cells)).
Window largest_valid_window(const Raster& r) {
  std::vector<std::size_t> run(r.cols + 1, 0);  // valid cells ending at this row; sentinel 0
  std::vector<std::size_t> stack;
  Window best;
  std::size_t best_area = 0;
  for (std::size_t row = 0; row < r.rows; ++row) {
    for (std::size_t c = 0; c < r.cols; ++c) {
      run[c] = r.valid[row * r.cols + c] != 0 ? run[c] + 1 : 0;
    }
    stack.clear();
    for (std::size_t c = 0; c <= r.cols; ++c) {
      while (!stack.empty() && run[stack.back()] >= run[c]) {
        const std::size_t h = run[stack.back()];
        stack.pop_back();
        const std::size_t left = stack.empty() ? 0 : stack.back() + 1;
        const std::size_t width = c - left;
        if (h * width > best_area) {
          best_area = h * width;
          best = {row + 1 - h, h, left, width};
        }
      }
      stack.push_back(c);
    }
  }
  return best;
}

bool is_rotated(const double gt[6]) { return gt[2] != 0.0 || gt[4] != 0.0; }

struct Source {
  std::string path;
  GDALDatasetUniquePtr ds;
  Raster raster;  // band 1, north-up
};

// GDAL's ESRI ASCII grid driver reads a cell it cannot parse ("nan", "-", "1.2.3") as 0 m, a
// pit that no one measured. Every cell token must be a finite number; missing cells are marked
// with the header's NODATA_value, which GDAL does honour.
std::string ascii_grid_problem(const std::string& path, std::size_t cols) {
  // Through GDAL's virtual file layer, so that a grid inside a zip (/vsizip/...) is read too.
  GByte* bytes = nullptr;
  vsi_l_offset size = 0;
  if (!VSIIngestFile(nullptr, path.c_str(), &bytes, &size, static_cast<GIntBig>(kMaxWorldFileBytes)))
    return fmt::format("{}: cannot be read whole (larger than {} MiB, or unreadable)", path, kMaxWorldFileBytes >> 20);
  const std::string text(reinterpret_cast<const char*>(bytes), static_cast<std::size_t>(size));
  VSIFree(bytes);
  std::size_t pos = 0, cell = 0;
  bool in_header = true;
  while (pos < text.size()) {
    while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos])) != 0) ++pos;
    if (pos >= text.size()) break;
    std::size_t end = pos;
    while (end < text.size() && std::isspace(static_cast<unsigned char>(text[end])) == 0) ++end;
    const std::string token = text.substr(pos, end - pos);
    pos = end;
    if (in_header && std::isalpha(static_cast<unsigned char>(token.front())) != 0 &&
        token.find_first_of("0123456789") == std::string::npos) {
      std::string lower = token;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (lower != "nan" && lower != "inf" && lower != "infinity") {
        // A header keyword: skip its value.
        while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos])) != 0) ++pos;
        while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos])) == 0) ++pos;
        continue;
      }
    }
    in_header = false;
    // Decimal only, as GDAL reads it: "0x10" would pass strtod and be read as 0 m.
    double v = 0.0;
    const char* first = token.c_str();
    if (*first == '+') ++first;
    const auto [stop, ec] = std::from_chars(first, token.c_str() + token.size(), v, std::chars_format::general);
    if (stop != token.c_str() + token.size() || ec != std::errc() || !std::isfinite(v))
      return fmt::format("{}: the cell at row {}, column {} is '{}', not a finite height; mark missing cells with "
                         "the header's NODATA_value",
                         path, cell / cols + 1, cell % cols + 1, token);
    ++cell;
  }
  return "";
}

DemLoadResult fail(DemLoadResult& result, std::string message) {
  result = {};
  result.error = std::move(message);
  return result;
}

// Opens and checks one file; on failure returns the message naming it.
std::string open_source(const std::string& path, GdalErrorCapture& gdal, Source& out) {
  gdal.clear();
  out.path = path;
  std::error_code ec;
  if (std::string why = check_input_file(path, /*allow_folder=*/true); !why.empty()) return why;
  if (std::filesystem::is_regular_file(path, ec) && std::filesystem::file_size(path, ec) == 0) {
    return fmt::format("{}: empty file", path);
  }
  out.ds.reset(GDALDataset::Open(path.c_str(),
                                 GDAL_OF_RASTER | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR));
  if (!out.ds) return fmt::format("{}: cannot read as a raster{}", path, gdal.suffix());
  GDALDataset& ds = *out.ds;
  if (ds.GetRasterXSize() <= 0 || ds.GetRasterYSize() <= 0) {
    return fmt::format("{}: raster has zero size ({} x {})", path, ds.GetRasterXSize(),
                       ds.GetRasterYSize());
  }
  if (ds.GetRasterCount() < 1) return fmt::format("{}: empty raster (no band)", path);
  if (GDALDriver* driver = ds.GetDriver(); driver != nullptr && std::string(driver->GetDescription()) == "AAIGrid")
    if (std::string why = ascii_grid_problem(path, static_cast<std::size_t>(ds.GetRasterXSize())); !why.empty())
      return why;
  double gt[6];
  if (ds.GetGeoTransform(gt) != CE_None) {
    return fmt::format("{}: raster has no geotransform, so its cell size is unknown", path);
  }
  if (is_rotated(gt)) {
    return fmt::format("{}: rotated or sheared geotransform (terms {}, {}) is not supported",
                       path, gt[2], gt[4]);
  }
  if (!(gt[1] > 0.0) || gt[5] == 0.0 || !std::isfinite(gt[0]) || !std::isfinite(gt[3])) {
    return fmt::format("{}: unusable geotransform (cell {} x {})", path, gt[1], gt[5]);
  }
  if (static_cast<double>(ds.GetRasterXSize()) * ds.GetRasterYSize() > kMaxDemCells)
    return fmt::format("{}: {} x {} posts is more than the {:.0e} a terrain may hold; crop the raster "
                       "(gdal_translate -projwin)",
                       path, ds.GetRasterXSize(), ds.GetRasterYSize(), kMaxDemCells);
  Raster r;
  CellCount nan_cells;
  if (std::string e = read_raster(ds, r, nan_cells); !e.empty()) {
    return fmt::format("{}: {}{}", path, e, gdal.suffix());
  }
  if (nan_cells.count > 0) {
    return fmt::format("{}: {} NaN or infinite values (first at row {}, column {})", path,
                       nan_cells.count, nan_cells.first_row, nan_cells.first_col);
  }
  if (const CellCount holes = enclosed_invalid(r); holes.count > 0) {
    return fmt::format(
        "{}: {} nodata cells inside the grid (first at row {}, column {}); only nodata along "
        "the edge is accepted",
        path, holes.count, holes.first_row, holes.first_col);
  }
  if (std::find(r.valid.begin(), r.valid.end(), std::uint8_t{1}) == r.valid.end()) {
    return fmt::format("{}: every cell is nodata", path);
  }
  make_north_up(r);
  out.raster = std::move(r);
  return {};
}

// A tile's area in its CRS: west, east, south, north edges of its pixels.
struct TileBox {
  double west, east, south, north;
};
TileBox tile_box(const Raster& r) {
  return {r.gt[0], r.gt[0] + static_cast<double>(r.cols) * r.gt[1], r.gt[3] + static_cast<double>(r.rows) * r.gt[5], r.gt[3]};
}

// Tiles mosaic only when nothing would be resampled or guessed: one post spacing, posts on one
// lattice, the same value wherever two tiles overlap, and every tile joined to the others by
// a shared edge or an overlap (a tile off on its own would be cropped away, or leave a gap).
std::string tile_problem(const std::vector<Source>& sources) {
  const OGRSpatialReference* first_srs = sources.front().ds->GetSpatialRef();
  for (std::size_t i = 1; i < sources.size(); ++i) {
    const OGRSpatialReference* srs = sources[i].ds->GetSpatialRef();
    const bool same = (first_srs == nullptr && srs == nullptr) ||
                      (first_srs != nullptr && srs != nullptr && first_srs->IsSame(srs));
    if (!same) {
      return fmt::format("{}: its CRS differs from that of {}; mosaic tiles must share one",
                         sources[i].path, sources.front().path);
    }
  }
  const Raster& first = sources.front().raster;
  const double dx = first.gt[1], dy = first.gt[5];
  for (std::size_t i = 1; i < sources.size(); ++i) {
    const Raster& r = sources[i].raster;
    if (std::abs(r.gt[1] - dx) > 1e-9 * std::abs(dx) || std::abs(r.gt[5] - dy) > 1e-9 * std::abs(dy))
      return fmt::format("{}: its posts are {:.9g} x {:.9g} apart, those of {} {:.9g} x {:.9g}; tiles of different "
                         "resolutions are not mosaicked (resample one to the other's grid first, gdalwarp -tr -tap)",
                         sources[i].path, r.gt[1], -r.gt[5], sources.front().path, dx, -dy);
    const double cols_off = (r.gt[0] - first.gt[0]) / dx, rows_off = (r.gt[3] - first.gt[3]) / dy;
    if (std::abs(cols_off - std::round(cols_off)) > 1e-6 || std::abs(rows_off - std::round(rows_off)) > 1e-6)
      return fmt::format("{}: its posts lie {:.4f} columns and {:.4f} rows off the grid of {}; tiles must share one grid",
                         sources[i].path, cols_off - std::round(cols_off), rows_off - std::round(rows_off), sources.front().path);
  }
  // Overlaps: equal values where both tiles have one.
  const double tol = 1e-6 * std::max(std::abs(dx), std::abs(dy));
  std::vector<std::vector<std::size_t>> joined(sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) {
    for (std::size_t j = i + 1; j < sources.size(); ++j) {
      const Raster &a = sources[i].raster, &b = sources[j].raster;
      const TileBox ba = tile_box(a), bb = tile_box(b);
      const double w = std::max(ba.west, bb.west), e = std::min(ba.east, bb.east);
      const double so = std::max(ba.south, bb.south), n = std::min(ba.north, bb.north);
      const bool overlap = e - w > tol && n - so > tol;
      const bool share_edge = (std::abs(e - w) <= tol && n - so > tol) || (std::abs(n - so) <= tol && e - w > tol);
      if (share_edge || overlap) {
        joined[i].push_back(j);
        joined[j].push_back(i);
      }
      if (!overlap) continue;
      const long col_shift = std::lround((b.gt[0] - a.gt[0]) / dx), row_shift = std::lround((b.gt[3] - a.gt[3]) / dy);
      for (std::size_t rb = 0; rb < b.rows; ++rb) {
        const long ra = static_cast<long>(rb) + row_shift;
        if (ra < 0 || ra >= static_cast<long>(a.rows)) continue;
        for (std::size_t cb = 0; cb < b.cols; ++cb) {
          const long ca = static_cast<long>(cb) + col_shift;
          if (ca < 0 || ca >= static_cast<long>(a.cols)) continue;
          const std::size_t ia = static_cast<std::size_t>(ra) * a.cols + static_cast<std::size_t>(ca), ib = rb * b.cols + cb;
          if (a.valid[ia] == 0 || b.valid[ib] == 0 || a.values[ia] == b.values[ib]) continue;
          return fmt::format("{} and {} overlap and disagree: {} row {}, column {} is {:g} m, {} row {}, column {} is {:g} m; "
                             "give tiles that agree where they overlap, or only one of them",
                             sources[i].path, sources[j].path, sources[i].path, ra + 1, ca + 1, a.values[ia], sources[j].path,
                             rb + 1, cb + 1, b.values[ib]);
        }
      }
    }
  }
  // Joined: every tile reached from the first through shared edges and overlaps.
  std::vector<std::uint8_t> reached(sources.size(), 0);
  std::vector<std::size_t> stack{0};
  reached[0] = 1;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t j : joined[i])
      if (reached[j] == 0) {
        reached[j] = 1;
        stack.push_back(j);
      }
  }
  for (std::size_t i = 0; i < sources.size(); ++i)
    if (reached[i] == 0)
      return fmt::format("{}: shares no edge with, and does not overlap, {} or the tiles joined to it; tiles must be "
                         "adjacent",
                         sources[i].path, sources.front().path);
  return {};
}

// The tiles on their common grid (tile_problem has checked there is one): each cell takes the
// value of a tile that has one there (overlaps agree), or is nodata where none has.
std::string mosaic_of(const std::vector<Source>& sources, const std::string& names, Raster& out) {
  const Raster& first = sources.front().raster;
  const double dx = first.gt[1], dy = first.gt[5];
  TileBox all = tile_box(first);
  for (const Source& src : sources) {
    const TileBox t = tile_box(src.raster);
    all = {std::min(all.west, t.west), std::max(all.east, t.east), std::min(all.south, t.south), std::max(all.north, t.north)};
  }
  const double cols = std::round((all.east - all.west) / dx), rows = std::round((all.north - all.south) / -dy);
  if (cols * rows > kMaxDemCells)
    return fmt::format("{}: their mosaic of {:.0f} x {:.0f} posts is more than the {:.0e} a terrain may hold", names, cols,
                       rows, kMaxDemCells);
  out = {};
  out.cols = static_cast<std::size_t>(cols);
  out.rows = static_cast<std::size_t>(rows);
  out.gt[0] = all.west;
  out.gt[1] = dx;
  out.gt[3] = all.north;
  out.gt[5] = dy;
  out.values.assign(out.rows * out.cols, 0.0);
  out.valid.assign(out.rows * out.cols, 0);
  for (const Source& src : sources) {
    const Raster& t = src.raster;
    const std::size_t c0 = static_cast<std::size_t>(std::lround((t.gt[0] - all.west) / dx));
    const std::size_t r0 = static_cast<std::size_t>(std::lround((t.gt[3] - all.north) / dy));
    for (std::size_t rr = 0; rr < t.rows; ++rr)
      for (std::size_t c = 0; c < t.cols; ++c) {
        const std::size_t i = rr * t.cols + c, o = (r0 + rr) * out.cols + (c0 + c);
        if (t.valid[i] == 0) continue;
        out.values[o] = t.values[i];
        out.valid[o] = 1;
      }
  }
  return {};
}

// A raster's post lattice in its own CRS: the coordinates of post (0, 0) and the step from
// one post to the next along a row (x) and down a column (y, negative for north-up).
struct RasterAxes {
  double x_of_col0, dx_per_col, y_of_row0, dy_per_row;
};

struct PlacementResult {
  world::GridPlacement placement;
  Vec2 post00_ne;  // the local position of post (0, 0)
  double spacing_north_m = 0.0, spacing_east_m = 0.0;  // nominal, at the raster's middle
  std::string error;
};

// The lattice may hold at most this many nodes (64 MB); a finer one is not needed before the
// raster is far larger than a terrain may be.
constexpr double kMaxLatticeNodes = 4e6;
// The map is refined until a point's lattice position is within this of its exact one; where
// the node budget stops the refinement first, up to kPlacementLimitM is accepted with a note,
// and beyond it the raster is refused (a raster across the antimeridian in 0-360 degrees of
// longitude is one such).
constexpr double kPlacementToleranceM = 1e-3;
constexpr double kPlacementLimitM = 1e-2;
// No post farther than this from the origin: the azimuthal projection's scale error is
// rho^2 / 6R^2, 1e-3 at 500 km.
constexpr double kMaxPlacedSpanM = 5.0e5;

PlacementResult place_raster(const OGRSpatialReference& raster_srs, const RasterAxes& ax, std::size_t rows,
                             std::size_t cols, const world::GeoOrigin& origin, const std::string& names) {
  PlacementResult out;
  OGRSpatialReference srs(raster_srs);
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> to_wgs84(OGRCreateCoordinateTransformation(&srs, &wgs84));
  std::unique_ptr<OGRCoordinateTransformation> from_wgs84(OGRCreateCoordinateTransformation(&wgs84, &srs));
  if (!to_wgs84 || !from_wgs84) {
    out.error = fmt::format("{}: no transformation between its CRS and WGS 84", names);
    return out;
  }
  const world::LocalFrame frame(origin);
  // Exact local positions of posts (batched through PROJ).
  std::vector<double> xs, ys;
  std::vector<int> ok;
  const auto local_of_posts = [&](const std::vector<std::pair<double, double>>& row_col, std::vector<Vec2>& ne) {
    xs.resize(row_col.size());
    ys.resize(row_col.size());
    ok.assign(row_col.size(), 0);
    for (std::size_t i = 0; i < row_col.size(); ++i) {
      xs[i] = ax.x_of_col0 + row_col[i].second * ax.dx_per_col;
      ys[i] = ax.y_of_row0 + row_col[i].first * ax.dy_per_row;
    }
    if (!to_wgs84->Transform(static_cast<int>(row_col.size()), xs.data(), ys.data(), nullptr, ok.data())) return false;
    ne.resize(row_col.size());
    for (std::size_t i = 0; i < row_col.size(); ++i) {
      if (ok[i] == 0) return false;
      ne[i] = frame.to_north_east(ys[i], xs[i]);
    }
    return true;
  };
  // Exact grid coordinates of local points.
  const auto grid_of_local = [&](const std::vector<Vec2>& ne, std::vector<world::GridCoord>& g) {
    xs.resize(ne.size());
    ys.resize(ne.size());
    ok.assign(ne.size(), 0);
    for (std::size_t i = 0; i < ne.size(); ++i) {
      const world::Geodetic geo = frame.to_geodetic(Vec3(ne[i].x(), ne[i].y(), 0.0));
      xs[i] = geo.lon_deg;
      ys[i] = geo.lat_deg;
    }
    if (!from_wgs84->Transform(static_cast<int>(ne.size()), xs.data(), ys.data(), nullptr, ok.data())) return false;
    g.resize(ne.size());
    for (std::size_t i = 0; i < ne.size(); ++i) {
      if (ok[i] == 0) return false;
      g[i] = {(xs[i] - ax.x_of_col0) / ax.dx_per_col, (ys[i] - ax.y_of_row0) / ax.dy_per_row};
    }
    return true;
  };

  // The border posts: the raster's outline in the local frame.
  std::vector<std::pair<double, double>> top, bottom, left, right;
  for (std::size_t c = 0; c < cols; ++c) {
    top.emplace_back(0.0, static_cast<double>(c));
    bottom.emplace_back(static_cast<double>(rows - 1), static_cast<double>(c));
  }
  for (std::size_t rr = 0; rr < rows; ++rr) {
    left.emplace_back(static_cast<double>(rr), 0.0);
    right.emplace_back(static_cast<double>(rr), static_cast<double>(cols - 1));
  }
  std::vector<Vec2> top_ne, bottom_ne, left_ne, right_ne, middle_ne;
  const double mid_r = std::floor(0.5 * static_cast<double>(rows - 1)), mid_c = std::floor(0.5 * static_cast<double>(cols - 1));
  if (!local_of_posts(top, top_ne) || !local_of_posts(bottom, bottom_ne) || !local_of_posts(left, left_ne) ||
      !local_of_posts(right, right_ne) || !local_of_posts({{mid_r, mid_c}, {mid_r, mid_c + 1}, {mid_r + 1, mid_c}}, middle_ne)) {
    out.error = fmt::format("{}: its posts cannot be put into latitude and longitude", names);
    return out;
  }
  Box2 outline;
  for (const auto* edge : {&top_ne, &bottom_ne, &left_ne, &right_ne})
    for (const Vec2& p : *edge) outline.extend(p);
  double farthest_m = 0.0;
  for (const auto* edge : {&top_ne, &bottom_ne, &left_ne, &right_ne})
    for (const Vec2& p : *edge) farthest_m = std::max(farthest_m, p.norm());
  if (!(farthest_m <= kMaxPlacedSpanM)) {
    out.error = fmt::format("{}: its posts reach {:.0f} km from the origin ({:.6f}, {:.6f}); the local frame serves up "
                            "to {:.0f} km round it, so crop the raster (gdal_translate -projwin) or move the origin",
                            names, farthest_m / 1e3, origin.lat_deg, origin.lon_deg, kMaxPlacedSpanM / 1e3);
    return out;
  }
  // The largest box inside the outline that this finds: below the northern edge's lowest
  // point, above the southern edge's highest, and so on.
  double north = std::numeric_limits<double>::infinity(), south = -north, west = -north, east = north;
  for (const Vec2& p : top_ne) north = std::min(north, p.x());
  for (const Vec2& p : bottom_ne) south = std::max(south, p.x());
  for (const Vec2& p : left_ne) west = std::max(west, p.y());
  for (const Vec2& p : right_ne) east = std::min(east, p.y());
  if (!(north > south && east > west)) {
    out.error = fmt::format("{}: its posts in the local frame hold no north-up box (the raster's grid is turned too far "
                            "from north); warp it first (gdalwarp -t_srs)",
                            names);
    return out;
  }
  out.placement.extent = Box2{Vec2(south, west), Vec2(north, east)};
  out.post00_ne = top_ne.front();
  out.spacing_east_m = (middle_ne[1] - middle_ne[0]).norm();
  out.spacing_north_m = (middle_ne[2] - middle_ne[0]).norm();

  // The lattice: the coarsest step whose triangles keep every point within the tolerance of
  // its exact place, checked at each cell's centre and its two triangles' centroids (where
  // linear interpolation of a smooth map strays furthest).
  std::vector<Vec2> probes_ne;
  std::vector<world::GridCoord> probes;
  for (double step = std::min(1000.0, std::max(outline.max.x() - outline.min.x(), outline.max.y() - outline.min.y()));;
       step *= 0.5) {
    world::GridPlacement p;
    p.step_m = step;
    p.south_m = outline.min.x() - step;
    p.west_m = outline.min.y() - step;
    p.rows = static_cast<std::size_t>(std::ceil((outline.max.x() + step - p.south_m) / step)) + 1;
    p.cols = static_cast<std::size_t>(std::ceil((outline.max.y() + step - p.west_m) / step)) + 1;
    std::vector<Vec2> nodes_ne;
    nodes_ne.reserve(p.rows * p.cols);
    for (std::size_t i = 0; i < p.rows; ++i)
      for (std::size_t j = 0; j < p.cols; ++j)
        nodes_ne.emplace_back(p.south_m + static_cast<double>(i) * step, p.west_m + static_cast<double>(j) * step);
    if (!grid_of_local(nodes_ne, p.nodes)) {
      out.error = fmt::format("{}: the local frame around it cannot be put into the raster's CRS", names);
      return out;
    }
    static constexpr double kProbe[3][2] = {{0.5, 0.5}, {1.0 / 3.0, 2.0 / 3.0}, {2.0 / 3.0, 1.0 / 3.0}};
    probes_ne.clear();
    for (std::size_t i = 0; i + 1 < p.rows; ++i)
      for (std::size_t j = 0; j + 1 < p.cols; ++j)
        for (const auto& ab : kProbe)
          probes_ne.emplace_back(p.south_m + (static_cast<double>(i) + ab[0]) * step,
                                 p.west_m + (static_cast<double>(j) + ab[1]) * step);
    if (!grid_of_local(probes_ne, probes)) {
      out.error = fmt::format("{}: the local frame around it cannot be put into the raster's CRS", names);
      return out;
    }
    double worst_m = 0.0;
    for (std::size_t k = 0; k < probes.size(); ++k) {
      const world::GridCoord lin = world::grid_coord(p, probes_ne[k]);
      worst_m = std::max(worst_m, std::hypot((lin.u - probes[k].u) * out.spacing_east_m, (lin.v - probes[k].v) * out.spacing_north_m));
    }
    p.max_error_m = worst_m;
    const double finer_nodes = 4.0 * static_cast<double>(p.rows * p.cols);
    if (worst_m > kPlacementToleranceM && (finer_nodes > kMaxLatticeNodes || step < 1.0) && !(worst_m <= kPlacementLimitM)) {
      out.error = fmt::format("{}: its grid cannot be placed in the local frame within {:g} m (the finest lattice that "
                              "fits, {:g} m, is {:.3g} m off the exact transform); a raster across the antimeridian "
                              "or round a pole is not supported: crop or reproject it (gdalwarp -t_srs)",
                              names, kPlacementLimitM, step, worst_m);
      return out;
    }
    if (worst_m <= kPlacementToleranceM || finer_nodes > kMaxLatticeNodes || step < 1.0) {
      out.placement.south_m = p.south_m;
      out.placement.west_m = p.west_m;
      out.placement.step_m = p.step_m;
      out.placement.rows = p.rows;
      out.placement.cols = p.cols;
      out.placement.nodes = std::move(p.nodes);
      out.placement.max_error_m = worst_m;
      return out;
    }
  }
}

}  // namespace

DemLoadResult load_dem(const std::vector<std::string>& paths, std::optional<world::GeoOrigin> origin) {
  DemLoadResult result;
  if (paths.empty()) {
    result.error = "load_dem: no DEM file given";
    return result;
  }
  const std::string names = join_paths(paths);
  if (std::string why = detail::origin_problem(origin, names); !why.empty()) {
    result.error = why;
    return result;
  }
  register_gdal_once();
  GdalErrorCapture gdal;

  std::vector<Source> sources(paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (std::string e = open_source(paths[i], gdal, sources[i]); !e.empty()) {
      result.error = std::move(e);
      return result;
    }
  }

  const OGRSpatialReference* srs = sources.front().ds->GetSpatialRef();
  Raster r;
  if (sources.size() == 1) {
    r = std::move(sources.front().raster);
  } else {
    if (std::string e = tile_problem(sources); !e.empty()) return fail(result, e);
    if (std::string e = mosaic_of(sources, names, r); !e.empty()) return fail(result, e);
    if (const CellCount holes = enclosed_invalid(r); holes.count > 0) {
      result.error = fmt::format(
          "{}: the mosaic has {} cells inside it that no tile covers or that are nodata "
          "(first at row {}, column {}); tiles must be adjacent",
          names, holes.count, holes.first_row, holes.first_col);
      return result;
    }
  }
  const Window w = largest_valid_window(r);
  if (w.rows < 2 || w.cols < 2) {
    result.error = fmt::format(
        "{}: no valid rectangle of at least 2 x 2 posts (the largest is {} x {})", names,
        w.rows, w.cols);
    return result;
  }
  if (sources.size() > 1) {
    // No tile left out whole by the crop.
    const TileBox kept{r.gt[0] + static_cast<double>(w.col0) * r.gt[1], r.gt[0] + static_cast<double>(w.col0 + w.cols) * r.gt[1],
                       r.gt[3] + static_cast<double>(w.row0 + w.rows) * r.gt[5], r.gt[3] + static_cast<double>(w.row0) * r.gt[5]};
    for (const Source& src : sources) {
      const TileBox t = tile_box(src.raster);
      if (std::min(t.east, kept.east) - std::max(t.west, kept.west) <= 0.0 ||
          std::min(t.north, kept.north) - std::max(t.south, kept.south) <= 0.0)
        return fail(result, fmt::format("{}: the largest fully valid rectangle of the mosaic of {} leaves this tile out "
                                        "entirely (nodata along their edges); give tiles that together cover a rectangle",
                                        src.path, names));
    }
  }
  if (w.rows != r.rows || w.cols != r.cols) {
    result.warnings.push_back(fmt::format(
        "{}: cropped to the largest fully valid rectangle, {} of {} rows and {} of {} columns "
        "(nodata along the edge)",
        names, w.rows, r.rows, w.cols, r.cols));
  }
  if (srs != nullptr && !origin) {
    // The centre of the posts kept, at sea level.
    double x = r.gt[0] + (static_cast<double>(w.col0) + 0.5 * static_cast<double>(w.cols)) * r.gt[1];
    double y = r.gt[3] + (static_cast<double>(w.row0) + 0.5 * static_cast<double>(w.rows)) * r.gt[5];
    OGRSpatialReference from(*srs), wgs84;
    from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    wgs84.SetWellKnownGeogCS("WGS84");
    wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> to_wgs84(OGRCreateCoordinateTransformation(&from, &wgs84));
    if (!to_wgs84 || !to_wgs84->Transform(1, &x, &y)) {
      result.error = fmt::format("{}: cannot find the raster centre's latitude and longitude{}", names, gdal.suffix());
      return result;
    }
    origin = world::GeoOrigin{y, x, 0.0};
  }
  // Heights: metres above the raster's vertical datum, taken as mean sea level (SRTM, the
  // Copernicus DEM, ASTER and national DEMs are), less the origin's height.
  const double height_offset_m = srs != nullptr ? -origin->alt_m : 0.0;

  world::HeightGrid grid;
  grid.rows = w.rows;
  grid.cols = w.cols;
  grid.heights_m.reserve(w.rows * w.cols);
  for (std::size_t row = w.row0; row < w.row0 + w.rows; ++row) {
    for (std::size_t c = w.col0; c < w.col0 + w.cols; ++c) {
      grid.heights_m.push_back(r.values[row * r.cols + c] + height_offset_m);
    }
  }
  // GDAL geotransforms locate pixel corners; a post is the value at the pixel's centre.
  const double x_of_col0 = r.gt[0] + (static_cast<double>(w.col0) + 0.5) * r.gt[1];
  const double y_of_row0 = r.gt[3] + (static_cast<double>(w.row0) + 0.5) * r.gt[5];
  if (srs == nullptr) {
    // Local metres already: x east, y north.
    grid.spacing_east_m = r.gt[1];
    grid.spacing_north_m = -r.gt[5];
    grid.east_of_col0_m = x_of_col0;
    grid.north_of_row0_m = y_of_row0;
    result.grid = std::move(grid);
    result.origin = origin;
    return result;
  }
  // A raster with a CRS keeps its own grid: its posts are placed in the local frame, never
  // re-gridded (docs/architecture.md, "Terrain from a raster").
  const RasterAxes axes{x_of_col0, r.gt[1], y_of_row0, r.gt[5]};
  PlacementResult placed = place_raster(*srs, axes, w.rows, w.cols, *origin, names);
  if (!placed.error.empty()) return fail(result, placed.error + gdal.suffix());
  if (placed.placement.max_error_m > kPlacementToleranceM)
    result.warnings.push_back(fmt::format("{}: placed in the local frame within {:.1f} mm of the exact transform (the "
                                          "lattice's node budget stopped its refinement)",
                                          names, 1e3 * placed.placement.max_error_m));
  grid.north_of_row0_m = placed.post00_ne.x();
  grid.east_of_col0_m = placed.post00_ne.y();
  grid.spacing_north_m = placed.spacing_north_m;
  grid.spacing_east_m = placed.spacing_east_m;
  result.grid = std::move(grid);
  result.placement = std::move(placed.placement);
  result.origin = origin;
  return result;
}

world::Terrain DemLoadResult::terrain() const {
  if (!grid) throw std::logic_error("DemLoadResult::terrain: no grid (" + error + ")");
  return placement ? world::Terrain::from_raster(*grid, *placement) : world::Terrain::from_grid(*grid);
}

}  // namespace mavoid::io
