// World::raycast and Terrain::raycast: hand cases with known answers, and a property test
// against an independent reference (bisection on the exact segment test, the method the
// analytic ray cast replaced).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include "mavoid/geometry/random.hpp"
#include "mavoid/world/city.hpp"

using namespace mavoid::world;
using mavoid::geometry::Polygon2;
using mavoid::geometry::Rng;
using mavoid::geometry::Vec2;
using mavoid::geometry::Vec3;
using mavoid::geometry::make_rectangle;
using mavoid::geometry::ned_from;
using mavoid::geometry::uniform;
using mavoid::geometry::uniform01;

namespace {

constexpr double kRange = 400.0;

// Reference: the first contact is where the prefix of the ray stops being free of
// World::segment_obstruction (margin 0). 52 halvings of 400 m leave under 1e-13 m.
std::optional<double> bisection_raycast(const World& w, const Vec3& o, const Vec3& dir, double range) {
  const Vec3 end = o + dir * (range / dir.norm());
  if (w.segment_free(o, end, 0.0)) return std::nullopt;
  if (!w.segment_free(o, o, 0.0)) return 0.0;
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 52; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (w.segment_free(o, o + (end - o) * mid, 0.0)) lo = mid; else hi = mid;
  }
  return hi * range;
}

// True when moving the ray's origin by 1e-6 m along some axis changes whether the reference
// segment test finds an obstruction: the ray is within 1e-6 of a tangency.
bool near_tangency(const World& w, const Vec3& o, const Vec3& dir, double range) {
  const Vec3 step = dir * (range / dir.norm());
  const bool blocked = !w.segment_free(o, o + step, 0.0);
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      Vec3 p = o;
      p[axis] += sign * 1e-6;
      if (!w.segment_free(p, p + step, 0.0) != blocked) return true;
    }
  }
  return false;
}

WorldBounds wide_bounds() { return WorldBounds{{{-500, -500}, {500, 500}}, -100.0, 500.0}; }

World one_box(double base_alt_m, double top_alt_m, Terrain terrain = Terrain::flat()) {
  std::vector<Building> b{{make_rectangle({0, 0}, {20, 20}), base_alt_m, top_alt_m, "box"}};
  return World(wide_bounds(), std::move(terrain), std::move(b));
}

// L-shaped footprint: the square 40 x 40 without its north-east quarter (the notch is
// north 20..40, east 20..40).
World l_shape() {
  Polygon2 l{{{0, 0}, {40, 0}, {40, 20}, {20, 20}, {20, 40}, {0, 40}}};
  std::vector<Building> b{{l, 0.0, 50.0, "L"}};
  return World(wide_bounds(), Terrain::flat(-50.0), std::move(b));
}

// 2 x 2 posts: row 0 (north 10): 0, 10; row 1 (north 0): 20, 40; east 0 and 10.
Terrain small_grid() {
  HeightGrid g;
  g.north_of_row0_m = 10.0;
  g.east_of_col0_m = 0.0;
  g.spacing_north_m = 10.0;
  g.spacing_east_m = 10.0;
  g.rows = 2;
  g.cols = 2;
  g.heights_m = {0.0, 10.0, 20.0, 40.0};
  return Terrain::from_grid(g);
}

// DEM-like grid over the box: a few smooth hills and small noise, heights about 0..40 m.
HeightGrid dem(Rng& rng, const Box2& box, double spacing_m, double relief_m) {
  HeightGrid g;
  g.north_of_row0_m = box.max.x();
  g.east_of_col0_m = box.min.y();
  g.spacing_north_m = spacing_m;
  g.spacing_east_m = spacing_m * uniform(rng, 0.7, 1.3);
  g.rows = static_cast<std::size_t>(std::ceil((box.max.x() - box.min.x()) / g.spacing_north_m)) + 1;
  g.cols = static_cast<std::size_t>(std::ceil((box.max.y() - box.min.y()) / g.spacing_east_m)) + 1;
  struct Hill { Vec2 centre; double height, radius; };
  std::vector<Hill> hills;
  for (int k = 0; k < 4; ++k) {
    hills.push_back({Vec2(uniform(rng, box.min.x(), box.max.x()), uniform(rng, box.min.y(), box.max.y())),
                     uniform(rng, -0.3, 1.0) * relief_m, uniform(rng, 80.0, 300.0)});
  }
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      const Vec2 p(g.north_of_row0_m - static_cast<double>(r) * g.spacing_north_m,
                   g.east_of_col0_m + static_cast<double>(c) * g.spacing_east_m);
      double h = 0.3 * relief_m + uniform(rng, -1.5, 1.5);
      for (const Hill& hill : hills) h += hill.height * std::exp(-(p - hill.centre).squaredNorm() / (hill.radius * hill.radius));
      g.heights_m.push_back(h);
    }
  }
  return g;
}

// A random city (world::generate_city) on random terrain, its buildings made varied: sunk
// into the ground or floating (so rays meet floors), some footprints cut to an L (non-convex),
// some rotated (walls at any angle).
World random_world(std::uint64_t seed) {
  CityParams p;
  p.seed = seed;
  p.blocks_per_side = 4 + static_cast<int>(seed % 4);
  p.built_fraction = 0.85;
  const World city = generate_city(p);
  Rng rng(seed * 977 + 13);
  const bool flat = seed % 4 == 0;
  const Terrain terrain = flat ? Terrain::flat(uniform(rng, -5.0, 5.0))
                               : Terrain::from_grid(dem(rng, city.bounds().horizontal, uniform(rng, 8.0, 30.0), 40.0));
  std::vector<Building> buildings;
  for (Building b : city.buildings()) {
    const Box2 box = b.footprint.bounds();
    const Vec2 lo = box.min;
    const Vec2 hi = box.max;
    if (uniform01(rng) < 0.35) {
      // Cut the notch out of a random corner: an L.
      const Vec2 cut(uniform(rng, 0.25, 0.75), uniform(rng, 0.25, 0.75));
      const Vec2 m = lo + (hi - lo).cwiseProduct(cut);
      b.footprint = Polygon2{{lo, {hi.x(), lo.y()}, {hi.x(), m.y()}, m, {m.x(), hi.y()}, {lo.x(), hi.y()}}};
      if (uniform01(rng) < 0.5) {
        for (Vec2& v : b.footprint.vertices) v.y() = lo.y() + hi.y() - v.y();  // mirrored
      }
    }
    if (uniform01(rng) < 0.4) {
      const Vec2 centre = 0.5 * (lo + hi);
      const double a = uniform(rng, -mavoid::geometry::kPi, mavoid::geometry::kPi);
      const Eigen::Rotation2Dd rot(a);
      for (Vec2& v : b.footprint.vertices) v = centre + rot * (v - centre);
    }
    const double height = b.top_alt_m - b.base_alt_m;
    const double ground = terrain.min_height_in(b.footprint.bounds());
    b.base_alt_m = ground - 2.0;
    if (uniform01(rng) < 0.2) b.base_alt_m = ground + uniform(rng, 5.0, 30.0);
    b.top_alt_m = b.base_alt_m + height;
    buildings.push_back(std::move(b));
  }
  return World(city.bounds(), terrain, std::move(buildings));
}

Vec3 random_unit(Rng& rng) {
  while (true) {
    const Vec3 v(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    if (v.squaredNorm() > 1e-6 && v.squaredNorm() <= 1.0) return v.normalized();
  }
}

}  // namespace

TEST(Raycast, StraightAtBoxWallIsExact) {
  const World w = one_box(0.0, 50.0);
  EXPECT_EQ(w.raycast(ned_from(-100, 10, 30), Vec3(1, 0, 0), kRange), 100.0);
  // Not unit length: the answer is still metres.
  EXPECT_EQ(w.raycast(ned_from(-100, 10, 30), Vec3(2.5, 0, 0), kRange), 100.0);
  const auto oblique = w.raycast(ned_from(-100, 10, 30), Vec3(1, 0.05, 0), kRange);
  ASSERT_TRUE(oblique.has_value());
  EXPECT_NEAR(*oblique, 100.0 * std::sqrt(1.0 + 0.05 * 0.05), 1e-12);
  // Beyond the range: nothing.
  EXPECT_FALSE(w.raycast(ned_from(-100, 10, 30), Vec3(1, 0, 0), 99.9).has_value());
  EXPECT_EQ(w.raycast(ned_from(-100, 10, 30), Vec3(1, 0, 0), 100.0), 100.0);
  // The east wall from the far side.
  EXPECT_NEAR(w.raycast(ned_from(10, 300, 30), Vec3(0, -1, 0), kRange).value_or(-1), 280.0, 1e-12);
}

TEST(Raycast, OverTheRoofMissesAndDownOntoItHits) {
  const World w = one_box(0.0, 50.0);
  EXPECT_FALSE(w.raycast(ned_from(-100, 10, 60), Vec3(1, 0, 0), kRange).has_value());
  EXPECT_FALSE(w.raycast(ned_from(-100, 10, 50.001), Vec3(1, 0, 0), kRange).has_value());
  // Level with the roof: the prism is closed, so skimming the roof touches it at the wall.
  EXPECT_EQ(w.raycast(ned_from(-100, 10, 50), Vec3(1, 0, 0), kRange), 100.0);
  // Straight down onto the roof.
  EXPECT_EQ(w.raycast(ned_from(10, 10, 100), Vec3(0, 0, 1), kRange), 50.0);
  // Diving at 45 deg: through the roof plane inside the footprint...
  const auto roof = w.raycast(ned_from(-40, 10, 100), Vec3(1, 0, 1), kRange);
  ASSERT_TRUE(roof.has_value());
  EXPECT_NEAR(*roof, 50.0 * std::sqrt(2.0), 1e-12);
  // ... or through the roof plane short of it, then into the wall 10 m below the roof.
  const auto wall = w.raycast(ned_from(-60, 10, 100), Vec3(1, 0, 1), kRange);
  ASSERT_TRUE(wall.has_value());
  EXPECT_NEAR(*wall, 60.0 * std::sqrt(2.0), 1e-12);
  // Climbing over it: clear of the roof edge by 0.5 m.
  EXPECT_FALSE(w.raycast(ned_from(-60, 10, 40.5), Vec3(6, 0, -1), 300.0).has_value());
}

TEST(Raycast, FloorOfAFloatingPrismAndGroundBelowIt) {
  const World w = one_box(40.0, 60.0);
  EXPECT_EQ(w.raycast(ned_from(10, 10, 10), Vec3(0, 0, -1), kRange), 30.0);  // up into the floor
  EXPECT_EQ(w.raycast(ned_from(10, 10, 10), Vec3(0, 0, 1), kRange), 10.0);   // down onto the ground
  const auto under = w.raycast(ned_from(-100, 10, 30), Vec3(1, 0, 0), kRange);  // passes under it
  EXPECT_FALSE(under.has_value());
}

TEST(Raycast, FromInsideOrOnTheSurfaceIsZero) {
  const World w = one_box(0.0, 50.0);
  for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(-0.3, 0.7, 0.2)}) {
    EXPECT_EQ(w.raycast(ned_from(10, 10, 30), dir, kRange), 0.0);
    EXPECT_EQ(w.raycast(ned_from(0, 10, 30), dir, kRange), 0.0);   // on a wall
    EXPECT_EQ(w.raycast(ned_from(10, 10, 50), dir, kRange), 0.0);  // on the roof
  }
  EXPECT_EQ(w.raycast(ned_from(300, 300, -1), Vec3(0, 0, -1), kRange), 0.0);  // under the ground
}

TEST(Raycast, GrazingAlongAWall) {
  const World w = one_box(0.0, 50.0);
  // Along the plane of the west wall (east = 0): touches it at its corner.
  EXPECT_EQ(w.raycast(ned_from(-100, 0, 30), Vec3(1, 0, 0), kRange), 100.0);
  EXPECT_EQ(w.raycast(ned_from(-100, 20, 30), Vec3(1, 0, 0), kRange), 100.0);
  // Starting on the wall plane past the building, pointing away: nothing.
  EXPECT_FALSE(w.raycast(ned_from(21, 0, 30), Vec3(1, 0, 0), kRange).has_value());
  // A millimetre outside the wall plane: a miss.
  EXPECT_FALSE(w.raycast(ned_from(-100, -0.001, 30), Vec3(1, 0, 0), kRange).has_value());
  // Through the corner only (diagonal touching at (0, 0)).
  const auto corner = w.raycast(ned_from(-10, 10, 30), Vec3(1, -1, 0), kRange);
  ASSERT_TRUE(corner.has_value());
  EXPECT_NEAR(*corner, 10.0 * std::sqrt(2.0), 1e-12);
}

TEST(Raycast, VerticalRaysOntoFlatGround) {
  const World w(wide_bounds(), Terrain::flat(7.0), {});
  EXPECT_EQ(w.raycast(ned_from(3, 4, 100), Vec3(0, 0, 1), kRange), 93.0);
  EXPECT_EQ(w.raycast(ned_from(3, 4, 100), Vec3(0, 0, 5), kRange), 93.0);
  EXPECT_FALSE(w.raycast(ned_from(3, 4, 100), Vec3(0, 0, 1), 92.0).has_value());
  EXPECT_FALSE(w.raycast(ned_from(3, 4, 100), Vec3(0, 0, -1), kRange).has_value());
  // Nearly vertical.
  const auto tilted = w.raycast(ned_from(3, 4, 100), Vec3(1e-13, -1e-13, 1), kRange);
  ASSERT_TRUE(tilted.has_value());
  EXPECT_NEAR(*tilted, 93.0, 1e-9);
  // Level with the ground: on the surface counts as clear, as in segment_obstruction.
  EXPECT_FALSE(w.raycast(ned_from(3, 4, 7), Vec3(1, 0, 0), kRange).has_value());
  EXPECT_EQ(w.raycast(ned_from(3, 4, 7), Vec3(1, 0, 1), kRange), 0.0);
  // 30 deg down from 50 m above the ground: 100 m along the ray.
  const auto slant = w.raycast(ned_from(0, 0, 57), Vec3(std::cos(0.5236), 0, std::sin(0.5236)), kRange);
  ASSERT_TRUE(slant.has_value());
  EXPECT_NEAR(*slant, 50.0 / std::sin(0.5236), 1e-9);
  EXPECT_FALSE(w.raycast(ned_from(3, 4, 100), Vec3(0, 0, 1), 0.0).has_value());
  EXPECT_FALSE(w.raycast(ned_from(3, 4, 100), Vec3(0, 0, 0), kRange).has_value());
}

TEST(Raycast, VerticalRaysOntoAGrid) {
  const Terrain t = small_grid();
  const World w(wide_bounds(), t, {});
  // Inside the cell: bilinear height 17.5 at its centre.
  EXPECT_NEAR(*w.raycast(ned_from(5, 5, 100), Vec3(0, 0, 1), kRange), 82.5, 1e-12);
  EXPECT_NEAR(*t.raycast(ned_from(5, 5, 100), Vec3(0, 0, 1), kRange), 82.5, 1e-12);
  // At the posts.
  EXPECT_NEAR(*w.raycast(ned_from(0, 10, 100), Vec3(0, 0, 1), kRange), 60.0, 1e-12);
  EXPECT_NEAR(*w.raycast(ned_from(10, 0, 100), Vec3(0, 0, 1), kRange), 100.0, 1e-12);
  // Outside the grid the surface is clamped to the nearest edge, as height_at has it.
  for (const Vec2& p : {Vec2(50, 5), Vec2(-30, 5), Vec2(5, 80), Vec2(-40, -40), Vec2(200, 200)}) {
    const auto hit = w.raycast(ned_from(p.x(), p.y(), 100), Vec3(0, 0, 1), kRange);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(*hit, 100.0 - t.height_at(p), 1e-12) << p.transpose();
  }
  // Nearly vertical.
  EXPECT_NEAR(*w.raycast(ned_from(5, 5, 100), Vec3(1e-12, 1e-12, 1), kRange), 82.5, 1e-9);
}

TEST(Raycast, SlantRaysOntoAGridLandOnTheSurface) {
  const Terrain t = small_grid();
  Rng rng(11);
  int hits = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 o = ned_from(uniform(rng, -30, 40), uniform(rng, -30, 40), uniform(rng, 0, 60));
    const Vec3 d(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, 0.3, 1));
    const auto hit = t.raycast(o, d, kRange);
    if (mavoid::geometry::altitude_of(o) < t.height_at(mavoid::geometry::horizontal(o))) {
      EXPECT_EQ(hit, 0.0);
      continue;
    }
    ASSERT_TRUE(hit.has_value());  // every downward ray meets the clamped surface in range
    ++hits;
    const Vec3 p = o + *hit * d.normalized();
    EXPECT_NEAR(mavoid::geometry::altitude_of(p), t.height_at(mavoid::geometry::horizontal(p)), 1e-9);
    EXPECT_TRUE(t.segment_clear(o, o + (*hit - 1e-7) * d.normalized(), 0.0));
  }
  EXPECT_GT(hits, 200);
}

TEST(Raycast, LShapedFootprintNotch) {
  const World w = l_shape();
  // Into the notch at north 30 from the east: no wall until the inner one at east 20.
  EXPECT_EQ(w.raycast(ned_from(30, 60, 10), Vec3(0, -1, 0), kRange), 40.0);
  // Through the notch along north + east = 70: inside the bounding box but never the L.
  EXPECT_FALSE(w.raycast(ned_from(70, 0, 10), Vec3(-1, 1, 0), kRange).has_value());
  // Along north + east = 60: touches the L at its vertex (40, 20), 30 sqrt 2 from the start.
  const auto vertex = w.raycast(ned_from(70, -10, 10), Vec3(-1, 1, 0), kRange);
  ASSERT_TRUE(vertex.has_value());
  EXPECT_NEAR(*vertex, 30.0 * std::sqrt(2.0), 1e-12);
  // Down into the notch: through it to the ground (at -50); beside it, onto the roof.
  EXPECT_EQ(w.raycast(ned_from(30, 30, 100), Vec3(0, 0, 1), kRange), 150.0);
  EXPECT_EQ(w.raycast(ned_from(10, 30, 100), Vec3(0, 0, 1), kRange), 50.0);
  // Diving into the notch towards the reflex corner's inner walls.
  const auto inner = w.raycast(ned_from(60, 30, 60), Vec3(-1, 0, 1), kRange);  // reaches roof level at north 50
  ASSERT_TRUE(inner.has_value());
  EXPECT_NEAR(*inner, 40.0 * std::sqrt(2.0), 1e-12);  // the wall at north 20, 20 m up
}

// A ray through a corner of the building index's cells steps diagonally past two of the four
// cells there; a building touching the ray only at that corner sits in one of them. (With
// these footprints the index cells are 10 m squares from (0, 0): the cell size is the mean
// footprint extent. The answer holds whatever the index does.)
TEST(Raycast, ThroughAnIndexCellCorner) {
  std::vector<Building> b{{make_rectangle({0, 0}, {12, 12}), 0.0, 50.0, "a"},
                          {make_rectangle({10, 20}, {18, 28}), 0.0, 50.0, "c"}};
  const World w(wide_bounds(), Terrain::flat(-10.0), std::move(b));
  const auto hit = w.raycast(ned_from(15, 15, 20), Vec3(-1, 1, 0), kRange);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 5.0 * std::sqrt(2.0), 1e-12);
  const auto back = w.raycast(ned_from(5, 25, 20), Vec3(1, -1, 0), kRange);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(*back, 5.0 * std::sqrt(2.0), 1e-12);
}

TEST(Raycast, EmptyAndDefaultWorlds) {
  EXPECT_EQ(World().raycast(ned_from(0, 0, 10), Vec3(0, 0, 1), kRange), 10.0);
  EXPECT_FALSE(World().raycast(ned_from(0, 0, 10), Vec3(1, 0, 0), kRange).has_value());
  EXPECT_FALSE(one_box(0, 50).raycast(ned_from(0, 0, 10), Vec3(NAN, 0, 0), kRange).has_value());
}

// Property: over random cities on random terrain, the analytic ray cast agrees with the
// bisection reference: distances within 1e-6 m where both hit, the same hit or miss except
// within 1e-6 of a tangency.
TEST(Raycast, AgreesWithBisectionOnRandomCities) {
  int building_hits = 0;
  int terrain_hits = 0;
  int misses = 0;
  int tangencies = 0;
  int rays = 0;
  for (std::uint64_t seed = 1; seed <= 80; ++seed) {
    const World w = random_world(seed);
    const Box2 area = w.bounds().horizontal.inflated(60.0);
    double top = 0.0;
    for (const Building& b : w.buildings()) top = std::max(top, b.top_alt_m);
    Rng rng(seed * 31 + 7);
    for (int k = 0; k < 160; ++k, ++rays) {
      const Vec2 ne(uniform(rng, area.min.x(), area.max.x()), uniform(rng, area.min.y(), area.max.y()));
      const double ground = w.terrain().height_at(ne);
      Vec3 o = ned_from(ne.x(), ne.y(), uniform(rng, ground + 0.5, top + 40.0));
      Vec3 d;
      switch (k % 8) {
        case 0: case 1: case 2: d = random_unit(rng); break;
        case 3: {  // at a point inside a random building
          const Building& b = w.buildings()[static_cast<std::size_t>(uniform(rng, 0, 0.999) * static_cast<double>(w.buildings().size()))];
          const Vec2 c = b.footprint.centroid();
          const Vec3 target = ned_from(c.x(), c.y(), uniform(rng, b.base_alt_m, b.top_alt_m));
          if ((target - o).norm() < 1e-3) o.z() -= 1.0;
          d = (target - o).normalized();
          break;
        }
        case 4: d = Vec3(0, 0, uniform01(rng) < 0.7 ? 1.0 : -1.0); break;  // vertical
        case 5: d = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), 0.0); break;  // level
        case 6: d = Vec3(uniform(rng, -1, 1) * 1e-9, uniform(rng, -1, 1) * 1e-9, 1.0); break;  // nearly vertical
        default: {  // shallow dive onto the terrain
          const double h = uniform(rng, -mavoid::geometry::kPi, mavoid::geometry::kPi);
          d = Vec3(std::cos(h), std::sin(h), uniform(rng, 0.02, 0.3));
          break;
        }
      }
      const auto got = w.raycast(o, d, kRange);
      const auto want = bisection_raycast(w, o, d, kRange);
      if (got.has_value() != want.has_value()) {
        const bool tangent = near_tangency(w, o, d, kRange);
        EXPECT_TRUE(tangent) << "seed " << seed << " ray " << k << " got " << got.value_or(-1) << " want "
                             << want.value_or(-1);
        tangencies += tangent;
        continue;
      }
      if (!got) {
        ++misses;
        continue;
      }
      EXPECT_NEAR(*got, *want, 1e-6) << "seed " << seed << " ray " << k;
      EXPECT_LE(*got, kRange);
      const Vec3 p = o + *got * d.normalized();
      const double surface = w.terrain().height_at(mavoid::geometry::horizontal(p));
      if (std::abs(mavoid::geometry::altitude_of(p) - surface) < 1e-6) ++terrain_hits; else ++building_hits;
    }
  }
  // The mix exercised all three outcomes, and tangencies stayed rare.
  EXPECT_GT(building_hits, rays / 5);
  EXPECT_GT(terrain_hits, rays / 5);
  EXPECT_GT(misses, rays / 20);
  EXPECT_LE(tangencies, rays / 200);
  std::printf("rays %d: building %d, terrain %d, miss %d, tangent %d\n", rays, building_hits, terrain_hits, misses,
              tangencies);
}

// The terrain query alone over rough random grids (posts 0..100 m apart at random), rays
// leaving the grid included, against bisection on Terrain::segment_clear.
TEST(Raycast, TerrainAgreesWithBisectionOnRoughGrids) {
  int hits = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(seed);
    HeightGrid g;
    g.north_of_row0_m = uniform(rng, 0, 300);
    g.east_of_col0_m = uniform(rng, -300, 0);
    g.spacing_north_m = uniform(rng, 3, 30);
    g.spacing_east_m = uniform(rng, 3, 30);
    g.rows = 2 + static_cast<std::size_t>(uniform(rng, 0, 30));
    g.cols = 2 + static_cast<std::size_t>(uniform(rng, 0, 30));
    for (std::size_t i = 0; i < g.rows * g.cols; ++i) g.heights_m.push_back(uniform(rng, 0, 100));
    const Terrain t = Terrain::from_grid(g);
    const Box2 ext = t.extent().inflated(100.0);
    for (int k = 0; k < 150; ++k) {
      const Vec3 o = ned_from(uniform(rng, ext.min.x(), ext.max.x()), uniform(rng, ext.min.y(), ext.max.y()),
                              uniform(rng, -5.0, 130.0));
      const Vec3 d = k % 5 == 0 ? Vec3(0, 0, 1) : random_unit(rng);
      const auto got = t.raycast(o, d, kRange);
      const Vec3 end = o + kRange * d;
      std::optional<double> want;
      if (!t.segment_clear(o, end, 0.0)) {
        double lo = 0.0;
        double hi = 1.0;
        if (t.segment_clear(o, o, 0.0)) {
          for (int i = 0; i < 52; ++i) {
            const double mid = 0.5 * (lo + hi);
            if (t.segment_clear(o, o + (end - o) * mid, 0.0)) lo = mid; else hi = mid;
          }
        } else {
          hi = 0.0;
        }
        want = hi * kRange;
      }
      ASSERT_EQ(got.has_value(), want.has_value()) << "seed " << seed << " ray " << k;
      if (got) {
        ++hits;
        EXPECT_NEAR(*got, *want, 1e-6) << "seed " << seed << " ray " << k;
      }
    }
  }
  EXPECT_GT(hits, 300);
}
