// Planning over real data that no one on the team wrote (docs/architecture.md, "Real data"):
// R's volcano DEM, the two San Francisco GeoTIFF tiles, and an OpenStreetMap building extract,
// each loaded the way `mavoid plan --dem/--buildings` loads them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "mavoid/ground/world_sources.hpp"

using namespace mavoid;
using geometry::Vec3;
using planning::AltitudeMode;

namespace {
std::string data(const std::string& name) {
  const char* env = std::getenv("MAVOID_TEST_DATA");
  const std::string dir = (env && *env) ? env : MAVOID_TEST_DATA_DIR;
  return (std::filesystem::path(dir) / name).string();
}
#define REQUIRE_DATA(name)                                                                   \
  if (!std::filesystem::exists(data(name)))                                                  \
  GTEST_SKIP() << data(name) << " is missing; run scripts/fetch-test-data.sh"

// Plans over the world and checks every rule on the result; returns the result.
planning::PlanResult plan_and_check(const world::World& w, const Vec3& start, const Vec3& goal,
                                    planning::PlannerParams p, std::uint64_t seed) {
  geometry::Rng rng(seed);
  p.max_iterations = 200000;
  const planning::PlanResult r = planning::plan_path(w, start, goal, p, rng);
  EXPECT_TRUE(r.found()) << r.message;
  if (r.found()) {
    const auto v = planning::PathRules(w, r.flight).check(r.waypoints);
    EXPECT_FALSE(v) << v->message;
  }
  return r;
}
}  // namespace

TEST(RealData, ConstantHeightOverTheVolcano) {
  REQUIRE_DATA("volcano.asc");
  ground::WorldSources o;
  o.dem_files = {data("volcano.asc")};
  const ground::LoadedWorld lw = ground::load_world(o);
  ASSERT_TRUE(lw.error.empty()) << lw.error;
  const world::World& w = *lw.world;
  const geometry::Box2 ext = w.terrain().extent();
  planning::PlannerParams p;
  p.flight.mode = AltitudeMode::kConstantHeight;
  p.flight.height_agl_m = 40.0;
  p.flight.turn_radius_m = 30.0;
  p.flight.max_climb_rad = p.flight.max_descent_rad = geometry::deg_to_rad(30.0);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Vec3 start(ext.min.x() + 40, ext.min.y() + 40, 0);
    const Vec3 goal(ext.max.x() - 40, ext.max.y() - 40, 0);
    const planning::PlanResult r = plan_and_check(w, start, goal, p, seed);
    for (const Vec3& q : r.waypoints)
      EXPECT_NEAR(geometry::altitude_of(q), w.terrain().height_at(geometry::horizontal(q)) + 40.0, 1e-6);
  }
}

TEST(RealData, ConstantHeightOverSanFranciscoTiles) {
  REQUIRE_DATA("elevation1.tif");
  REQUIRE_DATA("elevation2.tif");
  ground::WorldSources o;
  o.dem_files = {data("elevation1.tif"), data("elevation2.tif")};
  const ground::LoadedWorld lw = ground::load_world(o);
  ASSERT_TRUE(lw.error.empty()) << lw.error;
  const world::World& w = *lw.world;
  ASSERT_TRUE(w.origin().has_value());
  const geometry::Box2 ext = w.terrain().extent();
  planning::PlannerParams p;
  p.flight.mode = AltitudeMode::kConstantHeight;
  p.flight.height_agl_m = 80.0;
  p.flight.max_climb_rad = p.flight.max_descent_rad = geometry::deg_to_rad(25.0);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    plan_and_check(w, Vec3(ext.min.x() + 60, ext.min.y() + 60, 0), Vec3(ext.max.x() - 60, ext.max.y() - 60, 0), p, seed);
  }
}

TEST(RealData, AmongOpenStreetMapBuildings) {
  const std::string osm = "planet_10.068,48.135_10.071,48.137.osm";
  REQUIRE_DATA(osm);
  ground::WorldSources o;
  o.buildings_file = data(osm);
  const ground::LoadedWorld lw = ground::load_world(o);
  ASSERT_TRUE(lw.error.empty()) << lw.error;
  const world::World& w = *lw.world;
  ASSERT_GE(w.buildings().size(), 30u);
  const geometry::Box2 b = w.bounds().horizontal;
  planning::PlannerParams p;
  p.flight.turn_radius_m = 20.0;
  p.flight.clearance_m = 3.0;
  // At 12 m the aircraft must go round every building of four storeys or more.
  std::size_t in_the_way = 0;
  for (const world::Building& bd : w.buildings()) in_the_way += bd.top_alt_m + 3.0 >= 12.0;
  EXPECT_GT(in_the_way, 5u);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    plan_and_check(w, geometry::ned_from(b.min.x() + 20, b.min.y() + 20, 12),
                   geometry::ned_from(b.max.x() - 20, b.max.y() - 20, 12), p, seed);
  }
}
