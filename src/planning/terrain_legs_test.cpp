#include <gtest/gtest.h>

#include <random>

#include "mavoid/planning/terrain_legs.hpp"

using namespace mavoid;
using geometry::Vec2;
using geometry::Vec3;

namespace {
double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

world::Terrain rough_terrain(std::mt19937_64& rng) {
  world::HeightGrid g;
  g.rows = 30;
  g.cols = 30;
  g.spacing_north_m = uniform(rng, 10.0, 60.0);
  g.spacing_east_m = uniform(rng, 10.0, 60.0);
  g.north_of_row0_m = 30.0 * g.spacing_north_m;
  // Hills with the odd spike between smooth posts.
  for (std::size_t i = 0; i < g.rows * g.cols; ++i)
    g.heights_m.push_back(200.0 + 80.0 * std::sin(0.3 * static_cast<double>(i % g.cols)) * std::cos(0.2 * static_cast<double>(i / g.cols)) +
                          (uniform(rng, 0, 1) < 0.03 ? uniform(rng, 30, 120) : 0.0));
  return world::Terrain::from_grid(g);
}
}  // namespace

// Property over many seeds: every straight leg keeps the clearance over the terrain, checked
// by dense sampling (not by the exact query the densifier uses); the track's own points come
// out in order at the planned height unless lifted; every added point lies on the track.
TEST(TerrainLegs, EveryStraightLegKeepsTheClearanceOverManySeeds) {
  std::size_t added = 0, lifted = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 rng(seed);
    const world::Terrain t = rough_terrain(rng);
    const geometry::Box2 ext = t.extent();
    std::vector<Vec2> track;
    for (int k = 0; k < 6; ++k) track.emplace_back(uniform(rng, ext.min.x(), ext.max.x()), uniform(rng, ext.min.y(), ext.max.y()));
    planning::TerrainLegsParams p;
    p.height_agl_m = uniform(rng, 15.0, 60.0);
    p.min_clearance_m = uniform(rng, 2.0, 0.8 * p.height_agl_m);
    p.min_leg_m = uniform(rng, 5.0, 40.0);
    const planning::TerrainLegsResult r = planning::straight_legs_over_terrain(t, track, p);
    added += r.added;
    lifted += r.lifted;
    ASSERT_EQ(r.waypoints.size(), track.size() + r.added);
    std::size_t next_own = 0, seg = 0;
    for (const Vec3& w : r.waypoints) {
      const Vec2 h = geometry::horizontal(w);
      const double agl = geometry::altitude_of(w) - t.height_at(h);
      EXPECT_GE(agl, p.height_agl_m - 1e-9);
      if (next_own < track.size() && (h - track[next_own]).norm() < 1e-9) {
        seg = next_own;
        ++next_own;
        continue;
      }
      // An added point: on the leg from track[seg] to track[seg + 1].
      ASSERT_LT(seg + 1, track.size());
      const Vec2 a = track[seg], b = track[seg + 1];
      const double cross = (b - a).x() * (h - a).y() - (b - a).y() * (h - a).x();
      EXPECT_NEAR(cross / (b - a).norm(), 0.0, 1e-6);
    }
    EXPECT_EQ(next_own, track.size());
    for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
      const Vec3 a = r.waypoints[i], b = r.waypoints[i + 1];
      const int n = 2000;
      for (int k = 0; k <= n; ++k) {
        const Vec3 q = a + (b - a) * (static_cast<double>(k) / n);
        ASSERT_GE(geometry::altitude_of(q) - t.height_at(geometry::horizontal(q)), p.min_clearance_m - 1e-6)
            << "seed " << seed << " leg " << i;
      }
    }
  }
  EXPECT_GT(added, 100U);  // the hills and spikes needed points...
  EXPECT_GT(lifted, 0U);   // ...and some legs over spikes needed lifting
}

TEST(TerrainLegs, FlatGroundNeedsNoPointsAndAnEmptyTrackGivesNone) {
  const world::Terrain flat = world::Terrain::flat(120.0);
  planning::TerrainLegsParams p;
  const auto r = planning::straight_legs_over_terrain(flat, {Vec2(0, 0), Vec2(1500, 0), Vec2(1500, 1900)}, p);
  ASSERT_EQ(r.waypoints.size(), 3U);
  EXPECT_EQ(r.added, 0U);
  // Long legs are split however flat the ground: 5 km in legs of at most 2 km.
  EXPECT_EQ(planning::straight_legs_over_terrain(flat, {Vec2(0, 0), Vec2(5000, 0)}, p).waypoints.size(), 5U);
  EXPECT_DOUBLE_EQ(geometry::altitude_of(r.waypoints[1]), 170.0);
  EXPECT_TRUE(planning::straight_legs_over_terrain(flat, {}, p).waypoints.empty());
}
