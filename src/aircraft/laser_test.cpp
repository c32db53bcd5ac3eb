// The virtual laser ranger: beam geometry in the body and NED frames, range against the world,
// limits, rate, noise and dropouts.
#include <gtest/gtest.h>

#include <cmath>

#include "mavoid/geometry/polygon.hpp"
#include "mavoid/aircraft/laser.hpp"

namespace mavoid::aircraft {
namespace {

using geometry::deg_to_rad;
using geometry::ned_from;

world::World one_box(double south_face_north_m, double height_m) {
  world::Building b;
  b.footprint = geometry::make_rectangle({south_face_north_m, -20}, {south_face_north_m + 40, 20});
  b.top_alt_m = height_m;
  b.id = "box";
  world::WorldBounds bounds;
  bounds.horizontal.extend(Vec2{-1000, -1000});
  bounds.horizontal.extend(Vec2{1000, 1000});
  return world::World(bounds, world::Terrain::flat(), {b});
}

AircraftState level_north_at(double alt_m) {
  AircraftState s;
  s.position_ned_m = ned_from(0, 0, alt_m);
  return s;
}

LaserParams exact() {
  LaserParams p;
  p.range_sigma_m = 0.0;
  p.dropout_probability = 0.0;
  return p;
}

// The aircraft's aim (geometry::gimbal_angles_to, eqs. 8-10) sends the laser's beam through the
// point aimed at, over random attitudes: the shot's own direction, after the gimbal's limits.
TEST(Laser, GimbalAnglesForAPointSendTheBeamThroughIt) {
  geometry::Rng rng(11);
  for (int i = 0; i < 500; ++i) {
    const double roll = geometry::uniform(rng, -0.8, 0.8), pitch = geometry::uniform(rng, -0.4, 0.4),
                 yaw = geometry::uniform(rng, -geometry::kPi, geometry::kPi);
    const Vec3 from = ned_from(geometry::uniform(rng, -100, 100), geometry::uniform(rng, -100, 100), 60);
    const Vec3 target = ned_from(geometry::uniform(rng, -300, 300), geometry::uniform(rng, -300, 300),
                                 geometry::uniform(rng, 0, 100));
    const GimbalCommand g = geometry::gimbal_angles_to(target, from, roll, pitch, yaw);
    const Vec3 d = geometry::beam_direction_ned(g, roll, pitch, yaw);
    EXPECT_LT((from + (target - from).norm() * d - target).norm(), 1e-6) << i;
  }
}

TEST(Laser, RangesTheWallAheadTheGroundBelowAndNothingBeyondRange) {
  const world::World w = one_box(100, 30);
  LaserRanger laser(exact(), 1);
  LaserShot s = laser.fire(level_north_at(20), {0, 0}, w);
  ASSERT_TRUE(s.hit);
  EXPECT_NEAR(s.range_m, 100.0, 1e-6);
  // Above the roof: level misses; 45 deg down meets the flat ground at 20 sqrt 2.
  s = laser.fire(level_north_at(40), {0, 0}, w);
  EXPECT_FALSE(s.hit);
  s = laser.fire(level_north_at(20), {deg_to_rad(-60), deg_to_rad(-45)}, w);
  ASSERT_TRUE(s.hit);
  EXPECT_NEAR(s.range_m, 20.0 * std::sqrt(2.0), 1e-6);
  // A wall beyond the 400 m limit returns nothing.
  LaserRanger far(exact(), 1);
  EXPECT_FALSE(far.fire(level_north_at(20), {0, 0}, one_box(450, 30)).hit);
}

TEST(Laser, GimbalLimitsAndTheFixedForwardMode) {
  const world::World w = one_box(100, 30);
  LaserRanger laser(exact(), 1);
  const LaserShot wide = laser.fire(level_north_at(20), {deg_to_rad(90), deg_to_rad(-80)}, w);
  EXPECT_NEAR(wide.gimbal.azimuth_rad, deg_to_rad(60), 1e-12);
  EXPECT_NEAR(wide.gimbal.elevation_rad, deg_to_rad(-45), 1e-12);
  LaserParams fixed = exact();
  fixed.fixed_forward = true;
  fixed.rate_hz = 10.0;
  LaserRanger forward(fixed, 1);
  const LaserShot ahead = forward.fire(level_north_at(20), {deg_to_rad(45), deg_to_rad(-30)}, w);
  EXPECT_EQ(ahead.gimbal.azimuth_rad, 0.0);
  EXPECT_EQ(ahead.gimbal.elevation_rad, 0.0);
  EXPECT_NEAR(ahead.range_m, 100.0, 1e-6);
}

TEST(Laser, FiresAtItsRate) {
  const world::World w = one_box(100, 30);
  for (const double rate : {2.0, 3.0, 10.0}) {
    LaserParams p = exact();
    p.rate_hz = rate;
    LaserRanger laser(p, 1);
    int shots = 0;
    for (int i = 0; i < 1000; ++i) {  // 10 s at 100 Hz
      AircraftState s = level_north_at(20);
      s.time_s = 0.01 * i;
      if (laser.due(s.time_s)) {
        laser.fire(s, {}, w);
        ++shots;
      }
    }
    EXPECT_EQ(shots, static_cast<int>(std::round(10.0 * rate))) << rate << " Hz";
  }
}

TEST(Laser, NoiseAndDropoutsHaveTheirStatisticsAndFollowTheSeed) {
  const world::World w = one_box(100, 30);
  LaserParams p;
  p.range_sigma_m = 0.5;
  p.dropout_probability = 0.1;
  LaserRanger laser(p, 42);
  const int n = 20000;
  int dropped = 0;
  double sum = 0, sum_sq = 0;
  int hits = 0;
  for (int i = 0; i < n; ++i) {
    const LaserShot s = laser.fire(level_north_at(20), {}, w);
    EXPECT_NEAR(s.true_range_m, 100.0, 1e-6);
    if (s.dropout) {
      ++dropped;
      EXPECT_FALSE(s.hit);
      continue;
    }
    ASSERT_TRUE(s.hit);
    ++hits;
    sum += s.range_m - 100.0;
    sum_sq += (s.range_m - 100.0) * (s.range_m - 100.0);
  }
  const double mean = sum / hits;
  const double sd = std::sqrt(sum_sq / hits - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_NEAR(sd, 0.5, 0.02);
  // Binomial: 2000 expected, sd 42.
  EXPECT_NEAR(dropped, 2000, 200);
  LaserRanger a(p, 7), b(p, 7), c(p, 8);
  bool differs = false;
  for (int i = 0; i < 50; ++i) {
    const LaserShot sa = a.fire(level_north_at(20), {}, w);
    const LaserShot sb = b.fire(level_north_at(20), {}, w);
    const LaserShot sc = c.fire(level_north_at(20), {}, w);
    ASSERT_EQ(sa.range_m, sb.range_m);
    ASSERT_EQ(sa.dropout, sb.dropout);
    differs = differs || sa.range_m != sc.range_m;
  }
  EXPECT_TRUE(differs);
}

TEST(Laser, ValidationNamesTheField) {
  EXPECT_EQ(validate(LaserParams{}), "");
  LaserParams p;
  p.reach.range_m = -1;
  EXPECT_NE(validate(p).find("laser.range_m"), std::string::npos);
  p = {};
  p.dropout_probability = 1.0;
  EXPECT_NE(validate(p).find("laser.dropout_probability"), std::string::npos);
  p = {};
  p.reach.elevation_max_rad = -0.1;
  EXPECT_NE(validate(p).find("laser.elevation_max_rad"), std::string::npos);
}

}  // namespace
}  // namespace mavoid::aircraft
