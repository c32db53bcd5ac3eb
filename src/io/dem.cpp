#include "mavoid/io/dem.hpp"
#include "mavoid/io/input_file.hpp"

#include <cpl_error.h>
#include <cpl_vsi.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <mutex>
#include <utility>

#include "gdal_support.hpp"

namespace mavoid::io {
namespace {

using detail::GdalErrorCapture;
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

// Reads band `band_index`; NaN and the band's nodata value become invalid cells. When
// alpha_band > 0 that band's zero cells are invalid too (mosaic gaps, see build_mosaic).
std::string read_raster(GDALDataset& ds, int alpha_band, Raster& out, CellCount& nan_cells) {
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
  std::vector<double> alpha;
  if (alpha_band > 0) {
    alpha.assign(n, 0.0);
    if (ds.GetRasterBand(alpha_band)
            ->RasterIO(GF_Read, 0, 0, ds.GetRasterXSize(), ds.GetRasterYSize(), alpha.data(),
                       ds.GetRasterXSize(), ds.GetRasterYSize(), GDT_Float64, 0, 0,
                       nullptr) != CE_None) {
      return "cannot read the mosaic's coverage band";
    }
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
    } else if ((has_nodata != 0 && v == nodata) || (!alpha.empty() && alpha[i] == 0.0)) {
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

// Invalid cells that no 4-connected path of invalid cells joins to the raster's border.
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
    if (row > 0) push(row - 1, col);
    if (row + 1 < r.rows) push(row + 1, col);
    if (col > 0) push(row, col - 1);
    if (col + 1 < r.cols) push(row, col + 1);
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
  Raster r;
  CellCount nan_cells;
  if (std::string e = read_raster(ds, 0, r, nan_cells); !e.empty()) {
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
  return {};
}

// Builds an in-memory VRT of the tiles with an alpha band marking where some tile covers.
std::string build_mosaic(std::vector<Source>& sources, const std::string& names,
                         GdalErrorCapture& gdal, GDALDatasetUniquePtr& out) {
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
  std::vector<GDALDatasetH> handles;
  for (auto& s : sources) handles.push_back(GDALDataset::ToHandle(s.ds.get()));
  CPLStringList args;
  args.AddString("-b");
  args.AddString("1");
  args.AddString("-addalpha");
  args.AddString("-r");
  args.AddString("bilinear");
  std::unique_ptr<GDALBuildVRTOptions, decltype(&GDALBuildVRTOptionsFree)> options(
      GDALBuildVRTOptionsNew(args.List(), nullptr), &GDALBuildVRTOptionsFree);
  if (!options) return fmt::format("{}: bad mosaic options{}", names, gdal.suffix());
  gdal.clear();
  int usage_error = 0;
  out.reset(GDALDataset::FromHandle(GDALBuildVRT("", static_cast<int>(handles.size()),
                                                 handles.data(), nullptr, options.get(),
                                                 &usage_error)));
  if (!out) {
    return fmt::format("{}: cannot mosaic the tiles{}", names, gdal.suffix());
  }
  return {};
}

std::string fmt_deg(double v) { return fmt::format("{:.12f}", v); }

}  // namespace

DemLoadResult load_dem(const std::vector<std::string>& paths,
                       std::optional<world::GeoOrigin> origin, double spacing_m) {
  DemLoadResult result;
  if (paths.empty()) {
    result.error = "load_dem: no DEM file given";
    return result;
  }
  const std::string names = join_paths(paths);
  if (!(spacing_m >= 0.0) || !std::isfinite(spacing_m)) {
    result.error = fmt::format("{}: spacing_m must be >= 0 (0 = native), got {}", names, spacing_m);
    return result;
  }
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

  GDALDatasetUniquePtr mosaic;
  GDALDataset* input = sources.front().ds.get();
  int alpha_band = 0;
  if (sources.size() > 1) {
    if (std::string e = build_mosaic(sources, names, gdal, mosaic); !e.empty()) {
      result.error = std::move(e);
      return result;
    }
    input = mosaic.get();
    alpha_band = 2;
    Raster r;
    CellCount nan_cells;
    if (std::string e = read_raster(*input, alpha_band, r, nan_cells); !e.empty()) {
      result.error = fmt::format("{}: mosaic {}{}", names, e, gdal.suffix());
      return result;
    }
    if (const CellCount holes = enclosed_invalid(r); holes.count > 0) {
      result.error = fmt::format(
          "{}: the mosaic has {} cells inside it that no tile covers or that are nodata "
          "(first at row {}, column {}); tiles must be adjacent",
          names, holes.count, holes.first_row, holes.first_col);
      return result;
    }
  }

  const OGRSpatialReference* srs = input->GetSpatialRef();
  GDALDatasetUniquePtr warped;
  double height_offset_m = 0.0;
  if (srs != nullptr) {
    if (!origin) {
      double gt[6];
      input->GetGeoTransform(gt);
      double x = gt[0] + 0.5 * input->GetRasterXSize() * gt[1];
      double y = gt[3] + 0.5 * input->GetRasterYSize() * gt[5];
      OGRSpatialReference wgs84;
      wgs84.SetWellKnownGeogCS("WGS84");
      wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      std::unique_ptr<OGRCoordinateTransformation> to_wgs84(
          OGRCreateCoordinateTransformation(srs, &wgs84));
      if (!to_wgs84 || !to_wgs84->Transform(1, &x, &y)) {
        result.error = fmt::format("{}: cannot find the raster centre's latitude and longitude{}",
                                   names, gdal.suffix());
        return result;
      }
      origin = world::GeoOrigin{y, x, 0.0};
    }
    height_offset_m = -origin->alt_m;
  }

  // Bound the grid before any memory is asked for: the native posts, and those a spacing asks.
  {
    double gt[6];
    input->GetGeoTransform(gt);
    const double cols = input->GetRasterXSize(), rows = input->GetRasterYSize();
    if (cols * rows > kMaxDemCells)
      return fail(result, fmt::format("{}: {:.0f} x {:.0f} posts is more than the {:.0e} a terrain may hold; crop the raster "
                              "(gdal_translate -projwin) or give a coarser --dem-spacing",
                              names, cols, rows, kMaxDemCells));
    if (spacing_m > 0.0) {
      // The raster's extent in metres: degrees at the raster's middle latitude when geographic.
      double metres_east = 1.0, metres_north = 1.0;
      if (srs != nullptr && srs->IsGeographic()) {
        const double lat_rad = (gt[3] + 0.5 * rows * gt[5]) * M_PI / 180.0;
        metres_north = 111320.0;
        metres_east = 111320.0 * std::max(std::cos(lat_rad), 0.01);
      } else if (srs != nullptr) {
        metres_east = metres_north = srs->GetLinearUnits();
      }
      const double width_m = cols * std::abs(gt[1]) * metres_east, height_m = rows * std::abs(gt[5]) * metres_north;
      const double cells = std::ceil(width_m / spacing_m) * std::ceil(height_m / spacing_m);
      if (cells > kMaxDemCells)
        return fail(result, fmt::format("--dem-spacing {:g} m: {} ({:.0f} x {:.0f} m) would become {:.3g} posts, more than the "
                                "{:.0e} a terrain may hold; the finest spacing for it is {:.3g} m",
                                spacing_m, names, width_m, height_m, cells, kMaxDemCells,
                                std::sqrt(width_m * height_m / kMaxDemCells) * 1.01));
    }
  }

  // GDALWarp's defaults pick the output size; -et 0 makes it project every pixel exactly
  // rather than through its interpolated approximation.
  const bool resample = spacing_m > 0.0;
  if (srs != nullptr || resample) {
    CPLStringList args;
    for (const char* a : {"-of", "MEM", "-ot", "Float64", "-r", "bilinear", "-dstnodata", "nan",
                          "-et", "0"}) {
      args.AddString(a);
    }
    if (srs != nullptr) {
      args.AddString("-t_srs");
      args.AddString(fmt::format("+proj=aeqd +lat_0={} +lon_0={} +x_0=0 +y_0=0 +datum=WGS84 "
                                 "+units=m +no_defs",
                                 fmt_deg(origin->lat_deg), fmt_deg(origin->lon_deg))
                         .c_str());
    }
    if (resample) {
      const std::string s = fmt::format("{:.17g}", spacing_m);
      args.AddString("-tr");
      args.AddString(s.c_str());
      args.AddString(s.c_str());
    }
    std::unique_ptr<GDALWarpAppOptions, decltype(&GDALWarpAppOptionsFree)> options(
        GDALWarpAppOptionsNew(args.List(), nullptr), &GDALWarpAppOptionsFree);
    if (!options) {
      result.error = fmt::format("{}: bad warp options{}", names, gdal.suffix());
      return result;
    }
    GDALDatasetH in_handle = GDALDataset::ToHandle(input);
    gdal.clear();
    int usage_error = 0;
    warped.reset(GDALDataset::FromHandle(
        GDALWarp("", nullptr, 1, &in_handle, options.get(), &usage_error)));
    if (!warped) {
      result.error = fmt::format("{}: cannot warp into local metres{}", names, gdal.suffix());
      return result;
    }
    input = warped.get();
    alpha_band = 0;
  }

  Raster r;
  CellCount nan_cells;
  if (std::string e = read_raster(*input, alpha_band, r, nan_cells); !e.empty()) {
    result.error = fmt::format("{}: {}{}", names, e, gdal.suffix());
    return result;
  }
  make_north_up(r);
  if (const CellCount holes = enclosed_invalid(r); holes.count > 0) {
    result.error = fmt::format(
        "{}: after resampling, {} cells inside the grid have no value (first at row {}, "
        "column {})",
        names, holes.count, holes.first_row, holes.first_col);
    return result;
  }
  const Window w = largest_valid_window(r);
  if (w.rows < 2 || w.cols < 2) {
    result.error = fmt::format(
        "{}: no valid rectangle of at least 2 x 2 posts (the largest is {} x {})", names,
        w.rows, w.cols);
    return result;
  }
  if (w.rows != r.rows || w.cols != r.cols) {
    result.warnings.push_back(fmt::format(
        "{}: cropped to the largest fully valid rectangle, {} of {} rows and {} of {} columns "
        "(nodata along the edge)",
        names, w.rows, r.rows, w.cols, r.cols));
  }

  world::HeightGrid grid;
  grid.rows = w.rows;
  grid.cols = w.cols;
  grid.spacing_east_m = r.gt[1];
  grid.spacing_north_m = -r.gt[5];
  // GDAL geotransforms locate pixel corners; a post is the value at the pixel's centre.
  grid.east_of_col0_m = r.gt[0] + (static_cast<double>(w.col0) + 0.5) * r.gt[1];
  grid.north_of_row0_m = r.gt[3] + (static_cast<double>(w.row0) + 0.5) * r.gt[5];
  grid.heights_m.reserve(w.rows * w.cols);
  for (std::size_t row = w.row0; row < w.row0 + w.rows; ++row) {
    for (std::size_t c = w.col0; c < w.col0 + w.cols; ++c) {
      grid.heights_m.push_back(r.values[row * r.cols + c] + height_offset_m);
    }
  }
  result.grid = std::move(grid);
  result.origin = origin;
  return result;
}

}  // namespace mavoid::io
