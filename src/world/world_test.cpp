#include <gtest/gtest.h>

#include <random>

#include "mavoid/world/city.hpp"

using namespace mavoid::world;
using mavoid::geometry::Arc2;
using mavoid::geometry::Segment2;
using mavoid::geometry::Vec2;
using mavoid::geometry::Vec3;

namespace {
World one_box(double top_alt_m) {
  WorldBounds bounds{{{-500, -500}, {500, 500}}, 0.0, 500.0};
  std::vector<Building> b{{mavoid::geometry::make_rectangle({0, 0}, {20, 20}), 0.0, top_alt_m, "box"}};
  return World(bounds, Terrain::flat(), std::move(b));
}
}  // namespace

TEST(World, SegmentThroughBuildingIsBlockedAndOverItIsNot) {
  const World w = one_box(50.0);
  EXPECT_FALSE(w.segment_free(Vec3(-100, 10, -30), Vec3(100, 10, -30), 0.0));
  EXPECT_TRUE(w.segment_free(Vec3(-100, 10, -60), Vec3(100, 10, -60), 0.0));
  EXPECT_FALSE(w.segment_free(Vec3(-100, 10, -60), Vec3(100, 10, -60), 15.0));  // margin over the roof
  // Climbing past the building: below the roof at the wall, so blocked.
  EXPECT_FALSE(w.segment_free(Vec3(-100, 10, -20), Vec3(100, 10, -60), 0.0));  // 40 m at the wall
  // Climbing steeply enough to be above the roof before the wall.
  EXPECT_TRUE(w.segment_free(Vec3(-10, 10, -45), Vec3(-5, 10, -55), 0.0));
  // Sideways margin.
  EXPECT_TRUE(w.segment_free(Vec3(-100, 30, -30), Vec3(100, 30, -30), 9.9));
  EXPECT_FALSE(w.segment_free(Vec3(-100, 30, -30), Vec3(100, 30, -30), 10.1));
  // Below ground.
  EXPECT_FALSE(w.segment_free(Vec3(-100, 300, -3), Vec3(100, 300, -3), 5.0));
}

// A default-made world (no buildings, no index) answers every query instead of crashing.
TEST(World, DefaultMadeWorldAnswersQueries) {
  const World w;
  int seen = 0;
  w.for_each_building_in(Box2{Vec2{-10, -10}, Vec2{10, 10}}, [&](std::size_t) { ++seen; });
  EXPECT_EQ(seen, 0);
  EXPECT_FALSE(w.segment_obstruction(Segment2{Vec2{0, 0}, Vec2{5, 5}}, AltitudeSpan::linear_from(10, 10), 1.0, false));
}

TEST(World, WithBuildingsAndOtherBoundsKeepsTheMapAndItsAltitudeBounds) {
  const World w = one_box(50.0);
  std::vector<Building> extra{{mavoid::geometry::make_rectangle({100, 100}, {110, 110}), 0.0, 30.0, "extra"}};
  const World grown = w.with_buildings(extra, Box2{Vec2{-800, -600}, Vec2{700, 900}});
  ASSERT_EQ(grown.buildings().size(), 2u);
  EXPECT_EQ(grown.buildings()[0].id, "box");
  EXPECT_EQ(grown.buildings()[1].id, "extra");
  EXPECT_EQ(grown.bounds().horizontal.min, Vec2(-800, -600));
  EXPECT_EQ(grown.bounds().horizontal.max, Vec2(700, 900));
  EXPECT_EQ(grown.bounds().max_alt_m, 500.0);
  EXPECT_EQ(&grown.terrain(), &w.terrain());  // shared, not copied
  // Out of the old bounds, in the new: a point there is free only in the grown world.
  EXPECT_TRUE(w.point_obstruction(Vec3(-700, 0, -30), 0.0).has_value());
  EXPECT_FALSE(grown.point_obstruction(Vec3(-700, 0, -30), 0.0).has_value());
  EXPECT_FALSE(grown.segment_free(Vec3(105, 90, -20), Vec3(105, 120, -20), 0.0));
}

TEST(World, ArcAroundCornerRespectsMargin) {
  const World w = one_box(50.0);
  // A quarter circle of radius 10 about the corner (20, 20): stays exactly 10 m away.
  const Arc2 arc{{20, 20}, 10.0, 0.0, 0.5 * mavoid::geometry::kPi};
  EXPECT_FALSE(w.arc_obstruction(arc, AltitudeSpan::within(30, 30), 9.9).has_value());
  EXPECT_TRUE(w.arc_obstruction(arc, AltitudeSpan::within(30, 30), 10.1).has_value());
  EXPECT_FALSE(w.arc_obstruction(arc, AltitudeSpan::within(70, 80), 10.0).has_value());
}

TEST(World, ClearanceAndRaycast) {
  const World w = one_box(50.0);
  EXPECT_NEAR(w.clearance_m(Vec3(-10, 10, -30), 1000.0), 10.0, 1e-9);
  EXPECT_NEAR(w.clearance_m(Vec3(10, 10, -60), 1000.0), 10.0, 1e-9);   // above the roof
  EXPECT_NEAR(w.clearance_m(Vec3(-3, -4, -50), 1000.0), 5.0, 1e-9);    // from the corner
  const auto hit = w.raycast(Vec3(-100, 10, -30), Vec3(1, 0, 0), 400.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 100.0, 1e-6);
  EXPECT_FALSE(w.raycast(Vec3(-100, 10, -30), Vec3(-1, 0, 0), 50.0).has_value());
  const auto ground = w.raycast(Vec3(-100, 10, -30), Vec3(0, 0, 1), 400.0);  // straight down
  ASSERT_TRUE(ground.has_value());
  EXPECT_NEAR(*ground, 30.0, 1e-6);
}

// Property: the spatial index changes nothing: over many random cities and segments the
// indexed query agrees with testing every building.
TEST(World, IndexedQueriesAgreeWithBruteForce) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    CityParams p;
    p.seed = seed;
    p.blocks_per_side = 8;
    p.built_fraction = 0.7;
    const World w = generate_city(p);
    std::vector<World> singles;
    for (const Building& b : w.buildings()) singles.emplace_back(w.bounds(), Terrain::flat(), std::vector<Building>{b});
    std::mt19937_64 rng(seed * 7);
    std::uniform_real_distribution<double> xy(-50.0, 700.0);
    std::uniform_real_distribution<double> alt(10.0, 150.0);
    std::uniform_real_distribution<double> margin(0.0, 12.0);
    for (int k = 0; k < 200; ++k) {
      const Vec3 a(xy(rng), xy(rng), -alt(rng));
      const Vec3 b = k % 2 ? Vec3(xy(rng), xy(rng), -alt(rng)) : Vec3(a + Vec3(xy(rng) * 0.1 - 20, xy(rng) * 0.1 - 20, 0));
      const double m = margin(rng);
      bool brute_free = true;
      for (const World& s : singles) brute_free = brute_free && s.segment_free(a, b, m);
      EXPECT_EQ(w.segment_free(a, b, m), brute_free) << "seed " << seed << " k " << k;
    }
  }
}
