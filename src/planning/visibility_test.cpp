#include <gtest/gtest.h>

#include "mavoid/planning/visibility.hpp"

using namespace mavoid;

TEST(Visibility, StraightLineWhenNothingIsInTheWay) {
  const world::World w(world::WorldBounds{{{-100, -100}, {500, 500}}, 0, 300}, world::Terrain::flat(), {});
  const auto r = planning::shortest_path_at_altitude(w, {0, 0}, {300, 400}, 50, 5);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.length_m, 500.0, 1e-9);
}

TEST(Visibility, GoesRoundATallBoxAndOverALowOne) {
  std::vector<world::Building> b{{geometry::make_rectangle({-20, 100}, {20, 140}), 0, 100, "tall"}};
  const world::World w(world::WorldBounds{{{-200, -10}, {200, 300}}, 0, 300}, world::Terrain::flat(), b);
  const auto r = planning::shortest_path_at_altitude(w, {0, 0}, {0, 240}, 50, 5);
  ASSERT_TRUE(r.found);
  // Round the box: to the mitred corner (25 + eps, 95 - eps) and on, symmetric.
  const double leg = std::hypot(25.005, 95.0);
  EXPECT_NEAR(r.length_m, 2 * leg + 50.0, 0.1);
  const world::World low(world::WorldBounds{{{-200, -10}, {200, 300}}, 0, 300}, world::Terrain::flat(),
                         {{geometry::make_rectangle({-20, 100}, {20, 140}), 0, 30, "low"}});
  EXPECT_NEAR(planning::shortest_path_at_altitude(low, {0, 0}, {0, 240}, 50, 5).length_m, 240.0, 1e-9);
}
