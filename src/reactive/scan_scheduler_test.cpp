// The scan scheduler of §IV.A as paper-notes §5 reads it.
#include <gtest/gtest.h>

#include <limits>

#include <cmath>

#include "mavoid/reactive/scan_scheduler.hpp"

namespace mavoid::reactive {
namespace {

using geometry::deg_to_rad;
using geometry::ned_from;

AircraftPose level_north() {
  AircraftPose p;
  p.position_ned_m = ned_from(0, 0, 50);
  p.airspeed_mps = 15.0;
  return p;
}

ScanPoint hit_at(double n, double e) {
  ScanPoint p;
  p.position_ned_m = ned_from(n, e, 30);
  p.hit = true;
  return p;
}

TEST(ScanScheduler, WithNothingSeenItSweepsThePredictedTrajectory) {
  ScanScheduler s({}, 1);
  PointMemory memory(64);
  std::vector<double> distances;
  for (int k = 0; k < 12; ++k) {
    const ScanAim aim = s.next(level_north(), memory, 0);
    EXPECT_EQ(aim.purpose, ScanAim::Purpose::kTrajectory);
    EXPECT_NEAR(aim.gimbal.azimuth_rad, 0.0, 1e-9);  // wings level: straight ahead
    EXPECT_NEAR(aim.gimbal.elevation_rad, 0.0, 1e-9);
    distances.push_back(aim.target_ned_m.x());
  }
  // From look_ahead_min_m to the laser's range, then round again.
  EXPECT_NEAR(distances.front(), 60.0, 1e-6);
  EXPECT_NEAR(*std::max_element(distances.begin(), distances.end()), 400.0, 1e-6);
  // Banked right, the predicted points curve to the right (eq. 7).
  AircraftPose banked = level_north();
  banked.roll_rad = deg_to_rad(25);
  ScanScheduler t({}, 1);
  t.next(banked, memory, 0);
  EXPECT_GT(t.next(banked, memory, 0).target_ned_m.y(), 0.0);
}

TEST(ScanScheduler, AlongThePathGivenItLooksWhereThePathGoesNotWhereTheTurnPoints) {
  // A path turning east 100 m ahead: the points given are on it, and the scan aims at each in
  // turn; one beyond the gimbal's 60 deg is skipped; where the path has ended (NaN) it falls
  // back on eq. 7; with follow_path off, eq. 7 only.
  ScanScheduler s({}, 1);
  PointMemory memory(64);
  std::vector<Vec2> path;
  for (int k = 0; k < s.params().look_ahead_steps; ++k) {
    const double d = s.look_ahead_m(k);
    path.push_back(d <= 100.0 ? Vec2(d, 0.0) : Vec2(100.0, d - 100.0));
  }
  path.back() = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_NEAR(s.look_ahead_m(0), 60.0, 1e-9);
  EXPECT_NEAR(s.look_ahead_m(s.params().look_ahead_steps - 1), 400.0, 1e-9);
  const int beyond = s.params().look_ahead_steps - 2;  // (100, 232): 67 deg to the right
  ASSERT_GT(std::atan2(path[beyond].y(), path[beyond].x()), s.params().laser.azimuth_limit_rad);
  for (int k = 0; k < beyond; ++k) {
    const ScanAim aim = s.next(level_north(), memory, 0, path.data());
    EXPECT_EQ(aim.purpose, ScanAim::Purpose::kTrajectory);
    EXPECT_FALSE(aim.clamped) << k;
    EXPECT_NEAR(aim.target_ned_m.x(), path[k].x(), 1e-9) << k;
    EXPECT_NEAR(aim.target_ned_m.y(), path[k].y(), 1e-9) << k;
  }
  const ScanAim last = s.next(level_north(), memory, 0, path.data());
  EXPECT_NEAR(last.target_ned_m.x(), 400.0, 1e-6);  // eq. 7 straight on
  EXPECT_NEAR(last.target_ned_m.y(), 0.0, 1e-6);
  ScanParams printed;
  printed.follow_path = false;
  ScanScheduler t(printed, 1);
  t.next(level_north(), memory, 0, path.data());
  EXPECT_NEAR(t.next(level_north(), memory, 0, path.data()).target_ned_m.y(), 0.0, 1e-9);
  // Past an S-bend every point of the path lies beyond the gimbal: eq. 7, never the stop.
  std::vector<Vec2> bend(s.params().look_ahead_steps, Vec2(-50.0, -200.0));
  ScanScheduler u({}, 1);
  for (int k = 0; k < 2 * u.params().look_ahead_steps; ++k) {
    const ScanAim aim = u.next(level_north(), memory, 0, bend.data());
    EXPECT_FALSE(aim.clamped) << k;
    EXPECT_NEAR(aim.target_ned_m.y(), 0.0, 1e-9) << k;
    // ... sweeping eq. 7's look-ahead distances in turn.
    EXPECT_NEAR(aim.target_ned_m.x(), u.look_ahead_m(k % u.params().look_ahead_steps), 1e-6) << k;
  }
}

TEST(ScanScheduler, AlternatesWithTheDimensionScanOnceSomethingIsSeen) {
  ScanScheduler s({}, 1);
  PointMemory memory(64);
  memory.add(hit_at(150, 0));
  int dimension = 0;
  for (int k = 0; k < 10; ++k) dimension += s.next(level_north(), memory, 0).purpose == ScanAim::Purpose::kDimension;
  EXPECT_EQ(dimension, 5);
}

TEST(ScanScheduler, ScansHalfATriangleWidthBeyondTheOneNeighbourSide) {
  ScanParams params;
  params.triangle_width_m = 35.0;
  ScanScheduler s(params, 1);
  PointMemory memory(64);
  memory.add(hit_at(150, 0));
  memory.add(hit_at(150, 10));  // its neighbour is on the right (east)
  s.next(level_north(), memory, 0);  // the trajectory's turn
  const ScanAim aim = s.next(level_north(), memory, +1);
  ASSERT_EQ(aim.purpose, ScanAim::Purpose::kDimension);
  // The nearest of the two is either; both have one neighbour; the scan goes to the other side.
  const double e = aim.target_ned_m.y();
  EXPECT_TRUE(std::abs(e - (-17.5)) < 1e-6 || std::abs(e - 27.5) < 1e-6) << e;
  EXPECT_NEAR(aim.target_ned_m.x(), 150.0, 1e-6);
  EXPECT_LT(aim.gimbal.elevation_rad, 0.0);  // the point is 20 m below
}

TEST(ScanScheduler, PointsSeenOnBothSidesAndPointsBehindAreLeftOut) {
  ScanScheduler s({}, 1);
  PointMemory memory(64);
  memory.add(hit_at(100, -10));
  memory.add(hit_at(100, 0));   // two neighbours within 17.5 m: interior, not a target
  memory.add(hit_at(100, 10));
  memory.add(hit_at(-50, 0));   // behind: forgotten
  s.next(level_north(), memory, 0);
  EXPECT_EQ(memory.size(), 3u);
  const ScanAim aim = s.next(level_north(), memory, 0);
  ASSERT_EQ(aim.purpose, ScanAim::Purpose::kDimension);
  // The middle point is skipped: the target is half a triangle width beyond an edge point,
  // across the line of sight and away from the middle.
  const Vec2 t = aim.target_ned_m.head<2>();
  const Vec2 edge = t.y() > 0 ? Vec2{100, 10} : Vec2{100, -10};
  EXPECT_NEAR((t - edge).norm(), 17.5, 1e-6);
  EXPECT_NEAR((t - edge).dot(edge.normalized()), 0.0, 1e-6);
  EXPECT_GT(std::abs(t.y()), 20.0) << t.y();
}

TEST(ScanScheduler, WithoutANeighbourTheSideLeansTowardThePlannedPath) {
  int toward = 0;
  const int n = 4000;
  for (int seed = 0; seed < n; ++seed) {
    ScanScheduler s({}, static_cast<std::uint64_t>(seed));
    PointMemory memory(8);
    memory.add(hit_at(150, 0));
    s.next(level_north(), memory, -1);
    toward += s.next(level_north(), memory, -1).side == -1;
  }
  EXPECT_NEAR(static_cast<double>(toward) / n, 0.75, 0.03);
}

TEST(ScanScheduler, MissesAreRememberedSoTheSameStretchIsNotScannedTwice) {
  ScanParams params;
  params.look_ahead_steps = 3;  // 60, 230, 400 m
  ScanScheduler s(params, 1);
  PointMemory memory(64);
  // A level beam straight ahead returned nothing: the whole line to 400 m is free.
  ScanScheduler::record(level_north(), {0.0, 0.0}, false, 0.0, 0.0, 1, 400.0, memory);
  ASSERT_EQ(memory.size(), 1u);
  EXPECT_NEAR(memory[0].position_ned_m.x(), 400.0, 1e-9);
  EXPECT_FALSE(memory[0].hit);
  // Every trajectory point lies on that beam: the scheduler cycles through them all and, finding
  // none unscanned, aims at the last one tried rather than at nothing.
  const ScanAim aim = s.next(level_north(), memory, 0);
  EXPECT_EQ(aim.purpose, ScanAim::Purpose::kTrajectory);
  // Banked, the predicted points leave the beam and are scanned.
  AircraftPose banked = level_north();
  banked.roll_rad = deg_to_rad(30);
  ScanScheduler t(params, 1);
  const ScanAim first = t.next(banked, memory, 0);
  // The 60 m point along the turn (radius V^2 / (g tan 30 deg)), off the missed beam: not skipped.
  const double radius = 15.0 * 15.0 / (9.81 * std::tan(deg_to_rad(30)));
  EXPECT_NEAR(first.target_ned_m.head<2>().norm(), 2.0 * radius * std::sin(60.0 / (2.0 * radius)), 1e-6);
  // A hit is stored where the beam met the surface.
  ScanScheduler::record(level_north(), {deg_to_rad(10), 0.0}, true, 120.0, 1.0, 2, 400.0, memory);
  EXPECT_NEAR(memory[1].position_ned_m.x(), 120.0 * std::cos(deg_to_rad(10)), 1e-9);
  EXPECT_NEAR(memory[1].position_ned_m.y(), 120.0 * std::sin(deg_to_rad(10)), 1e-9);
}

TEST(ScanScheduler, AMissPassingBesideThePathDoesNotShowThePathFree) {
  // After a corner the aircraft flies a few metres off the leg, and its beams along the leg pass
  // beside it: a tower whose edge stands on the leg is missed by a beam 4 m to the side of it
  // (Theorem V.1 campaign, placement 38 at 3 r_t, collided with the tower when such beams were
  // taken to have shown the leg free). A beam that close to the path does not count; one within
  // the revisit radius does.
  std::vector<Vec2> path;
  ScanScheduler probe({}, 1);
  for (int k = 0; k < probe.params().look_ahead_steps; ++k) path.emplace_back(probe.look_ahead_m(k), 0.0);
  auto first_target_with_miss_beside = [&](double beside_m) {
    PointMemory memory(8);
    ScanPoint miss;
    miss.origin_ned_m = ned_from(-50, -beside_m, 50);
    miss.position_ned_m = ned_from(350, -beside_m, 50);
    memory.add(miss);
    ScanScheduler s({}, 1);
    return s.next(level_north(), memory, 0, path.data()).target_ned_m;
  };
  EXPECT_NEAR(first_target_with_miss_beside(4.0).x(), path[0].x(), 1e-9);
  EXPECT_GT(probe.params().revisit_radius_m, 1.5);
  EXPECT_GT(first_target_with_miss_beside(1.5).x(), path[0].x() + 1.0);
}

TEST(ScanScheduler, AimsBeyondTheGimbalAreClampedAndSaySo) {
  ScanScheduler s({}, 1);
  PointMemory memory(8);
  memory.add(hit_at(5, 60));  // far to the right, nearly abeam
  s.next(level_north(), memory, 0);
  const ScanAim aim = s.next(level_north(), memory, 0);
  EXPECT_EQ(aim.purpose, ScanAim::Purpose::kDimension);
  EXPECT_TRUE(aim.clamped);
  EXPECT_NEAR(std::abs(aim.gimbal.azimuth_rad), deg_to_rad(60), 1e-12);
}

}  // namespace
}  // namespace mavoid::reactive
