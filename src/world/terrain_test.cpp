#include <gtest/gtest.h>

#include <random>

#include "mavoid/world/terrain.hpp"

using namespace mavoid::world;
using mavoid::geometry::Vec2;
using mavoid::geometry::Vec3;

namespace {
HeightGrid random_grid(std::mt19937_64& rng, std::size_t rows, std::size_t cols) {
  std::uniform_real_distribution<double> h(0.0, 100.0);
  HeightGrid g;
  g.north_of_row0_m = 500.0;
  g.east_of_col0_m = -200.0;
  g.spacing_north_m = 10.0;
  g.spacing_east_m = 15.0;
  g.rows = rows;
  g.cols = cols;
  for (std::size_t i = 0; i < rows * cols; ++i) g.heights_m.push_back(h(rng));
  return g;
}
}  // namespace

TEST(Terrain, BilinearReproducesPostsAndMidpoints) {
  HeightGrid g;
  g.north_of_row0_m = 10.0;
  g.east_of_col0_m = 0.0;
  g.spacing_north_m = 10.0;
  g.spacing_east_m = 10.0;
  g.rows = 2;
  g.cols = 2;
  g.heights_m = {0.0, 10.0, 20.0, 40.0};  // row 0 (north 10): 0, 10; row 1 (north 0): 20, 40
  const Terrain t = Terrain::from_grid(g);
  EXPECT_DOUBLE_EQ(t.height_at({10.0, 0.0}), 0.0);
  EXPECT_DOUBLE_EQ(t.height_at({10.0, 10.0}), 10.0);
  EXPECT_DOUBLE_EQ(t.height_at({0.0, 0.0}), 20.0);
  EXPECT_DOUBLE_EQ(t.height_at({0.0, 10.0}), 40.0);
  EXPECT_DOUBLE_EQ(t.height_at({5.0, 5.0}), 17.5);
  EXPECT_DOUBLE_EQ(t.height_at({100.0, -100.0}), 0.0);  // clamped to the nearest edge
}

TEST(Terrain, RejectsBadGrids) {
  HeightGrid g;
  g.rows = 2;
  g.cols = 2;
  g.heights_m = {0, 1, 2, std::nan("")};
  EXPECT_NE(validate(g).find("row 1, col 1"), std::string::npos);
  EXPECT_THROW(Terrain::from_grid(g), std::invalid_argument);
  g.heights_m = {0, 1, 2};
  EXPECT_FALSE(validate(g).empty());
}

// Property: the exact segment test agrees with dense sampling of the same bilinear surface,
// and it never passes a segment that sampling shows dipping below the surface.
TEST(Terrain, SegmentClearMatchesDenseSamplingOverManySeeds) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 rng(seed);
    const Terrain t = Terrain::from_grid(random_grid(rng, 12, 9));
    std::uniform_real_distribution<double> n(380.0, 520.0);
    std::uniform_real_distribution<double> e(-220.0, -60.0);
    std::uniform_real_distribution<double> alt(20.0, 130.0);
    for (int k = 0; k < 50; ++k) {
      const Vec3 a(n(rng), e(rng), -alt(rng));
      const Vec3 b(n(rng), e(rng), -alt(rng));
      double min_gap = 1e9;
      for (int i = 0; i <= 4000; ++i) {
        const Vec3 p = a + (b - a) * (i / 4000.0);
        min_gap = std::min(min_gap, -p.z() - t.height_at({p.x(), p.y()}));
      }
      const bool clear = t.segment_clear(a, b, 0.0);
      if (min_gap < -1e-6) {
        EXPECT_FALSE(clear) << "seed " << seed << " k " << k << " gap " << min_gap;
      }
      if (min_gap > 0.05) {
        EXPECT_TRUE(clear) << "seed " << seed << " k " << k << " gap " << min_gap;
      }
      const auto [lo, hi] = t.height_range_along({a.x(), a.y()}, {b.x(), b.y()});
      for (int i = 0; i <= 200; ++i) {
        const Vec3 p = a + (b - a) * (i / 200.0);
        const double h = t.height_at({p.x(), p.y()});
        EXPECT_GE(h, lo - 1e-9);
        EXPECT_LE(h, hi + 1e-9);
      }
    }
  }
}

TEST(Terrain, ThinRidgeBetweenSamplesIsCaught) {
  // One post at 100 m in a flat 0 m field: a segment at 60 m over the ridge must fail even
  // though its endpoints lie far from the post.
  HeightGrid g;
  g.north_of_row0_m = 20.0;
  g.east_of_col0_m = 0.0;
  g.spacing_north_m = 10.0;
  g.spacing_east_m = 10.0;
  g.rows = 3;
  g.cols = 3;
  g.heights_m = {0, 0, 0, 0, 100, 0, 0, 0, 0};
  const Terrain t = Terrain::from_grid(g);
  EXPECT_FALSE(t.segment_clear(Vec3(10.0, -500.0, -60.0), Vec3(10.0, 500.0, -60.0), 0.0));
  EXPECT_TRUE(t.segment_clear(Vec3(10.0, -500.0, -101.0), Vec3(10.0, 500.0, -101.0), 0.0));
  EXPECT_FALSE(t.segment_clear(Vec3(10.0, -500.0, -101.0), Vec3(10.0, 500.0, -101.0), 2.0));
  EXPECT_NEAR(t.max_grade_along({10.0, 0.0}, {10.0, 20.0}), 10.0, 1e-9);  // 100 m over 10 m
  EXPECT_DOUBLE_EQ(t.max_height_in(mavoid::geometry::Box2{{5, 5}, {6, 6}}), 100.0);
}
