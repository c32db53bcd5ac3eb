// World assembly from its sources (world_sources.hpp): the generated city, world files, and
// every refusal naming what is wrong. Rasters and footprints from real data are in
// real_data_plan_test and real_terrain_test.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "mavoid/fixtures/text.hpp"
#include "mavoid/fixtures/hand_made.hpp"
#include "mavoid/ground/world_sources.hpp"
#include "mavoid/io/world_json.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mavoid;
using fixtures::contains;
using geometry::Vec2;


// A file under a fresh folder of the system's temporary directory, removed at the end.
class TempFile {
 public:
  explicit TempFile(const std::string& name, const std::string& content) {
    dir_ = fs::temp_directory_path() / ("mavoid_ground_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(dir_);
    path_ = dir_ / name;
    std::ofstream(path_, std::ios::binary) << content;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  [[nodiscard]] std::string path() const { return path_.string(); }

 private:
  static inline int counter_ = 0;
  fs::path dir_, path_;
};

TEST(WorldSources, NoSourceIsTheGeneratedCityAtTheDefaultOrigin) {
  ground::WorldSources s;
  s.city.blocks_per_side = 4;
  s.city.seed = 7;
  const ground::LoadedWorld lw = ground::load_world(s);
  ASSERT_TRUE(lw.error.empty()) << lw.error;
  const world::World expected = world::generate_city(s.city);
  ASSERT_EQ(lw.world->buildings().size(), expected.buildings().size());
  for (std::size_t i = 0; i < expected.buildings().size(); ++i)
    EXPECT_EQ(lw.world->buildings()[i].top_alt_m, expected.buildings()[i].top_alt_m);
  ASSERT_TRUE(lw.world->origin().has_value());
  EXPECT_EQ(lw.world->origin()->lat_deg, ground::kDefaultOrigin.lat_deg);
  ASSERT_TRUE(lw.generator.has_value());
  EXPECT_EQ(lw.generator->seed, 7u);
  EXPECT_FALSE(lw.planning.has_value());
  EXPECT_TRUE(lw.inputs.empty());

  s.origin = world::GeoOrigin{51.5, -0.1, 20.0};
  const ground::LoadedWorld london = ground::load_world(s);
  ASSERT_TRUE(london.error.empty()) << london.error;
  EXPECT_EQ(london.world->origin()->lat_deg, 51.5);
  EXPECT_EQ(london.world->origin()->alt_m, 20.0);
}

TEST(WorldSources, RefusalsNameWhatIsWrong) {
  ground::WorldSources bad_origin;
  bad_origin.origin = world::GeoOrigin{91.0, 0.0, 0.0};
  EXPECT_TRUE(contains(ground::load_world(bad_origin).error, "latitude")) << ground::load_world(bad_origin).error;
  bad_origin.origin = world::GeoOrigin{0.0, 0.0, std::nan("")};
  EXPECT_FALSE(ground::load_world(bad_origin).error.empty());

  for (const double spacing : {-1.0, 1e4 + 1.0, std::nan("")}) {
    ground::WorldSources s;
    s.dem_spacing_m = spacing;
    const std::string error = ground::load_world(s).error;
    EXPECT_TRUE(contains(error, "--dem-spacing") && contains(error, "[0, 10000]")) << error;
  }
  ground::WorldSources city_spacing;
  city_spacing.dem_spacing_m = 10.0;
  EXPECT_TRUE(contains(ground::load_world(city_spacing).error, "applies only to a DEM"));

  ground::WorldSources both;
  both.world_file = "w.json";
  both.dem_files = {"t.tif"};
  EXPECT_TRUE(contains(ground::load_world(both).error, "cannot be combined"));

  ground::WorldSources bad_city;
  bad_city.city.street_width_m = -5.0;
  EXPECT_TRUE(contains(ground::load_world(bad_city).error, "city: ")) << ground::load_world(bad_city).error;

  ground::WorldSources missing;
  missing.world_file = "/nonexistent/world.json";
  const ground::LoadedWorld lw = ground::load_world(missing);
  EXPECT_TRUE(contains(lw.error, "/nonexistent/world.json")) << lw.error;
  EXPECT_FALSE(lw.world.has_value());
}

TEST(WorldSources, AWorldFileLoadsAsWrittenAndItsGridBoundsThePlannersTerrainFromAbove) {
  const world::World written = fixtures::grid_world();
  const TempFile file("world.json", io::world_to_json(written, std::nullopt));
  ground::WorldSources s;
  s.world_file = file.path();
  const ground::LoadedWorld lw = ground::load_world(s);
  ASSERT_TRUE(lw.error.empty()) << lw.error;
  EXPECT_EQ(lw.inputs, std::vector<std::string>{file.path()});
  EXPECT_EQ(lw.world->buildings().size(), written.buildings().size());
  EXPECT_FALSE(lw.generator.has_value());
  EXPECT_EQ(&lw.planning_world(), &*lw.world);

  s.dem_spacing_m = 70.0;
  const ground::LoadedWorld coarse = ground::load_world(s);
  ASSERT_TRUE(coarse.error.empty()) << coarse.error;
  ASSERT_TRUE(coarse.planning.has_value());
  EXPECT_EQ(&coarse.planning_world(), &*coarse.planning);
  ASSERT_FALSE(coarse.notes.empty());
  EXPECT_TRUE(contains(coarse.notes.front(), "--dem-spacing 70 m"));
  // Never optimistic: over the whole terrain the planner's ground is at or above the truth's.
  const geometry::Box2 extent = written.terrain().extent();
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const Vec2 p(extent.min.x() + (extent.max.x() - extent.min.x()) * i / 40.0,
                   extent.min.y() + (extent.max.y() - extent.min.y()) * j / 40.0);
      ASSERT_GE(coarse.planning->terrain().height_at(p), coarse.world->terrain().height_at(p) - 1e-9) << p.transpose();
    }
}

TEST(WorldSources, AFlatWorldFileTakesNoPlanningGrid) {
  world::CityParams c;
  c.blocks_per_side = 3;
  const TempFile file("city.json", io::world_to_json(world::generate_city(c), c));
  ground::WorldSources s;
  s.world_file = file.path();
  const ground::LoadedWorld lw = ground::load_world(s);
  ASSERT_TRUE(lw.error.empty()) << lw.error;
  ASSERT_TRUE(lw.generator.has_value());  // the city's shape travels in its file
  s.dem_spacing_m = 10.0;
  EXPECT_TRUE(contains(ground::load_world(s).error, "flat terrain"));
}

TEST(WorldSources, ScenarioSourcesAreTheScenariosWorld) {
  io::Scenario sc;
  sc.world_kind = io::Scenario::WorldKind::kImport;
  sc.dem_paths = {"a.tif", "b.tif"};
  sc.buildings_file = "b.geojson";
  sc.origin = world::GeoOrigin{1.0, 2.0, 3.0};
  sc.dem_spacing_m = 25.0;
  sc.default_building_height_m = 12.0;
  const ground::WorldSources s = ground::world_sources_of(sc);
  EXPECT_EQ(s.dem_files, sc.dem_paths);
  EXPECT_EQ(s.buildings_file, "b.geojson");
  EXPECT_TRUE(s.world_file.empty());
  ASSERT_TRUE(s.origin.has_value());
  EXPECT_EQ(s.origin->alt_m, 3.0);
  EXPECT_EQ(s.dem_spacing_m, 25.0);
  EXPECT_EQ(s.default_building_height_m, 12.0);

  sc.world_kind = io::Scenario::WorldKind::kCity;
  world::CityParams c;
  c.blocks_per_side = 6;
  sc.city = c;
  const ground::WorldSources city = ground::world_sources_of(sc);
  EXPECT_TRUE(city.dem_files.empty());
  EXPECT_EQ(city.city.blocks_per_side, 6);
}

}  // namespace
