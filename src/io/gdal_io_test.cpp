// Tests of the GDAL/OGR and GeographicLib readers: small files the tests write themselves,
// then the real data sets of scripts/fetch-test-data.sh (skipped when not fetched).
#include <unistd.h>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <gtest/gtest.h>

#include "test_temp_dir.hpp"
#include <ogr_spatialref.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mavoid/geometry/polygon.hpp"
#include "mavoid/io/dem.hpp"
#include "mavoid/io/footprints.hpp"
#include "mavoid/world/geodetic.hpp"

namespace mavoid::io {
namespace {

namespace fs = std::filesystem;
using geometry::Box2;
using geometry::Vec2;

using io::testing::TempDir;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// ESRI ASCII grid; values row-major, row 0 north.
void write_asc(const std::string& path, std::size_t cols, std::size_t rows, double xll, double yll,
               double cell, const std::vector<double>& values, const char* nodata = nullptr) {
  std::string text = fmt::format("ncols {}\nnrows {}\nxllcorner {}\nyllcorner {}\ncellsize {}\n",
                                 cols, rows, xll, yll, cell);
  if (nodata != nullptr) text += fmt::format("NODATA_value {}\n", nodata);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) text += fmt::format("{:.10g} ", values[r * cols + c]);
    text += "\n";
  }
  write_text(path, text);
}

// Float32 GeoTIFF in EPSG:4326, pixel (r, c) centred at lat = north - (r + 0.5) d,
// lon = west + (c + 0.5) d.
void write_geotiff_4326(const std::string& path, int cols, int rows, double west_deg,
                        double north_deg, double cell_deg, const std::vector<float>& values,
                        std::optional<double> nodata = std::nullopt) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  GDALDatasetUniquePtr ds(driver->Create(path.c_str(), cols, rows, 1, GDT_Float32, nullptr));
  ASSERT_TRUE(ds);
  double gt[6] = {west_deg, cell_deg, 0.0, north_deg, 0.0, -cell_deg};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(4326);
  ds->SetSpatialRef(&srs);
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (nodata) band->SetNoDataValue(*nodata);
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, cols, rows, const_cast<float*>(values.data()), cols,
                           rows, GDT_Float32, 0, 0, nullptr),
            CE_None);
}

// ------------------------------------------------------------------------------------------
// load_dem on small rasters

double plane_height(double north_m, double east_m) { return 50.0 + 0.1 * east_m + 0.2 * north_m; }

TEST(LoadDem, GridWithoutCrsKeepsItsMetresAndValues) {
  TempDir dir;
  const std::size_t cols = 30;
  const std::size_t rows = 20;
  const double xll = 100.0;
  const double yll = 200.0;
  const double cell = 5.0;
  std::vector<double> values;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      const double north = yll + (static_cast<double>(rows - r) - 0.5) * cell;
      const double east = xll + (static_cast<double>(c) + 0.5) * cell;
      values.push_back(plane_height(north, east));
    }
  }
  const std::string path = dir.file("plane.asc");
  write_asc(path, cols, rows, xll, yll, cell, values);

  const DemLoadResult native = load_dem({path}, std::nullopt);
  ASSERT_TRUE(native.ok()) << native.error;
  EXPECT_FALSE(native.origin.has_value());
  const world::HeightGrid& g = *native.grid;
  EXPECT_EQ(g.rows, rows);
  EXPECT_EQ(g.cols, cols);
  EXPECT_DOUBLE_EQ(g.spacing_east_m, cell);
  EXPECT_DOUBLE_EQ(g.spacing_north_m, cell);
  EXPECT_DOUBLE_EQ(g.east_of_col0_m, xll + 0.5 * cell);
  EXPECT_DOUBLE_EQ(g.north_of_row0_m, yll + (static_cast<double>(rows) - 0.5) * cell);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      ASSERT_DOUBLE_EQ(g.at(r, c), values[r * cols + c]);
    }
  }

  // An origin given for a raster in local metres ties it to the globe and changes nothing else.
  const world::GeoOrigin given{-36.0, 174.0, 30.0};
  const DemLoadResult tied = load_dem({path}, given);
  ASSERT_TRUE(tied.ok()) << tied.error;
  ASSERT_TRUE(tied.origin.has_value());
  EXPECT_EQ(tied.origin->lat_deg, given.lat_deg);
  EXPECT_FALSE(tied.placement.has_value());
  EXPECT_EQ(tied.grid->heights_m, g.heights_m);
}

TEST(LoadDem, GeographicRasterKeepsItsPostsAndPlacesThem) {
  TempDir dir;
  const int cols = 40;
  const int rows = 30;
  const double west = 7.0;
  const double north = 45.015;
  const double cell = 0.0005;  // about 55 m north-south, 39 m east-west
  // A surface with a bend at every post, so that a post moved or re-interpolated shows.
  std::vector<float> values;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) values.push_back(static_cast<float>(100.0 + 37.0 * ((r * 7 + c * 3) % 5) + 0.5 * c));
  const std::string path = dir.file("rough.tif");
  write_geotiff_4326(path, cols, rows, west, north, cell, values);

  const DemLoadResult res = load_dem({path}, std::nullopt);
  ASSERT_TRUE(res.ok()) << res.error;
  ASSERT_TRUE(res.origin.has_value());
  EXPECT_NEAR(res.origin->lat_deg, 45.0075, 1e-9);
  EXPECT_NEAR(res.origin->lon_deg, 7.01, 1e-9);
  EXPECT_EQ(res.origin->alt_m, 0.0);
  ASSERT_TRUE(res.placement.has_value());
  EXPECT_LT(res.placement->max_error_m, 1e-3);
  EXPECT_EQ(res.grid->rows, static_cast<std::size_t>(rows));
  EXPECT_EQ(res.grid->cols, static_cast<std::size_t>(cols));
  EXPECT_NEAR(res.grid->spacing_north_m, 55.6, 0.5);
  EXPECT_NEAR(res.grid->spacing_east_m, 39.3, 0.5);

  const world::Terrain t = res.terrain();
  const Box2 box = t.extent();
  // Posts span 0.0145 deg of latitude (1611 m) and 0.0195 deg of longitude at 45 deg (1536 m).
  EXPECT_NEAR(box.max.x() - box.min.x(), 1611.0, 5.0);
  EXPECT_NEAR(box.max.y() - box.min.y(), 1536.0, 5.0);
  EXPECT_NEAR(0.5 * (box.min.x() + box.max.x()), 0.0, 30.0);
  EXPECT_NEAR(0.5 * (box.min.y() + box.max.y()), 0.0, 30.0);

  // Every post, found by its own latitude and longitude, is its own value; half-way between
  // two posts along a row the surface is their mean.
  const world::LocalFrame frame(*res.origin);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double lat = north - (r + 0.5) * cell, lon = west + (c + 0.5) * cell;
      ASSERT_NEAR(t.height_at(frame.to_north_east(lat, lon)), values[static_cast<std::size_t>(r * cols + c)], 0.01)
          << r << "," << c;
      if (c + 1 < cols) {
        const double mid = 0.5 * (values[static_cast<std::size_t>(r * cols + c)] + values[static_cast<std::size_t>(r * cols + c + 1)]);
        ASSERT_NEAR(t.height_at(frame.to_north_east(lat, lon + 0.5 * cell)), mid, 0.01) << r << "," << c;
      }
    }
  }

  // An origin above the sea lowers every local altitude by its height, and moves no post.
  const DemLoadResult lifted = load_dem({path}, world::GeoOrigin{45.0075, 7.01, 20.0});
  ASSERT_TRUE(lifted.ok()) << lifted.error;
  const world::Terrain tl = lifted.terrain();
  for (int k = 0; k < 50; ++k) {
    const double lat = north - (k % rows + 0.5) * cell, lon = west + (k % cols + 0.5) * cell;
    const Vec2 ne = frame.to_north_east(lat, lon);
    EXPECT_NEAR(tl.height_at(ne), t.height_at(ne) - 20.0, 1e-9);
  }
}

// A raster the lattice cannot place within 1 cm is refused, not clamped: one across the
// antimeridian in longitudes past 180, and one reaching farther from the origin than the frame serves.
TEST(LoadDem, RastersTheFrameCannotHoldAreRefused) {
  TempDir dir;
  const std::vector<float> flat(20 * 10, 100.0f);
  const std::string across = dir.file("across.tif");
  write_geotiff_4326(across, 20, 10, 179.95, 10.0, 0.005, flat);
  const DemLoadResult a = load_dem({across}, std::nullopt);
  EXPECT_FALSE(a.ok());
  EXPECT_NE(a.error.find("antimeridian"), std::string::npos) << a.error;
  const std::string near = dir.file("near.tif");
  write_geotiff_4326(near, 20, 10, 7.0, 46.0, 0.005, flat);
  const DemLoadResult b = load_dem({near}, world::GeoOrigin{40.0, 7.0, 0.0});  // 670 km south of it
  EXPECT_FALSE(b.ok());
  EXPECT_NE(b.error.find("km from the origin"), std::string::npos) << b.error;
}

TEST(LoadDem, NodataFrameIsCroppedAndHoleIsAnError) {
  TempDir dir;
  const std::size_t n = 12;
  std::vector<double> values(n * n, 10.0);
  for (std::size_t c = 0; c < n; ++c) values[c] = -9999.0;  // top row
  for (std::size_t r = 0; r < n; ++r) values[r * n + n - 1] = -9999.0;  // right column
  const std::string framed = dir.file("framed.asc");
  write_asc(framed, n, n, 0.0, 0.0, 1.0, values, "-9999");
  const DemLoadResult ok = load_dem({framed}, std::nullopt);
  ASSERT_TRUE(ok.ok()) << ok.error;
  EXPECT_EQ(ok.grid->rows, n - 1);
  EXPECT_EQ(ok.grid->cols, n - 1);
  EXPECT_DOUBLE_EQ(ok.grid->north_of_row0_m, static_cast<double>(n) - 1.5);
  EXPECT_DOUBLE_EQ(ok.grid->east_of_col0_m, 0.5);
  ASSERT_EQ(ok.warnings.size(), 1U);
  EXPECT_NE(ok.warnings[0].find("framed.asc"), std::string::npos);

  values[5 * n + 5] = -9999.0;
  values[6 * n + 5] = -9999.0;
  const std::string holed = dir.file("holed.asc");
  write_asc(holed, n, n, 0.0, 0.0, 1.0, values, "-9999");
  const DemLoadResult bad = load_dem({holed}, std::nullopt);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.error.find("holed.asc"), std::string::npos) << bad.error;
  EXPECT_NE(bad.error.find("2 nodata cells"), std::string::npos) << bad.error;
}

TEST(LoadDem, AdjacentTilesMosaicAndGapsAreErrors) {
  TempDir dir;
  std::vector<double> west(4 * 3);
  std::vector<double> east(4 * 3);
  for (std::size_t i = 0; i < west.size(); ++i) {
    west[i] = static_cast<double>(i);
    east[i] = 100.0 + static_cast<double>(i);
  }
  write_asc(dir.file("w.asc"), 3, 4, 0.0, 0.0, 10.0, west);
  write_asc(dir.file("e.asc"), 3, 4, 30.0, 0.0, 10.0, east);
  const DemLoadResult res = load_dem({dir.file("w.asc"), dir.file("e.asc")}, std::nullopt);
  ASSERT_TRUE(res.ok()) << res.error;
  EXPECT_EQ(res.grid->rows, 4U);
  EXPECT_EQ(res.grid->cols, 6U);
  EXPECT_DOUBLE_EQ(res.grid->at(1, 2), west[1 * 3 + 2]);
  EXPECT_DOUBLE_EQ(res.grid->at(1, 3), east[1 * 3 + 0]);

  // Three tiles in a row with the middle one missing leave no gap at the edge: the mosaic's
  // bounding box spans it, so the missing cells lie inside.
  write_asc(dir.file("far.asc"), 3, 4, 60.0, 0.0, 10.0, east);
  std::vector<double> tall(8 * 9, 5.0);
  write_asc(dir.file("tall.asc"), 9, 2, 0.0, 40.0, 10.0, tall);
  write_asc(dir.file("low.asc"), 9, 2, 0.0, -20.0, 10.0, tall);
  const DemLoadResult gap = load_dem(
      {dir.file("w.asc"), dir.file("far.asc"), dir.file("tall.asc"), dir.file("low.asc")},
      std::nullopt);
  EXPECT_FALSE(gap.ok());
  EXPECT_NE(gap.error.find("no tile covers"), std::string::npos) << gap.error;
  EXPECT_NE(gap.error.find("far.asc"), std::string::npos) << gap.error;
}

// Tiles that cannot be put together without resampling, guessing or dropping one are refused,
// naming the files; tiles that overlap and agree are taken.
TEST(LoadDem, TilesThatDoNotFitAreRefusedNamingThem) {
  TempDir dir;
  const std::vector<double> base(4 * 3, 10.0);
  write_asc(dir.file("w.asc"), 3, 4, 0.0, 0.0, 10.0, base);
  const auto load = [&](std::initializer_list<const char*> names) {
    std::vector<std::string> paths;
    for (const char* n : names) paths.push_back(dir.file(n));
    return load_dem(paths, std::nullopt);
  };
  const auto refused = [](const DemLoadResult& r, std::initializer_list<const char*> words) {
    EXPECT_FALSE(r.ok());
    for (const char* w : words) EXPECT_NE(r.error.find(w), std::string::npos) << "'" << w << "' not in: " << r.error;
  };
  // A gap that reaches the edge: the east tile 10 m beyond the west one.
  write_asc(dir.file("apart.asc"), 3, 4, 40.0, 0.0, 10.0, base);
  refused(load({"w.asc", "apart.asc"}), {"apart.asc", "shares no edge", "adjacent"});
  // Twenty kilometres apart.
  write_asc(dir.file("far.asc"), 3, 4, 20000.0, 0.0, 10.0, base);
  refused(load({"w.asc", "far.asc"}), {"far.asc", "shares no edge"});
  // Mixed resolutions.
  write_asc(dir.file("fine.asc"), 6, 8, 30.0, 0.0, 5.0, std::vector<double>(48, 10.0));
  refused(load({"w.asc", "fine.asc"}), {"fine.asc", "w.asc", "different resolutions"});
  // Same resolution, posts half a cell off the first tile's grid.
  write_asc(dir.file("shifted.asc"), 3, 4, 30.0, 5.0, 10.0, base);
  refused(load({"w.asc", "shifted.asc"}), {"shifted.asc", "off the grid"});
  // Overlapping by one column: agreeing is fine, disagreeing is named with the post.
  std::vector<double> agree(4 * 3, 10.0);
  write_asc(dir.file("agree.asc"), 3, 4, 20.0, 0.0, 10.0, agree);
  const DemLoadResult ok = load({"w.asc", "agree.asc"});
  ASSERT_TRUE(ok.ok()) << ok.error;
  EXPECT_EQ(ok.grid->cols, 5U);
  std::vector<double> differ = agree;
  differ[2 * 3 + 0] = 55.0;  // row 3, column 1 of the east tile: under the west tile's column 3
  write_asc(dir.file("differ.asc"), 3, 4, 20.0, 0.0, 10.0, differ);
  refused(load({"w.asc", "differ.asc"}), {"w.asc and ", "differ.asc", "disagree", "row 3, column 1 is 55 m"});
  // Joined only by a corner: not adjacent.
  write_asc(dir.file("corner.asc"), 3, 4, 30.0, 40.0, 10.0, base);
  refused(load({"w.asc", "corner.asc"}), {"corner.asc", "shares no edge"});
  // Adjacent, but a frame of nodata round the east tile leaves it outside the largest valid
  // rectangle: refused, not dropped with a note.
  std::vector<double> framed(4 * 3, -9999.0);
  framed[1 * 3 + 1] = 10.0;
  framed[2 * 3 + 1] = 10.0;
  write_text(dir.file("thin.asc"), "");
  {
    std::string t = "ncols 3\nnrows 4\nxllcorner 30\nyllcorner 0\ncellsize 10\nNODATA_value -9999\n";
    for (std::size_t r = 0; r < 4; ++r) {
      for (std::size_t c = 0; c < 3; ++c) t += fmt::format("{} ", framed[r * 3 + c]);
      t += "\n";
    }
    write_text(dir.file("thin.asc"), t);
  }
  write_asc(dir.file("wide.asc"), 3, 12, -30.0, -40.0, 10.0, std::vector<double>(36, 10.0));
  refused(load({"w.asc", "thin.asc", "wide.asc"}), {"thin.asc", "leaves this tile out"});
}

TEST(LoadDem, BadFilesGiveErrorsNamingThem) {
  TempDir dir;
  const std::string missing = dir.file("missing.tif");
  const DemLoadResult a = load_dem({missing}, std::nullopt);
  EXPECT_FALSE(a.ok());
  EXPECT_NE(a.error.find(missing), std::string::npos) << a.error;

  const std::string empty = dir.file("empty.asc");
  write_text(empty, "");
  const DemLoadResult b = load_dem({empty}, std::nullopt);
  EXPECT_FALSE(b.ok());
  EXPECT_NE(b.error.find(empty), std::string::npos) << b.error;
  EXPECT_NE(b.error.find("empty file"), std::string::npos) << b.error;

  const std::string garbage = dir.file("garbage.tif");
  write_text(garbage, "this is not a raster\n");
  const DemLoadResult c = load_dem({garbage}, std::nullopt);
  EXPECT_FALSE(c.ok());
  EXPECT_NE(c.error.find(garbage), std::string::npos) << c.error;
  EXPECT_NE(c.error.find("GDAL: "), std::string::npos) << c.error;

  const std::string nan_path = dir.file("nan.tif");
  std::vector<float> values(16, 3.0F);
  values[5] = std::numeric_limits<float>::quiet_NaN();
  write_geotiff_4326(nan_path, 4, 4, 7.0, 45.0, 0.001, values);
  const DemLoadResult d = load_dem({nan_path}, std::nullopt);
  EXPECT_FALSE(d.ok());
  EXPECT_NE(d.error.find(nan_path), std::string::npos) << d.error;
  EXPECT_NE(d.error.find("NaN"), std::string::npos) << d.error;

  // GDAL's ASCII grid driver reads these as 0 m; each is refused with its row and column.
  for (const char* cell : {"nan", "NaN", "-nan", "inf", "-", "1.2.3", "4x", "0x10", "1e309"}) {
    const std::string asc = dir.file("cells.asc");
    write_text(asc, fmt::format("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 30\nNODATA_value -9999\n"
                                "1 2 3\n4 {} 6\n",
                                cell));
    const DemLoadResult g = load_dem({asc}, std::nullopt);
    EXPECT_FALSE(g.ok()) << cell;
    EXPECT_NE(g.error.find("row 2, column 2"), std::string::npos) << g.error;
    EXPECT_NE(g.error.find(asc), std::string::npos) << g.error;
  }
  {
    // The header's nodata value and exponents are numbers; a border of nodata is cropped as before.
    const std::string asc = dir.file("fine.asc");
    write_text(asc, "NCOLS 3\nNROWS 3\nXLLCENTER 15\nYLLCENTER 15\nCELLSIZE 30\nNODATA_VALUE -9999\n"
                    "-9999 -9999 -9999\n1e1 2.5E0 3\n4 5 6\n");
    const DemLoadResult g = load_dem({asc}, std::nullopt);
    EXPECT_TRUE(g.ok()) << g.error;
  }
  // Not a regular file: a device, or a folder where a raster file belongs.
  const DemLoadResult dev = load_dem({"/dev/zero"}, std::nullopt);
  EXPECT_NE(dev.error.find("/dev/zero: is a device"), std::string::npos) << dev.error;

  const std::string rotated = dir.file("rotated.tif");
  {
    GDALAllRegister();
    GDALDatasetUniquePtr ds(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
        rotated.c_str(), 4, 4, 1, GDT_Float32, nullptr));
    double gt[6] = {0.0, 1.0, 0.2, 10.0, 0.2, -1.0};
    ds->SetGeoTransform(gt);
  }
  const DemLoadResult e = load_dem({rotated}, std::nullopt);
  EXPECT_FALSE(e.ok());
  EXPECT_NE(e.error.find("rotated"), std::string::npos) << e.error;

  const DemLoadResult f = load_dem({}, std::nullopt);
  EXPECT_FALSE(f.ok());
}

// ------------------------------------------------------------------------------------------
// load_footprints on small GeoJSON files

// A closed GeoJSON ring of (lon, lat) vertices.
std::string ring_json(const std::vector<std::pair<double, double>>& lon_lat) {
  std::string s = "[";
  for (std::size_t i = 0; i <= lon_lat.size(); ++i) {
    const auto& p = lon_lat[i % lon_lat.size()];
    s += fmt::format("{}[{:.9f},{:.9f}]", i == 0 ? "" : ",", p.first, p.second);
  }
  return s + "]";
}

std::string polygon_feature(const std::string& properties,
                            const std::vector<std::pair<double, double>>& lon_lat) {
  return fmt::format(R"({{"type":"Feature","properties":{{{}}},)"
                     R"("geometry":{{"type":"Polygon","coordinates":[{}]}}}})",
                     properties, ring_json(lon_lat));
}

// A square of side about 2 * half_m metres centred on (lat, lon).
std::vector<std::pair<double, double>> square(double lat, double lon, double half_m) {
  const double dlat = half_m / 111132.0;
  const double dlon = half_m / (111320.0 * std::cos(lat * geometry::kPi / 180.0));
  return {{lon - dlon, lat - dlat}, {lon + dlon, lat - dlat}, {lon + dlon, lat + dlat},
          {lon - dlon, lat + dlat}};
}

std::string feature_collection(const std::vector<std::string>& features) {
  std::string s = R"({"type":"FeatureCollection","features":[)";
  for (std::size_t i = 0; i < features.size(); ++i) s += (i == 0 ? "" : ",") + features[i];
  return s + "]}";
}

TEST(LoadFootprints, HeightFromAttributeLevelsOrDefault) {
  TempDir dir;
  const double lat = 48.0;
  const double lon = 11.0;
  const double d = 0.001;  // about 111 m north, 74 m east
  const auto bowtie = std::vector<std::pair<double, double>>{
      {lon - 0.0001, lat - 0.0001}, {lon + 0.0001, lat + 0.0001},
      {lon + 0.0001, lat - 0.0001}, {lon - 0.0001, lat + 0.0001}};
  const std::string path = dir.file("buildings.geojson");
  write_text(path, feature_collection({
                       polygon_feature(R"("building":"yes","height":12)", square(lat, lon, 10.0)),
                       polygon_feature(R"("building":"yes","building:levels":"4")",
                                       square(lat + d, lon, 10.0)),
                       polygon_feature(R"("building":"house")", square(lat, lon + d, 5.0)),
                       polygon_feature(R"("building":"yes","height":"40 ft")",
                                       square(lat - d, lon, 10.0)),
                       polygon_feature(R"("building":"no","height":7)", square(lat, lon - d, 5.0)),
                       polygon_feature(R"("building":"yes")", bowtie),
                   }));
  const world::Terrain ground = world::Terrain::flat(7.0);
  const FootprintLoadResult res =
      load_footprints(path, world::GeoOrigin{lat, lon, 0.0}, &ground, FootprintImportParams{});
  ASSERT_TRUE(res.ok()) << res.error;
  ASSERT_EQ(res.buildings.size(), 4U);
  EXPECT_EQ(res.skipped, 1U);
  EXPECT_EQ(res.heights_from_attribute, 2U);
  EXPECT_EQ(res.heights_from_levels, 1U);
  EXPECT_EQ(res.heights_by_default, 1U);
  bool warned_about_crossing = false;
  for (const auto& w : res.warnings) {
    if (w.find("crosses itself") != std::string::npos && w.find(path) != std::string::npos) {
      warned_about_crossing = true;
    }
  }
  EXPECT_TRUE(warned_about_crossing);

  const world::Building& tall = res.buildings[0];
  EXPECT_EQ(tall.footprint.size(), 4U);  // the closing duplicate vertex is dropped
  EXPECT_DOUBLE_EQ(tall.base_alt_m, 7.0);
  EXPECT_DOUBLE_EQ(tall.top_alt_m, 19.0);
  EXPECT_LT(tall.footprint.centroid().norm(), 0.05);
  const Box2 b = tall.footprint.bounds();
  EXPECT_NEAR(b.max.x() - b.min.x(), 20.0, 0.1);
  EXPECT_NEAR(b.max.y() - b.min.y(), 20.0, 0.1);

  const world::Building& levels = res.buildings[1];
  EXPECT_DOUBLE_EQ(levels.top_alt_m - levels.base_alt_m, 12.0);
  EXPECT_NEAR(levels.footprint.centroid().x(), 111.2, 0.5);  // north of the origin
  EXPECT_NEAR(levels.footprint.centroid().y(), 0.0, 0.05);

  const world::Building& house = res.buildings[2];
  EXPECT_DOUBLE_EQ(house.top_alt_m - house.base_alt_m, 10.0);
  EXPECT_NEAR(house.footprint.centroid().y(), 74.6, 0.5);  // east of the origin
  EXPECT_NEAR(house.footprint.centroid().x(), 0.0, 0.05);

  EXPECT_NEAR(res.buildings[3].top_alt_m - res.buildings[3].base_alt_m, 12.192, 1e-9);
  for (const auto& bld : res.buildings) EXPECT_TRUE(geometry::is_simple(bld.footprint));
}

TEST(LoadFootprints, OriginDefaultsToTheCentreOfTheFootprints) {
  TempDir dir;
  const std::string path = dir.file("two.geojson");
  // No "building" attribute anywhere: every polygon is a footprint.
  write_text(path, feature_collection({polygon_feature(R"("name":"a")", square(50.0, 8.0, 5.0)),
                                       polygon_feature(R"("name":"b")",
                                                       square(50.002, 8.004, 5.0))}));
  const FootprintLoadResult res = load_footprints(path, std::nullopt, nullptr, {});
  ASSERT_TRUE(res.ok()) << res.error;
  ASSERT_TRUE(res.origin.has_value());
  EXPECT_NEAR(res.origin->lat_deg, 50.001, 1e-8);
  EXPECT_NEAR(res.origin->lon_deg, 8.002, 1e-8);
  ASSERT_EQ(res.buildings.size(), 2U);
  const Vec2 a = res.buildings[0].footprint.centroid();
  const Vec2 b = res.buildings[1].footprint.centroid();
  EXPECT_NEAR(a.x(), -b.x(), 0.01);
  EXPECT_NEAR(a.y(), -b.y(), 0.05);
  EXPECT_DOUBLE_EQ(res.buildings[0].base_alt_m, 0.0);
  EXPECT_DOUBLE_EQ(res.buildings[0].top_alt_m, 10.0);
}

TEST(LoadFootprints, GeoPackageInWebMercatorMatchesTheGeoJson) {
  TempDir dir;
  const std::string geojson = dir.file("one.geojson");
  write_text(geojson, feature_collection({polygon_feature(R"("building":"yes","height":"9.5 m")",
                                                          square(47.0, 9.0, 15.0))}));
  const std::string gpkg = dir.file("one.gpkg");
  {
    GDALAllRegister();
    GDALDatasetUniquePtr src(
        GDALDataset::Open(geojson.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
    ASSERT_TRUE(src);
    const char* argv[] = {"-f", "GPKG", "-t_srs", "EPSG:3857", nullptr};
    GDALVectorTranslateOptions* options =
        GDALVectorTranslateOptionsNew(const_cast<char**>(argv), nullptr);
    GDALDatasetH src_handle = GDALDataset::ToHandle(src.get());
    GDALDatasetUniquePtr out(GDALDataset::FromHandle(
        GDALVectorTranslate(gpkg.c_str(), nullptr, 1, &src_handle, options, nullptr)));
    GDALVectorTranslateOptionsFree(options);
    ASSERT_TRUE(out);
  }
  const world::GeoOrigin origin{47.0, 9.0, 0.0};
  const FootprintLoadResult a = load_footprints(geojson, origin, nullptr, {});
  const FootprintLoadResult b = load_footprints(gpkg, origin, nullptr, {});
  ASSERT_TRUE(a.ok()) << a.error;
  ASSERT_TRUE(b.ok()) << b.error;
  ASSERT_EQ(a.buildings.size(), 1U);
  ASSERT_EQ(b.buildings.size(), 1U);
  EXPECT_DOUBLE_EQ(b.buildings[0].top_alt_m, 9.5);
  ASSERT_EQ(b.buildings[0].footprint.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT((a.buildings[0].footprint.vertices[i] - b.buildings[0].footprint.vertices[i]).norm(),
              1e-3);
  }
}

TEST(LoadFootprints, BadInputGivesErrorsNamingTheFileOrField) {
  TempDir dir;
  const std::string missing = dir.file("none.geojson");
  const FootprintLoadResult a = load_footprints(missing, std::nullopt, nullptr, {});
  EXPECT_FALSE(a.ok());
  EXPECT_NE(a.error.find(missing), std::string::npos) << a.error;

  const std::string path = dir.file("odd.geojson");
  write_text(path, feature_collection({polygon_feature(R"("height":"tall")",
                                                       square(50.0, 8.0, 5.0))}));
  const FootprintLoadResult b = load_footprints(path, std::nullopt, nullptr, {});
  ASSERT_TRUE(b.ok()) << b.error;
  ASSERT_EQ(b.buildings.size(), 1U);
  EXPECT_EQ(b.heights_by_default, 1U);
  ASSERT_FALSE(b.warnings.empty());
  EXPECT_NE(b.warnings[0].find("'height'"), std::string::npos) << b.warnings[0];

  FootprintImportParams params;
  params.metres_per_level = 0.0;
  const FootprintLoadResult c = load_footprints(path, std::nullopt, nullptr, params);
  EXPECT_NE(c.error.find("metres_per_level"), std::string::npos) << c.error;
}

TEST(LoadFootprints, ImpossibleHeightsAndPointsOffTheEarthAreNamedNotTaken) {
  TempDir dir;
  const std::string path = dir.file("odd.geojson");
  write_text(path, feature_collection({polygon_feature(R"("height":"1e300")", square(50.0, 8.0, 5.0)),
                                       polygon_feature(R"("height":"2500 m")", square(50.001, 8.0, 5.0)),
                                       polygon_feature(R"("height":"20")", square(95.0, 8.0, 5.0)),
                                       polygon_feature(R"("height":"20")", square(50.002, 8.0, 5.0))}));
  const FootprintLoadResult r = load_footprints(path, std::nullopt, nullptr, {});
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.buildings.size(), 3U);  // the one at latitude 95 is skipped
  EXPECT_EQ(r.heights_by_default, 2U);
  std::string all;
  for (const std::string& w : r.warnings) all += w + "\n";
  EXPECT_NE(all.find("'1e300' is not a height in (0, 2000] m"), std::string::npos) << all;
  EXPECT_NE(all.find("'2500 m' is not a height"), std::string::npos) << all;
  EXPECT_NE(all.find("off the Earth"), std::string::npos) << all;
}

TEST(ParseLengthM, AcceptsOsmUnits) {
  EXPECT_EQ(parse_length_m("12"), 12.0);
  EXPECT_EQ(parse_length_m(" 12.5 m"), 12.5);
  EXPECT_EQ(parse_length_m("12,5"), 12.5);
  EXPECT_EQ(parse_length_m("7 metres"), 7.0);
  EXPECT_NEAR(*parse_length_m("40 ft"), 12.192, 1e-12);
  EXPECT_NEAR(*parse_length_m("12'6\""), 3.81, 1e-12);
  EXPECT_FALSE(parse_length_m("tall").has_value());
  EXPECT_FALSE(parse_length_m("12 furlongs").has_value());
  EXPECT_FALSE(parse_length_m("").has_value());
}

TEST(ParseOsmOtherTags, ReadsQuotedPairsWithEscapes) {
  const auto tags = parse_osm_other_tags(
      R"("building:levels"=>"3","height"=>"12 m","name"=>"the \"old\" mill")");
  ASSERT_EQ(tags.size(), 3U);
  EXPECT_EQ(tags.at("building:levels"), "3");
  EXPECT_EQ(tags.at("height"), "12 m");
  EXPECT_EQ(tags.at("name"), "the \"old\" mill");
  EXPECT_TRUE(parse_osm_other_tags("").empty());
}

// ------------------------------------------------------------------------------------------
// Real data (scripts/fetch-test-data.sh)

std::string test_data_dir() {
  if (const char* env = std::getenv("MAVOID_TEST_DATA"); env != nullptr && *env != '\0') {
    return env;
  }
#ifdef MAVOID_TEST_DATA_DIR
  return MAVOID_TEST_DATA_DIR;
#else
  return "test-data";
#endif
}

// Path of a fetched file, or empty when it is missing.
std::string real_file(const std::string& name) {
  const fs::path p = fs::path(test_data_dir()) / name;
  return fs::exists(p) ? p.string() : std::string();
}

#define REQUIRE_REAL_FILE(var, name)                                                       \
  const std::string var = real_file(name);                                                 \
  if (var.empty()) {                                                                       \
    GTEST_SKIP() << name << " not in " << test_data_dir()                                  \
                 << "; run scripts/fetch-test-data.sh (or set MAVOID_TEST_DATA)";          \
  }

TEST(RealData, VolcanoAsciiGrid) {
  REQUIRE_REAL_FILE(path, "volcano.asc");
  const DemLoadResult res = load_dem({path}, std::nullopt);
  ASSERT_TRUE(res.ok()) << res.error;
  EXPECT_FALSE(res.origin.has_value());
  const world::HeightGrid& g = *res.grid;
  // vega-datasets' volcano.json is {width: 87, height: 61}: R's 87 x 61 matrix transposed.
  EXPECT_EQ(g.cols, 87U);
  EXPECT_EQ(g.rows, 61U);
  EXPECT_DOUBLE_EQ(g.spacing_east_m, 10.0);
  EXPECT_DOUBLE_EQ(g.spacing_north_m, 10.0);
  EXPECT_DOUBLE_EQ(g.east_of_col0_m, 5.0);
  EXPECT_DOUBLE_EQ(g.north_of_row0_m, 605.0);
  const auto [lo, hi] = std::minmax_element(g.heights_m.begin(), g.heights_m.end());
  EXPECT_DOUBLE_EQ(*lo, 94.0);
  EXPECT_DOUBLE_EQ(*hi, 195.0);
  EXPECT_DOUBLE_EQ(g.at(0, 0), 103.0);  // first value of the JSON, its north-west post
  EXPECT_TRUE(res.warnings.empty());
  EXPECT_EQ(world::validate(g), "");
  const world::Terrain terrain = world::Terrain::from_grid(g);
  EXPECT_DOUBLE_EQ(terrain.height_at(Vec2(605.0, 5.0)), 103.0);
}

TEST(RealData, SanFranciscoTilesMosaicAndWarp) {
  REQUIRE_REAL_FILE(tile1, "elevation1.tif");
  REQUIRE_REAL_FILE(tile2, "elevation2.tif");
  const DemLoadResult res = load_dem({tile1, tile2}, std::nullopt);
  ASSERT_TRUE(res.ok()) << res.error;
  ASSERT_TRUE(res.origin.has_value());
  // The two 1 arc-second tiles together span 37.790-37.800 N, 122.409-122.397 W.
  EXPECT_NEAR(res.origin->lat_deg, 37.7953, 0.001);
  EXPECT_NEAR(res.origin->lon_deg, -122.4029, 0.001);
  const world::HeightGrid& g = *res.grid;
  const Box2 box = res.terrain().extent();
  EXPECT_NEAR(box.max.x() - box.min.x(), 1140.0, 100.0);  // 0.0103 deg of latitude
  EXPECT_NEAR(box.max.y() - box.min.y(), 1030.0, 100.0);  // 0.0128 deg of longitude
  EXPECT_NEAR(0.5 * (box.min.x() + box.max.x()), 0.0, 50.0);
  EXPECT_NEAR(0.5 * (box.min.y() + box.max.y()), 0.0, 50.0);
  const auto [lo, hi] = std::minmax_element(g.heights_m.begin(), g.heights_m.end());
  // Downtown San Francisco by the Bay: a few cells dip below sea level along the piers.
  EXPECT_GT(*lo, -50.0);
  EXPECT_LT(*hi, 300.0);
  EXPECT_GT(*hi, 50.0);
  for (double h : g.heights_m) ASSERT_TRUE(std::isfinite(h));
  EXPECT_EQ(world::validate(g), "");
  // Both tiles have a nodata frame on their northern (and the western tile on its east and
  // west) edges; the mosaic covers the inner one and crops the outer.
  EXPECT_FALSE(res.warnings.empty());

  // The mosaic is wider than either tile alone.
  const DemLoadResult one = load_dem({tile1}, res.origin);
  ASSERT_TRUE(one.ok()) << one.error;
  EXPECT_LT(one.terrain().extent().max.y() - one.terrain().extent().min.y(), 0.7 * (box.max.y() - box.min.y()));
}

TEST(RealData, OsmBuildings) {
  REQUIRE_REAL_FILE(path, "planet_10.068,48.135_10.071,48.137.osm");
  const FootprintLoadResult res = load_footprints(path, std::nullopt, nullptr, {});
  ASSERT_TRUE(res.ok()) << res.error;
  // The file tags 33 ways as buildings, some cut by the extract's bounding box: way 275490779
  // kept one node, and GDAL's OSM driver drops it; way 275490781 lost the nodes outside the box
  // and its remaining ring crosses itself (edges 7-8 and 9-0), so it is skipped. Way
  // 514007867 kept a 3-node sliver of 0.007 m2, simple and so kept.
  EXPECT_EQ(res.buildings.size(), 31U);
  std::string warnings;
  for (const auto& w : res.warnings) warnings += w + "\n";
  ASSERT_EQ(res.skipped, 1U) << warnings;
  EXPECT_NE(warnings.find("way/275490781: ring crosses itself"), std::string::npos) << warnings;
  EXPECT_EQ(res.heights_from_levels, 8U);
  EXPECT_EQ(res.heights_by_default, 23U);
  EXPECT_EQ(res.heights_from_attribute, 0U);
  ASSERT_TRUE(res.origin.has_value());
  EXPECT_NEAR(res.origin->lat_deg, 48.136, 0.001);
  EXPECT_NEAR(res.origin->lon_deg, 10.0695, 0.0015);
  for (const auto& b : res.buildings) {
    EXPECT_TRUE(geometry::is_simple(b.footprint)) << b.id;
    EXPECT_GE(b.footprint.size(), 3U) << b.id;
    EXPECT_LT(b.footprint.bounds().max.norm(), 300.0) << b.id;
    EXPECT_LT(b.footprint.bounds().min.norm(), 300.0) << b.id;
    EXPECT_GT(std::abs(b.footprint.signed_area()), 0.0) << b.id;
    EXPECT_EQ(b.id.rfind("way/", 0), 0U) << b.id;
    const double h = b.top_alt_m - b.base_alt_m;
    EXPECT_TRUE(h == 6.0 || h == 10.0) << b.id << " " << h;  // 2 levels x 3 m, or default
  }
}

}  // namespace
}  // namespace mavoid::io
