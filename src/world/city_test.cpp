#include <gtest/gtest.h>

#include "mavoid/world/city.hpp"

using namespace mavoid::world;

TEST(City, LayoutPutsIntersectionCentresOnThePitchGrid) {
  CityParams p;  // paper's city: 30 m streets, 50 m buildings, 10 x 10 blocks
  const World w = generate_city(p);
  ASSERT_EQ(w.buildings().size(), 100u);
  const auto box = w.buildings().front().footprint.bounds();
  EXPECT_DOUBLE_EQ(box.min.x(), 15.0);
  EXPECT_DOUBLE_EQ(box.max.x(), 65.0);
  EXPECT_DOUBLE_EQ(w.bounds().horizontal.min.x(), -15.0);
  EXPECT_DOUBLE_EQ(w.bounds().horizontal.max.y(), 815.0);
  // Both corner intersections are free at any altitude.
  EXPECT_FALSE(w.point_obstruction(mavoid::geometry::ned_from(0, 0, 50), 14.9).has_value());
  EXPECT_FALSE(w.point_obstruction(mavoid::geometry::ned_from(800, 800, 50), 14.9).has_value());
  EXPECT_TRUE(validate(w).empty());
}

TEST(City, SameSeedSameCityAndKnownHeights) {
  CityParams p;
  p.seed = 42;
  const World a = generate_city(p);
  const World b = generate_city(p);
  ASSERT_EQ(a.buildings().size(), b.buildings().size());
  for (std::size_t i = 0; i < a.buildings().size(); ++i)
    EXPECT_EQ(a.buildings()[i].top_alt_m, b.buildings()[i].top_alt_m);
  // Fixed values: std::mt19937_64 is fully specified and the transforms are the project's
  // own, so these hold on every conforming platform.
  EXPECT_NEAR(a.buildings()[0].top_alt_m, 60.673437322649967, 1e-9);
  EXPECT_NEAR(a.buildings()[57].top_alt_m, 45.779957103370108, 1e-9);
}

TEST(City, HeightStatisticsFollowTheParameters) {
  CityParams p;
  p.blocks_per_side = 60;
  p.height_sd_m = 10.0;
  const World w = generate_city(p);
  double sum = 0.0;
  double sum2 = 0.0;
  for (const Building& b : w.buildings()) {
    sum += b.top_alt_m;
    sum2 += b.top_alt_m * b.top_alt_m;
  }
  const double n = static_cast<double>(w.buildings().size());
  const double mean = sum / n;
  EXPECT_NEAR(mean, 60.0, 1.0);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 10.0, 0.5);
}

TEST(City, BuiltFractionEmptiesBlocksWithoutChangingOthers) {
  CityParams p;
  p.blocks_per_side = 20;
  p.built_fraction = 0.5;
  const World half = generate_city(p);
  EXPECT_GT(half.buildings().size(), 150u);
  EXPECT_LT(half.buildings().size(), 250u);
  p.built_fraction = 1.0;
  const World full = generate_city(p);
  // Every building of the half city stands in the full one with the same height.
  for (const Building& b : half.buildings()) {
    bool found = false;
    for (const Building& f : full.buildings()) found = found || (f.id == b.id && f.top_alt_m == b.top_alt_m);
    EXPECT_TRUE(found) << b.id;
  }
}

TEST(City, ValidationNamesTheField) {
  CityParams p;
  p.street_width_m = -1;
  EXPECT_NE(validate(p).find("street_width_m"), std::string::npos);
  p = CityParams{};
  p.built_fraction = 1.5;
  EXPECT_NE(validate(p).find("built_fraction"), std::string::npos);
}
