// Real terrain is exactly the raster (issue: "the raster is the truth"). Each raster is read here
// a second time straight through GDAL and OGR, with a bilinear interpolation written out in
// this file, and mavoid's terrain (the lattice placement, Terrain's queries) is checked
// against it: at every post, along a whole constant-height flight, and along the exported
// mission flown as straight legs. Rasters: R's volcano (local metres), the San Francisco
// tiles (1 arc-second, a mosaic), Luxembourg's 30 arc-second grid (coarse, non-square cells)
// and a UTM copy of it made with gdalwarp, plus a synthetic spike between posts.
#include <gtest/gtest.h>

#include <cpl_conv.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "mavoid/world/geodetic.hpp"
#include "mavoid/io/path_export.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/ground/world_sources.hpp"

using namespace mavoid;
using geometry::Box2;
using geometry::Vec2;
using geometry::Vec3;

namespace {

std::string data(const std::string& name) {
  const char* env = std::getenv("MAVOID_TEST_DATA");
  const std::string dir = (env && *env) ? env : MAVOID_TEST_DATA_DIR;
  return (std::filesystem::path(dir) / name).string();
}

// One raster as GDAL reads it: band 1, its geotransform and CRS, nothing of mavoid's.
struct RawRaster {
  int cols = 0, rows = 0;
  double gt[6] = {0, 1, 0, 0, 0, -1};
  std::vector<double> values;
  std::vector<bool> valid;
  std::unique_ptr<OGRCoordinateTransformation> from_wgs84, to_wgs84;  // null: local metres

  [[nodiscard]] double at(int r, int c) const { return values[static_cast<std::size_t>(r * cols + c)]; }
  [[nodiscard]] bool ok(int r, int c) const { return valid[static_cast<std::size_t>(r * cols + c)]; }
};

std::unique_ptr<RawRaster> read_raw(const std::string& path) {
  GDALAllRegister();
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) return nullptr;
  auto r = std::make_unique<RawRaster>();
  r->cols = ds->GetRasterXSize();
  r->rows = ds->GetRasterYSize();
  ds->GetGeoTransform(r->gt);
  GDALRasterBand* band = ds->GetRasterBand(1);
  r->values.resize(static_cast<std::size_t>(r->cols * r->rows));
  if (band->RasterIO(GF_Read, 0, 0, r->cols, r->rows, r->values.data(), r->cols, r->rows, GDT_Float64, 0, 0, nullptr) != CE_None)
    return nullptr;
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  for (double v : r->values) r->valid.push_back(std::isfinite(v) && !(has_nodata != 0 && v == nodata));
  if (const OGRSpatialReference* srs = ds->GetSpatialRef()) {
    OGRSpatialReference raster(*srs), wgs84;
    raster.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    wgs84.SetWellKnownGeogCS("WGS84");
    wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    r->from_wgs84.reset(OGRCreateCoordinateTransformation(&wgs84, &raster));
    r->to_wgs84.reset(OGRCreateCoordinateTransformation(&raster, &wgs84));
  }
  return r;
}

// The raster's coordinates of a local point, through latitude and longitude.
bool raster_xy(const RawRaster& r, const world::LocalFrame* frame, const Vec2& ne, double& x, double& y) {
  if (!r.from_wgs84) {
    x = ne.y();
    y = ne.x();
    return true;
  }
  const world::Geodetic g = frame->to_geodetic(Vec3(ne.x(), ne.y(), 0.0));
  x = g.lon_deg;
  y = g.lat_deg;
  return r.from_wgs84->Transform(1, &x, &y) != 0;
}

// Bilinear height between the four posts (pixel centres) round a point, when all are valid.
std::optional<double> raw_height(const RawRaster& r, const world::LocalFrame* frame, const Vec2& ne) {
  double x = 0, y = 0;
  if (!raster_xy(r, frame, ne, x, y)) return std::nullopt;
  const double u = (x - r.gt[0]) / r.gt[1] - 0.5, v = (y - r.gt[3]) / r.gt[5] - 0.5;
  const int c = static_cast<int>(std::floor(u)), rr = static_cast<int>(std::floor(v));
  if (c < 0 || rr < 0 || c + 1 >= r.cols || rr + 1 >= r.rows) return std::nullopt;
  if (!r.ok(rr, c) || !r.ok(rr, c + 1) || !r.ok(rr + 1, c) || !r.ok(rr + 1, c + 1)) return std::nullopt;
  const double fu = u - c, fv = v - rr;
  return (1 - fu) * (1 - fv) * r.at(rr, c) + fu * (1 - fv) * r.at(rr, c + 1) + (1 - fu) * fv * r.at(rr + 1, c) +
         fu * fv * r.at(rr + 1, c + 1);
}

// The height of any of the tiles at the point (adjacent tiles: at most one has all four posts).
std::optional<double> raw_height(const std::vector<std::unique_ptr<RawRaster>>& tiles, const world::LocalFrame* frame,
                                 const Vec2& ne) {
  for (const auto& t : tiles)
    if (auto h = raw_height(*t, frame, ne)) return h;
  return std::nullopt;
}

struct Case {
  std::vector<std::string> files;
  double height_agl_m;
  double turn_radius_m;
  double planning_spacing_m;  // for the upper-bound planning grid
};

class RealTerrain : public ::testing::TestWithParam<Case> {
 protected:
  // The case's rasters as `mavoid plan --dem ... [--dem-spacing]` loads them; empty when one
  // is missing (the test then skips).
  std::optional<ground::LoadedWorld> load(double planning_spacing_m) const {
    ground::WorldSources o;
    for (const std::string& f : GetParam().files) {
      if (!std::filesystem::exists(data(f))) return std::nullopt;
      o.dem_files.push_back(data(f));
    }
    o.dem_spacing_m = planning_spacing_m;
    return ground::load_world(o);
  }
};
#define LOAD_OR_SKIP(lw, spacing)                                                        \
  const std::optional<ground::LoadedWorld> lw##_loaded = load(spacing);                    \
  if (!lw##_loaded) GTEST_SKIP() << "test data missing; run scripts/fetch-test-data.sh"; \
  const ground::LoadedWorld& lw = *lw##_loaded;                                            \
  ASSERT_TRUE(lw.error.empty()) << lw.error

// At every post the simulator's surface is the post's value to 1 cm, and the planner's grid
// (with --dem-spacing) is never below it.
TEST_P(RealTerrain, EveryPostIsItsOwnValueAndThePlannerNeverSeesItLower) {
  const Case& k = GetParam();
  LOAD_OR_SKIP(lw, k.planning_spacing_m);
  ASSERT_TRUE(lw.planning.has_value());
  const world::Terrain& truth = lw.world->terrain();
  const world::Terrain& planning = lw.planning->terrain();
  std::optional<world::LocalFrame> frame;
  if (lw.world->origin()) frame.emplace(*lw.world->origin());
  const double origin_alt = lw.world->origin() ? lw.world->origin()->alt_m : 0.0;
  const Box2 ext = truth.extent();
  std::size_t checked = 0;
  double worst = 0.0;
  for (const std::string& f : k.files) {
    const auto raw = read_raw(data(f));
    ASSERT_TRUE(raw) << f;
    for (int r = 0; r < raw->rows; ++r) {
      for (int c = 0; c < raw->cols; ++c) {
        if (!raw->ok(r, c)) continue;
        double x = raw->gt[0] + (c + 0.5) * raw->gt[1], y = raw->gt[3] + (r + 0.5) * raw->gt[5];
        Vec2 ne(y, x);
        if (raw->to_wgs84) {
          ASSERT_TRUE(raw->to_wgs84->Transform(1, &x, &y));
          ne = frame->to_north_east(y, x);
        }
        if (!ext.contains(ne)) continue;
        const double want = raw->at(r, c) - (raw->to_wgs84 ? origin_alt : 0.0);
        worst = std::max(worst, std::abs(truth.height_at(ne) - want));
        ASSERT_NEAR(truth.height_at(ne), want, 0.01) << f << " post " << r << "," << c;
        ASSERT_GE(planning.height_at(ne), want - 0.01) << f << " post " << r << "," << c;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 500U);
  std::printf("%zu posts: largest difference %.2e m\n", checked, worst);
}

// A constant-height plan across the raster, flown by the 6-DOF aircraft: along the whole flight
// the simulator's ground is the raster's (1 cm), the aircraft stays above it, and a collision
// would be reported exactly when the raster says so. Then the exported missions: terrain-frame
// items at the planned height, and the AMSL legs flown straight keep the clearance.
TEST_P(RealTerrain, ConstantHeightFlightAndItsExportsAgainstTheRasterReadDirectly) {
  const Case& k = GetParam();
  LOAD_OR_SKIP(lw, 0.0);
  const world::World& w = *lw.world;
  std::vector<std::unique_ptr<RawRaster>> tiles;
  for (const std::string& f : k.files) tiles.push_back(read_raw(data(f)));
  const world::GeoOrigin origin = w.origin() ? *w.origin() : ground::kDefaultOrigin;
  const world::LocalFrame frame(origin);
  const bool geo = static_cast<bool>(tiles.front()->to_wgs84);
  const double origin_alt = geo ? origin.alt_m : 0.0;

  const Box2 ext = w.terrain().extent();
  const Vec2 span = ext.max - ext.min;
  planning::PlannerParams p;
  p.flight.mode = planning::AltitudeMode::kConstantHeight;
  p.flight.height_agl_m = k.height_agl_m;
  p.flight.turn_radius_m = k.turn_radius_m;
  p.max_iterations = 200000;
  const Vec3 start(ext.min.x() + 0.15 * span.x(), ext.min.y() + 0.15 * span.y(), 0.0);
  const Vec3 goal(ext.max.x() - 0.15 * span.x(), ext.max.y() - 0.15 * span.y(), 0.0);
  geometry::Rng rng(3);
  const planning::PlanResult plan = planning::plan_path(w, start, goal, p, rng);
  ASSERT_TRUE(plan.found()) << plan.message;

  sim::Mission mission{plan.waypoints, plan.flight};
  sim::SimParams sp;
  sp.model = aircraft::ModelKind::kSixDof;
  sp.telemetry_period_s = 0.5;
  const sim::FlightResult flight = sim::fly(w, mission, sp);
  ASSERT_EQ(flight.status, sim::SimStatus::kOk) << flight.message;
  double min_agl = 1e9, worst_ground = 0.0;
  std::size_t compared = 0;
  for (const sim::TelemetrySample& s : flight.telemetry) {
    const auto raw = raw_height(tiles, geo ? &frame : nullptr, geometry::horizontal(s.position_ned_m));
    if (!raw) continue;  // between two tiles, or over an edge post cropped away
    const double ground = *raw - origin_alt;
    worst_ground = std::max(worst_ground, std::abs(s.terrain_height_m - ground));
    min_agl = std::min(min_agl, geometry::altitude_of(s.position_ned_m) - ground);
    ++compared;
  }
  EXPECT_GT(compared, flight.telemetry.size() / 2);
  EXPECT_LT(worst_ground, 0.01) << "the simulator's ground is not the raster's";
  EXPECT_EQ(flight.summary.collided, min_agl < 0.0);
  EXPECT_FALSE(flight.summary.collided);
  EXPECT_GT(min_agl, 0.25 * k.height_agl_m);

  const io::MissionFiles files = io::mission_files(plan.waypoints, plan.flight, w.terrain(), frame);
  const nlohmann::json terrain_plan = nlohmann::json::parse(files.plan);
  for (const nlohmann::json& item : terrain_plan["mission"]["items"]) {
    EXPECT_EQ(item["frame"], 10);
    EXPECT_NEAR(item["Altitude"].get<double>(), k.height_agl_m, 1e-6);
  }
  // path-amsl.plan: each item's height above mean sea level less the raster at its own
  // latitude and longitude is the planned height (or more, where a leg was raised); each leg,
  // flown straight from one latitude and longitude to the next, keeps the clearance.
  const nlohmann::json amsl = nlohmann::json::parse(files.plan_amsl);
  std::vector<world::Geodetic> items;
  for (const nlohmann::json& item : amsl["mission"]["items"]) {
    EXPECT_EQ(item["frame"], 0);
    items.push_back({item["params"][4].get<double>(), item["params"][5].get<double>(), item["Altitude"].get<double>()});
  }
  ASSERT_GE(items.size(), plan.waypoints.size());
  std::size_t sampled = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Vec3 at = frame.to_ned(items[i]);
    if (const auto raw = raw_height(tiles, geo ? &frame : nullptr, geometry::horizontal(at))) {
      EXPECT_GE(items[i].alt_m - (*raw + (geo ? 0.0 : origin.alt_m)), k.height_agl_m - 0.01) << "item " << i;
    }
    if (i + 1 == items.size()) break;
    for (int s = 0; s <= 400; ++s) {
      const double f = s / 400.0;
      const world::Geodetic g{items[i].lat_deg + f * (items[i + 1].lat_deg - items[i].lat_deg),
                           items[i].lon_deg + f * (items[i + 1].lon_deg - items[i].lon_deg),
                           items[i].alt_m + f * (items[i + 1].alt_m - items[i].alt_m)};
      const Vec3 q = frame.to_ned(g);
      const auto raw = raw_height(tiles, geo ? &frame : nullptr, geometry::horizontal(q));
      if (!raw) continue;
      ++sampled;
      ASSERT_GE(geometry::altitude_of(q) - (*raw - origin_alt), plan.flight.clearance_m - 0.05) << "leg " << i << " at " << f;
    }
  }
  EXPECT_GT(sampled, 300U);
}

INSTANTIATE_TEST_SUITE_P(
    Rasters, RealTerrain,
    ::testing::Values(Case{{"volcano.asc"}, 40.0, 30.0, 25.0}, Case{{"elevation1.tif", "elevation2.tif"}, 40.0, 40.0, 60.0},
                      Case{{"luxembourg-elev.tif"}, 80.0, 60.0, 2000.0},
                      Case{{"luxembourg-elev-utm32.tif"}, 80.0, 60.0, 1500.0}),
    [](const ::testing::TestParamInfo<Case>& param) {
      std::string n = param.param.files.front();
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

// A single post 48 m above flat ground, in a geographic raster: warping it onto a new grid
// used to shave it to a fraction of its height. It stands at its full height now, and a flight
// at 25 m over the ground either clears it or reports the collision.
TEST(RealTerrainSpike, ANarrowSpikeBetweenPostsIsClearedOrReported) {
  const std::string path = (std::filesystem::temp_directory_path() / ("mavoid-spike-" + std::to_string(::getpid()) + ".tif")).string();
  const int n = 41;
  const double cell = 3.0 / 3600.0;  // 3 arc-seconds: 93 m by 64 m at 46 deg
  {
    GDALAllRegister();
    GDALDatasetUniquePtr ds(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(path.c_str(), n, n, 1, GDT_Float32, nullptr));
    ASSERT_TRUE(ds);
    double gt[6] = {8.0, cell, 0.0, 46.0 + n * cell, 0.0, -cell};
    ds->SetGeoTransform(gt);
    OGRSpatialReference srs;
    srs.importFromEPSG(4326);
    ds->SetSpatialRef(&srs);
    std::vector<float> v(static_cast<std::size_t>(n * n), 500.0f);
    v[static_cast<std::size_t>(20 * n + 20)] = 548.0f;
    ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, n, n, v.data(), n, n, GDT_Float32, 0, 0, nullptr), CE_None);
  }
  ground::WorldSources o;
  o.dem_files = {path};
  const ground::LoadedWorld lw = ground::load_world(o);
  std::filesystem::remove(path);
  ASSERT_TRUE(lw.error.empty()) << lw.error;
  const world::World& w = *lw.world;
  const world::LocalFrame frame(*w.origin());
  const Vec2 spike = frame.to_north_east(46.0 + (n - 20 - 0.5) * cell, 8.0 + 20.5 * cell);
  EXPECT_NEAR(w.terrain().height_at(spike), 548.0, 0.01);

  // Straight over it, west to east, as given waypoints (the planner would route round it).
  sim::Mission m;
  m.flight.mode = planning::AltitudeMode::kConstantHeight;
  m.flight.height_agl_m = 25.0;
  m.flight.turn_radius_m = 60.0;
  m.waypoints = {Vec3(spike.x(), spike.y() - 1000.0, -525.0), Vec3(spike.x(), spike.y() + 1000.0, -525.0)};
  for (const aircraft::ModelKind model : {aircraft::ModelKind::kGuidance, aircraft::ModelKind::kSixDof}) {
    sim::SimParams sp;
    sp.model = model;
    sp.telemetry_period_s = 0.0;
    const sim::FlightResult f = sim::fly(w, m, sp);
    ASSERT_EQ(f.status, sim::SimStatus::kOk) << f.message;
    double min_agl = 1e9;
    for (const sim::TelemetrySample& s : f.telemetry)
      min_agl = std::min(min_agl, geometry::altitude_of(s.position_ned_m) - w.terrain().height_at(geometry::horizontal(s.position_ned_m)));
    std::printf("%s: collided %d, least height over the ground %.1f m\n", model == aircraft::ModelKind::kSixDof ? "6-DOF" : "guidance",
                f.summary.collided ? 1 : 0, min_agl);
    // Whatever the aircraft did, the summary says what happened at the spike.
    EXPECT_EQ(f.summary.collided, min_agl <= 0.0) << "min height over the ground " << min_agl;
    if (!f.summary.collided) {
      EXPECT_GT(min_agl, 0.0);
    }
  }
}

}  // namespace
