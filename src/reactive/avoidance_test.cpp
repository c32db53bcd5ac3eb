// The reactive planner of §IV.B: tracking points (eqs. 11-13 corrected), triangles, removal of
// crossed sides, feasibility and choice.
#include <gtest/gtest.h>

#include <cmath>

#include "mavoid/geometry/random.hpp"
#include "mavoid/reactive/avoidance.hpp"

namespace mavoid::reactive {
namespace {

using geometry::deg_to_rad;
using geometry::kPi;

TEST(TrackingPoint, CaseOneIsWhereTheTurnCircleMeetsTheLineGoingAlongIt) {
  // Heading north at the origin, a right turn of 30 m: at its top the circle heads east along
  // the line north 30 m.
  bool one = false;
  const Vec2 r = tracking_point({0, 0}, 0.0, 30.0, {30, -100}, {30, 500}, &one);
  EXPECT_TRUE(one);
  EXPECT_LT((r - Vec2(30, 30)).norm(), 1e-4);
  // Mirrored: a line running west is met on a left turn.
  const Vec2 l = tracking_point({0, 0}, 0.0, 30.0, {30, 100}, {30, -500}, &one);
  EXPECT_TRUE(one);
  EXPECT_LT((l - Vec2(30, -30)).norm(), 1e-4);
  // Lines parallel to north (where eq. 13's slope form fails): a line running north 20 m to the
  // right is met where the turn, still heading along it, reaches it (the first root reached);
  // the other root, flown against the line's direction, is not.
  Vec2 c = tracking_point({0, 0}, 0.0, 30.0, {0, 20}, {500, 20}, &one);
  EXPECT_TRUE(one);
  EXPECT_LT((c - Vec2(std::sqrt(800.0), 20)).norm(), 1e-9);
  // The same line flown south: the circle meets it only going the wrong way: case 2.
  c = tracking_point({0, 0}, 0.0, 30.0, {500, 20}, {0, 20}, &one);
  EXPECT_FALSE(one);
  EXPECT_TRUE(c.allFinite());
}

TEST(TrackingPoint, CaseTwoProjectsAndAddsTheTurnAndTwoRadii) {
  // A line far to the right running north: no intersection. The projection is (0, 100); no
  // heading change; two turn radii along: (60, 100).
  bool one = true;
  Vec2 r = tracking_point({0, 0}, 0.0, 30.0, {0, 100}, {500, 100}, &one);
  EXPECT_FALSE(one);
  EXPECT_LT((r - Vec2(60, 100)).norm(), 1e-9);
  // Flying east toward a north-running line 300 m away: 90 deg to turn, so the arc r_t pi/2.
  r = tracking_point({0, 0}, kPi / 2, 30.0, {-100, 300}, {500, 300}, &one);
  EXPECT_FALSE(one);
  EXPECT_NEAR(r.x(), 30.0 * kPi / 2 + 60.0, 1e-9);
  EXPECT_NEAR(r.y(), 300.0, 1e-9);
}

TEST(Avoidance, OnePointAheadGivesTwoSidesAndChoosesOne) {
  AvoidancePlanner planner({90.0, 35.0, 30.0}, 16);
  const Vec2 point{100, 0};
  const AvoidanceDecision d = planner.plan({0, 0}, 0.0, 0.0, &point, 1);
  ASSERT_EQ(d.status, AvoidanceDecision::Status::kAvoid);
  ASSERT_EQ(planner.sides().size(), 2u);
  for (const AvoidanceSide& s : planner.sides()) {
    EXPECT_FALSE(s.crossed);
    EXPECT_LT((s.apex - Vec2(10, 0)).norm(), 1e-9);                // triangle_length before the point
    EXPECT_LT((s.end - Vec2(100, s.side * 17.5)).norm(), 1e-9);  // triangle_width / 2 beside it
  }
  const AvoidanceSide& chosen = planner.sides()[d.chosen];
  EXPECT_TRUE(chosen.trackable);
  EXPECT_LE(chosen.cost_m, planner.sides()[1 - d.chosen].cost_m);
}

TEST(Avoidance, ARowOfPointsAcrossThePathLeavesOnlyItsOutermostSides) {
  AvoidancePlanner planner({90.0, 35.0, 30.0}, 64);
  std::vector<Vec2> face;
  for (double e = -15; e <= 15.0 + 1e-9; e += 5) face.push_back({100, e});
  const AvoidanceDecision d = planner.plan({0, 0}, 0.0, 0.0, face.data(), face.size());
  ASSERT_EQ(d.status, AvoidanceDecision::Status::kAvoid);
  int survivors = 0;
  for (const AvoidanceSide& s : planner.sides()) {
    if (s.crossed) continue;
    ++survivors;
    EXPECT_NEAR(std::abs(s.end.y()), 15.0 + 17.5, 1e-9);  // the left of the leftmost, the right of the rightmost
  }
  EXPECT_EQ(survivors, 2);
  EXPECT_NEAR(std::abs(planner.sides()[d.chosen].end.y()), 32.5, 1e-9);
}

TEST(Avoidance, PointsBehindOrBeyondReachAreLeftOut) {
  AvoidancePlanner planner({90.0, 35.0, 30.0}, 16);
  const std::vector<Vec2> points{{-50, 0}, {200, 300}, {110, 0}};  // behind; beyond 1.25 x 90 m; just inside
  AvoidanceDecision d = planner.plan({0, 0}, 0.0, 0.0, points.data(), 2);
  EXPECT_EQ(d.status, AvoidanceDecision::Status::kClear);
  EXPECT_EQ(d.points_considered, 0u);
  d = planner.plan({0, 0}, 0.0, 0.0, points.data(), 3);
  EXPECT_EQ(d.points_considered, 1u);
}

TEST(Avoidance, TooCloseToTurnAwayInTimeNoSideIsTrackable) {
  // Theorem V.1 needs the aircraft triangle_length away; at 25 m, with 30 m turns, neither side
  // can be tracked before the point.
  AvoidancePlanner planner({90.0, 35.0, 30.0}, 16);
  const Vec2 point{25, 0};
  const AvoidanceDecision d = planner.plan({0, 0}, 0.0, 0.0, &point, 1);
  EXPECT_EQ(d.status, AvoidanceDecision::Status::kNoTrackableSide);
  for (const AvoidanceSide& s : planner.sides()) EXPECT_FALSE(s.trackable);
}

bool crosses_any_triangle(const AvoidanceSide& s, const std::vector<Vec2>& points, double heading, double course,
                          double length, double half_width) {
  const Vec2 u = geometry::unit_from_heading(course), n = geometry::right_normal(u);
  auto proper = [](const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
    const double d1 = geometry::cross2(q2 - q1, p1 - q1), d2 = geometry::cross2(q2 - q1, p2 - q1);
    const double d3 = geometry::cross2(p2 - p1, q1 - p1), d4 = geometry::cross2(p2 - p1, q2 - p1);
    return d1 * d2 < 0 && d3 * d4 < 0;
  };
  for (std::size_t j = 0; j < points.size(); ++j) {
    // Only the triangles step 2 kept: ahead of the aircraft at the origin and within reach.
    if (j == s.point || points[j].dot(geometry::unit_from_heading(heading)) < 0.0 || points[j].norm() > 1.25 * length) continue;
    const Vec2 a = points[j] - length * u, l = points[j] - half_width * n, r = points[j] + half_width * n;
    if (proper(s.apex, s.end, a, l) || proper(s.apex, s.end, a, r) || proper(s.apex, s.end, l, r)) return true;
  }
  return false;
}

// Property over many random obstacles and approach angles: every side kept crosses no
// triangle (checked against all of them, not only the lateral neighbours the planner walks),
// at least one left and one right side survive (paper: "at least two remaining sides"), and a
// chosen side is trackable.
TEST(Avoidance, KeptSidesCrossNoTriangleAndBothSidesSurvive) {
  geometry::Rng rng(17);
  AvoidancePlanner planner({90.0, 35.0, 30.0}, 200);
  for (int trial = 0; trial < 300; ++trial) {
    const double course = geometry::uniform(rng, -kPi, kPi);
    const double psi_d = course + geometry::uniform(rng, -0.6, 0.6);
    const Vec2 ahead = geometry::unit_from_heading(course);
    const Vec2 centre = geometry::uniform(rng, 60, 100) * ahead;
    std::vector<Vec2> points;
    const int n = static_cast<int>(geometry::uniform(rng, 1, 60));
    for (int k = 0; k < n; ++k)
      points.push_back(centre + Vec2{geometry::uniform(rng, -20, 20), geometry::uniform(rng, -20, 20)});
    const AvoidanceDecision d = planner.plan({0, 0}, course, psi_d, points.data(), points.size());
    int left = 0, right = 0;
    for (const AvoidanceSide& s : planner.sides()) {
      if (s.crossed) continue;
      (s.side < 0 ? left : right)++;
      // Re-index: sides name the input index, which is the same as points here (none dropped
      // unless behind or beyond reach).
      EXPECT_FALSE(crosses_any_triangle(s, points, course, psi_d, 90.0, 17.5)) << "trial " << trial;
    }
    if (d.points_considered > 0) {
      EXPECT_GE(left, 1) << "trial " << trial;
      EXPECT_GE(right, 1) << "trial " << trial;
    }
    if (d.status == AvoidanceDecision::Status::kAvoid) {
      EXPECT_TRUE(planner.sides()[d.chosen].trackable);
    }
  }
}

TEST(Avoidance, UsesNoMoreThanItsCapacityAndDoesNotGrow) {
  AvoidancePlanner planner({90.0, 35.0, 30.0}, 8);
  std::vector<Vec2> points;
  for (int k = 0; k < 50; ++k) points.push_back({100.0 + k, 0.0});
  const AvoidanceDecision d = planner.plan({0, 0}, 0.0, 0.0, points.data(), points.size());
  EXPECT_EQ(d.points_considered, 8u);
  const auto capacity = planner.sides().capacity();
  for (int k = 0; k < 20; ++k) planner.plan({0, 0}, 0.0, 0.0, points.data(), points.size());
  EXPECT_EQ(planner.sides().capacity(), capacity);
}

}  // namespace
}  // namespace mavoid::reactive
