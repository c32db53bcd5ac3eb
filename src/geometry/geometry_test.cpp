#include <gtest/gtest.h>

#include <random>

#include "mavoid/geometry/arc.hpp"

using namespace mavoid::geometry;

TEST(Angles, WrapPiStaysInHalfOpenRange) {
  EXPECT_NEAR(wrap_pi(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_pi(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_pi(0.5), 0.5, 1e-12);
  EXPECT_NEAR(wrap_two_pi(-0.5), 2.0 * kPi - 0.5, 1e-12);
}

TEST(Segment, DistanceAndIntersection) {
  const Segment2 s{{0, 0}, {10, 0}};
  EXPECT_NEAR(distance(s, Vec2{5, 3}), 3.0, 1e-12);
  EXPECT_NEAR(distance(s, Vec2{-3, 4}), 5.0, 1e-12);
  EXPECT_TRUE(intersects(s, Segment2{{5, -1}, {5, 1}}));
  EXPECT_FALSE(intersects(s, Segment2{{5, 1}, {6, 1}}));
  EXPECT_TRUE(intersects(s, Segment2{{10, 0}, {12, 5}}));  // touching endpoints count
  EXPECT_NEAR(distance(s, Segment2{{12, 0}, {20, 0}}), 2.0, 1e-12);
}

TEST(Segment, PointAheadOnAPolylineWalksRoundItsCorners) {
  const std::vector<Vec2> l{{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  // From (50, 3) on leg 0: 50 m to the corner, 100 up the second leg, 30 into the third.
  const auto p = point_ahead_on_polyline(l, 0, {50, 3}, 180.0, 10.0);
  ASSERT_TRUE(p);
  EXPECT_NEAR((*p - Vec2(70, 100)).norm(), 0.0, 1e-9);
  // From a later leg, a position behind its start projects onto the start.
  const auto q = point_ahead_on_polyline(l, 1, {95, -4}, 10.0, 10.0);
  ASSERT_TRUE(q);
  EXPECT_NEAR((*q - Vec2(100, 10)).norm(), 0.0, 1e-9);
  EXPECT_FALSE(point_ahead_on_polyline(l, 0, {50, 3}, 251.0, 10.0));  // past the end
  EXPECT_FALSE(point_ahead_on_polyline(l, 0, {50, 30}, 10.0, 10.0));  // off the leg
  EXPECT_FALSE(point_ahead_on_polyline(l, 3, {0, 100}, 10.0, 10.0));  // no such leg
  EXPECT_FALSE(point_ahead_on_polyline({}, 0, {0, 0}, 10.0, 10.0));
  // A leg of no length is walked over.
  const auto r = point_ahead_on_polyline({{0, 0}, {0, 0}, {0, 50}}, 0, {0, 0}, 20.0, 1.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR((*r - Vec2(0, 20)).norm(), 0.0, 1e-9);
}

TEST(Polygon, ContainsAndDistanceForConcaveFootprint) {
  // An L-shaped footprint: the notch at (north 5..10, east 5..10) is outside.
  const Polygon2 l{{{0, 0}, {10, 0}, {10, 5}, {5, 5}, {5, 10}, {0, 10}}};
  EXPECT_TRUE(is_simple(l));
  EXPECT_TRUE(contains(l, Vec2{2, 2}));
  EXPECT_TRUE(contains(l, Vec2{2, 8}));
  EXPECT_FALSE(contains(l, Vec2{8, 8}));
  EXPECT_NEAR(distance(l, Vec2{8, 8}), 3.0, 1e-12);
  EXPECT_NEAR(std::abs(l.signed_area()), 75.0, 1e-12);
  // A segment through the notch only, touching nothing.
  EXPECT_NEAR(distance(l, Segment2{{7, 12}, {12, 7}}), 2.0 * std::sqrt(2.0), 1e-9);
  // A segment crossing a thin wall is caught even when both ends are outside.
  const Polygon2 wall = make_rectangle({0, 0}, {0.01, 100});
  EXPECT_TRUE(intersects(wall, Segment2{{-50, 50}, {50, 50.5}}));
  const Polygon2 bowtie{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}};
  EXPECT_FALSE(is_simple(bowtie));
  const Polygon2 folded{{{0, 0}, {10, 10}, {20, 20}}};
  EXPECT_FALSE(is_simple(folded));
}

TEST(Arc, BoundsAndCoverage) {
  const Arc2 quarter{{0, 0}, 10.0, 0.0, 0.5 * kPi};  // from north round to east, clockwise
  EXPECT_TRUE(quarter.covers_angle(0.25 * kPi));
  EXPECT_FALSE(quarter.covers_angle(-0.25 * kPi));
  EXPECT_NEAR((quarter.end() - Vec2(0, 10)).norm(), 0.0, 1e-12);
  const Box2 b = quarter.bounds();
  EXPECT_NEAR(b.min.x(), 0.0, 1e-9);
  EXPECT_NEAR(b.max.x(), 10.0, 1e-9);
  EXPECT_NEAR(b.max.y(), 10.0, 1e-9);
  const Arc2 ccw{{0, 0}, 10.0, 0.0, -0.5 * kPi};  // from north round to west
  EXPECT_TRUE(ccw.covers_angle(-0.25 * kPi));
  EXPECT_FALSE(ccw.covers_angle(0.25 * kPi));
}

// Property test: the exact arc-segment distance agrees with dense sampling of both curves
// (sampling can only over-estimate, so exact <= sampled and the gap shrinks with density).
TEST(Arc, TurnTowardsATargetStartsOnTheCourseAndEndsHeadingStraightAtIt) {
  // Property over random poses and targets: the arc starts at the aircraft along its course,
  // turns to the target's side, and where it ends the direction of flight points at the target
  // (ahead of it, not behind); a target within the turn's circle has no such turn.
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-300.0, 300.0);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  int within = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vec2 position{u(rng), u(rng)};
    const Vec2 target{u(rng), u(rng)};
    const double course = ang(rng);
    const double r = 20.0 + 0.2 * std::abs(u(rng));
    const std::optional<Arc2> turn = turn_towards(position, course, r, target);
    const Vec2 right = right_normal(unit_from_heading(course));
    const double side = (target - position).dot(right) >= 0.0 ? 1.0 : -1.0;
    if (!turn) {
      EXPECT_LE((target - (position + side * r * right)).norm(), r + 1e-9) << "trial " << trial;
      ++within;
      continue;
    }
    EXPECT_NEAR((turn->start() - position).norm(), 0.0, 1e-9) << "trial " << trial;
    EXPECT_GE(turn->sweep_rad * side, 0.0) << "trial " << trial;
    EXPECT_LT(std::abs(turn->sweep_rad), 2.0 * kPi) << "trial " << trial;
    // Flying the arc, the direction at an angle is the radius turned a quarter in the sweep's sense.
    auto heading_at = [&](double angle) { return angle + (turn->sweep_rad >= 0.0 ? 0.5 : -0.5) * kPi; };
    EXPECT_NEAR(wrap_pi(heading_at(turn->start_angle_rad) - course), 0.0, 1e-9) << "trial " << trial;
    const Vec2 out = unit_from_heading(heading_at(turn->start_angle_rad + turn->sweep_rad));
    const Vec2 to_target = target - turn->end();
    EXPECT_NEAR(out.dot(to_target.normalized()), 1.0, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(within, 0);
  EXPECT_LT(within, 300);
}

TEST(Arc, SegmentDistanceMatchesDenseSampling) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  for (int trial = 0; trial < 2000; ++trial) {
    const Arc2 arc{{u(rng), u(rng)}, 5.0 + std::abs(u(rng)) * 0.5, ang(rng), ang(rng) * 1.5};
    const Segment2 seg{{u(rng), u(rng)}, {u(rng), u(rng)}};
    const double exact = distance(arc, seg);
    double sampled = std::numeric_limits<double>::infinity();
    constexpr int kN = 1500;
    for (int i = 0; i <= kN; ++i) {
      sampled = std::min(sampled, distance(seg, arc.at(static_cast<double>(i) / kN)));
    }
    EXPECT_LE(exact, sampled + 1e-9) << "trial " << trial;
    EXPECT_NEAR(exact, sampled, 0.05) << "trial " << trial;
  }
}
