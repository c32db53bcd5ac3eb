// Terrain kept in a raster's own grid and placed in the local frame by a lattice (GridPlacement):
// every exact query against dense sampling of height_at, the placed surface against the
// axis-aligned one when the map is affine, and the planner's upper-bound grid against the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "mavoid/world/terrain.hpp"

using namespace mavoid::world;
using mavoid::geometry::Box2;
using mavoid::geometry::Vec2;
using mavoid::geometry::Vec3;

namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

using LocalToGrid = std::function<GridCoord(const Vec2&)>;

// A lattice over `box` with nodes from the exact map.
GridPlacement lattice_of(const LocalToGrid& map, const Box2& box, double step_m, const Box2& extent) {
  GridPlacement p;
  p.south_m = box.min.x();
  p.west_m = box.min.y();
  p.step_m = step_m;
  p.rows = static_cast<std::size_t>(std::ceil((box.max.x() - box.min.x()) / step_m)) + 1;
  p.cols = static_cast<std::size_t>(std::ceil((box.max.y() - box.min.y()) / step_m)) + 1;
  for (std::size_t r = 0; r < p.rows; ++r)
    for (std::size_t c = 0; c < p.cols; ++c)
      p.nodes.push_back(map(Vec2(p.south_m + static_cast<double>(r) * step_m, p.west_m + static_cast<double>(c) * step_m)));
  p.extent = extent;
  return p;
}

HeightGrid random_posts(std::mt19937_64& rng, std::size_t rows, std::size_t cols, double spacing_m) {
  HeightGrid g;
  g.rows = rows;
  g.cols = cols;
  g.spacing_north_m = g.spacing_east_m = spacing_m;
  for (std::size_t i = 0; i < rows * cols; ++i) g.heights_m.push_back(uniform(rng, 0.0, 100.0));
  return g;
}

// Bilinear value of the posts at grid coordinates (clamped), written out independently.
double bilinear(const HeightGrid& g, GridCoord c) {
  c.u = std::clamp(c.u, 0.0, static_cast<double>(g.cols - 1));
  c.v = std::clamp(c.v, 0.0, static_cast<double>(g.rows - 1));
  const std::size_t c0 = std::min(static_cast<std::size_t>(c.u), g.cols - 2);
  const std::size_t r0 = std::min(static_cast<std::size_t>(c.v), g.rows - 2);
  const double fu = c.u - static_cast<double>(c0), fv = c.v - static_cast<double>(r0);
  return (1 - fu) * (1 - fv) * g.at(r0, c0) + fu * (1 - fv) * g.at(r0, c0 + 1) + (1 - fu) * fv * g.at(r0 + 1, c0) +
         fu * fv * g.at(r0 + 1, c0 + 1);
}

// A curved, rotated map like a raster in a CRS whose grid turns and stretches across the area
// (exaggerated, so that a lattice that treated it as affine would be far off).
struct CurvedMap {
  double spacing_m, theta0, kappa, stretch;
  GridCoord operator()(const Vec2& ne) const {
    const double theta = theta0 + kappa * ne.y();
    const double x = ne.y() * std::cos(theta) + ne.x() * std::sin(theta);
    const double y = -ne.y() * std::sin(theta) + ne.x() * std::cos(theta);
    return {(x * (1.0 + stretch * ne.x())) / spacing_m + 2.0, (-y) / spacing_m + 30.0};
  }
};

}  // namespace

TEST(GridPlacement, AnAffineLatticeIsTheAxisAlignedGrid) {
  std::mt19937_64 rng(7);
  HeightGrid g = random_posts(rng, 14, 11, 10.0);
  g.north_of_row0_m = 130.0;
  g.east_of_col0_m = -20.0;
  const Terrain axis = Terrain::from_grid(g);
  const LocalToGrid map = [&](const Vec2& ne) {
    return GridCoord{(ne.y() - g.east_of_col0_m) / g.spacing_east_m, (g.north_of_row0_m - ne.x()) / g.spacing_north_m};
  };
  const Box2 lattice_box{Vec2(-30.0, -60.0), Vec2(170.0, 120.0)};
  const Terrain placed = Terrain::from_raster(g, lattice_of(map, lattice_box, 35.0, axis.extent()));
  for (int k = 0; k < 300; ++k) {
    const Vec2 p(uniform(rng, -50, 190), uniform(rng, -80, 140));
    EXPECT_NEAR(placed.height_at(p), axis.height_at(p), 1e-9);
    const Vec3 a(uniform(rng, -50, 190), uniform(rng, -80, 140), -uniform(rng, 0, 120));
    const Vec3 b(uniform(rng, -50, 190), uniform(rng, -80, 140), -uniform(rng, 0, 120));
    EXPECT_EQ(placed.segment_clear(a, b, 1.0), axis.segment_clear(a, b, 1.0)) << k;
    const auto [lo_p, hi_p] = placed.height_range_along(mavoid::geometry::horizontal(a), mavoid::geometry::horizontal(b));
    const auto [lo_a, hi_a] = axis.height_range_along(mavoid::geometry::horizontal(a), mavoid::geometry::horizontal(b));
    EXPECT_NEAR(lo_p, lo_a, 1e-9);
    EXPECT_NEAR(hi_p, hi_a, 1e-9);
    EXPECT_NEAR(placed.max_grade_along(mavoid::geometry::horizontal(a), mavoid::geometry::horizontal(b)),
                axis.max_grade_along(mavoid::geometry::horizontal(a), mavoid::geometry::horizontal(b)), 1e-7);
    const auto hit_p = placed.raycast(a, b - a, 400.0);
    const auto hit_a = axis.raycast(a, b - a, 400.0);
    ASSERT_EQ(hit_p.has_value(), hit_a.has_value()) << k;
    if (hit_p) {
      EXPECT_NEAR(*hit_p, *hit_a, 1e-6);
    }
  }
  const Box2 box{Vec2(20.0, 5.0), Vec2(61.0, 47.0)};
  EXPECT_DOUBLE_EQ(placed.max_height_in(box), axis.max_height_in(box));
  EXPECT_DOUBLE_EQ(placed.min_height_in(box), axis.min_height_in(box));
  EXPECT_EQ(placed.extent().min, axis.extent().min);
}

// Property over many seeds, a curved map: at the lattice's nodes the surface is the raster's own
// bilinear value; between them every exact query agrees with dense sampling of height_at.
TEST(GridPlacement, CurvedPlacementQueriesAgreeWithSamplingOverManySeeds) {
  int blocked = 0, hits = 0;
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    std::mt19937_64 rng(seed);
    const CurvedMap map{10.0, uniform(rng, -0.3, 0.3), uniform(rng, -1e-3, 1e-3), uniform(rng, -5e-4, 5e-4)};
    const HeightGrid g = random_posts(rng, 40, 40, 10.0);
    const Box2 region{Vec2(-150.0, 0.0), Vec2(150.0, 300.0)};
    const Terrain t = Terrain::from_raster(g, lattice_of(map, region.inflated(50.0), uniform(rng, 20.0, 80.0),
                                                         Box2{Vec2(-100.0, 50.0), Vec2(100.0, 250.0)}));
    const GridPlacement& p = *t.placement();
    for (std::size_t r = 0; r < p.rows; ++r) {
      for (std::size_t c = 0; c < p.cols; ++c) {
        const Vec2 at(p.south_m + static_cast<double>(r) * p.step_m, p.west_m + static_cast<double>(c) * p.step_m);
        ASSERT_NEAR(t.height_at(at), bilinear(g, p.node(r, c)), 1e-9);
      }
    }
    for (int k = 0; k < 40; ++k) {
      const Vec3 a(uniform(rng, -150, 150), uniform(rng, 0, 300), -uniform(rng, 0, 110));
      const Vec3 b(uniform(rng, -150, 150), uniform(rng, 0, 300), -uniform(rng, 0, 110));
      double min_gap = 1e9, lo = 1e9, hi = -1e9;
      for (int i = 0; i <= 6000; ++i) {
        const Vec3 q = a + (b - a) * (i / 6000.0);
        const double h = t.height_at(mavoid::geometry::horizontal(q));
        min_gap = std::min(min_gap, -q.z() - h);
        lo = std::min(lo, h);
        hi = std::max(hi, h);
      }
      const bool clear = t.segment_clear(a, b, 0.0);
      if (min_gap < -1e-6) {
        EXPECT_FALSE(clear) << "seed " << seed << " k " << k << " gap " << min_gap;
      }
      if (min_gap > 0.05) {
        EXPECT_TRUE(clear) << "seed " << seed << " k " << k << " gap " << min_gap;
      }
      blocked += clear ? 0 : 1;
      const auto [rlo, rhi] = t.height_range_along(mavoid::geometry::horizontal(a), mavoid::geometry::horizontal(b));
      EXPECT_LE(rlo, lo + 1e-9);
      EXPECT_GE(rhi, hi - 1e-9);
      EXPECT_GT(rlo, lo - 0.5);
      EXPECT_LT(rhi, hi + 0.5);
      // The ray's first contact: where sampling first finds the ray below the surface.
      const auto hit = t.raycast(a, b - a, (b - a).norm());
      if (hit) {
        ++hits;
        const Vec3 dir = (b - a).normalized();
        const Vec3 at = a + dir * *hit;
        if (*hit > 0.0) {
          EXPECT_NEAR(-at.z(), t.height_at(mavoid::geometry::horizontal(at)), 1e-6) << "seed " << seed << " k " << k;
        } else {
          EXPECT_LE(-at.z(), t.height_at(mavoid::geometry::horizontal(at)));  // began below the surface
        }
        EXPECT_TRUE(t.segment_clear(a, a + dir * std::max(0.0, *hit - 1e-6), 0.0) || *hit < 1e-6);
      } else {
        EXPECT_GT(min_gap, -1e-6) << "seed " << seed << " k " << k;
      }
      // Boxes: the exact bounds hold every sampled height in the box.
      Box2 box;
      box.extend(mavoid::geometry::horizontal(a));
      box.extend(mavoid::geometry::horizontal(a) + Vec2(uniform(rng, 1, 60), uniform(rng, 1, 60)));
      const double top = t.max_height_in(box), bottom = t.min_height_in(box);
      for (int i = 0; i <= 30; ++i)
        for (int j = 0; j <= 30; ++j) {
          const Vec2 q(box.min.x() + (box.max.x() - box.min.x()) * i / 30.0, box.min.y() + (box.max.y() - box.min.y()) * j / 30.0);
          const double h = t.height_at(q);
          ASSERT_LE(h, top + 1e-9);
          ASSERT_GE(h, bottom - 1e-9);
        }
    }
  }
  EXPECT_GT(blocked, 200);
  EXPECT_GT(hits, 200);
}

// The planner's grid bounds the truth from above everywhere in the extent, and costs only
// what the coarser posts must: at a spacing equal to the raster's it stays close.
TEST(GridPlacement, UpperBoundGridIsNeverBelowTheTerrain) {
  for (std::uint64_t seed = 1; seed <= 15; ++seed) {
    std::mt19937_64 rng(seed);
    const CurvedMap map{10.0, uniform(rng, -0.3, 0.3), uniform(rng, -1e-3, 1e-3), uniform(rng, -5e-4, 5e-4)};
    const HeightGrid g = random_posts(rng, 40, 40, 10.0);
    const Box2 region{Vec2(-150.0, 0.0), Vec2(150.0, 300.0)};
    const Terrain t = Terrain::from_raster(g, lattice_of(map, region, 50.0, Box2{Vec2(-100.0, 50.0), Vec2(100.0, 250.0)}));
    const double spacing = uniform(rng, 7.0, 60.0);
    const Terrain bound = Terrain::from_grid(upper_bound_grid(t, spacing, 1e6));
    EXPECT_LE(bound.extent().min.x(), t.extent().min.x() + 1e-9);
    EXPECT_GE(bound.extent().max.y(), t.extent().max.y() - 1e-9);
    for (int k = 0; k < 20000; ++k) {
      const Vec2 q(uniform(rng, -100, 100), uniform(rng, 50, 250));
      ASSERT_GE(bound.height_at(q), t.height_at(q) - 1e-9) << "seed " << seed << " spacing " << spacing;
    }
  }
  // Flat-topped: an upper bound of a constant surface is that constant.
  HeightGrid flat;
  flat.rows = flat.cols = 5;
  flat.spacing_north_m = flat.spacing_east_m = 10.0;
  flat.north_of_row0_m = 40.0;
  flat.heights_m.assign(25, 12.5);
  const HeightGrid b = upper_bound_grid(Terrain::from_grid(flat), 15.0, 1e6);
  for (double h : b.heights_m) EXPECT_DOUBLE_EQ(h, 12.5);
  EXPECT_THROW(upper_bound_grid(Terrain::from_grid(flat), 1e-3, 1e6), std::invalid_argument);
}

TEST(GridPlacement, RejectsBadPlacements) {
  GridPlacement p;
  EXPECT_NE(validate(p).find("2 x 2"), std::string::npos);
  p.rows = p.cols = 2;
  p.nodes = {{0, 0}, {1, 0}, {0, 1}, {1, std::nan("")}};
  p.extent = Box2{Vec2(0, 0), Vec2(1, 1)};
  EXPECT_NE(validate(p).find("row 1, col 1"), std::string::npos);
  p.nodes.back().v = 1;
  EXPECT_TRUE(validate(p).empty());
  p.extent = Box2{};
  EXPECT_NE(validate(p).find("extent"), std::string::npos);
}
