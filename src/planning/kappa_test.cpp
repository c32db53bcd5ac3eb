#include <gtest/gtest.h>

#include "mavoid/planning/kappa.hpp"

using namespace mavoid::planning;
using mavoid::geometry::deg_to_rad;
using mavoid::geometry::heading_of;
using mavoid::geometry::kPi;
using mavoid::geometry::unit_from_heading;

namespace {
// Heading of travel along an arc at fraction s.
double arc_heading(const Arc2& a, double s) {
  const double ang = a.start_angle_rad + s * a.sweep_rad;
  return ang + (a.sweep_rad >= 0 ? 0.5 * kPi : -0.5 * kPi);
}
double angle_diff(double a, double b) { return std::abs(mavoid::geometry::wrap_pi(a - b)); }
}  // namespace

// Table 1 / eq. 1 with kappa = 1: the fillet's inside distance at the bisector is
// R (1 / cos(phi / 2) - 1), and it meets the legs R tan(phi / 2) from the waypoint.
TEST(Kappa, FilletMatchesEquationOne) {
  const double r = 50.0;
  for (double deg : {10.0, 45.0, 90.0, 135.0}) {
    const double phi = deg_to_rad(deg);
    const Vec2 w(100, 100);
    const Corner c = kappa_corner(w, Vec2(1, 0), unit_from_heading(phi), r, 1.0);
    ASSERT_EQ(c.arc_count, 1);
    EXPECT_NEAR(c.extent_m, r * std::tan(0.5 * phi), 1e-9);
    const double inside = (w - c.arcs[0].at(0.5)).norm();
    EXPECT_NEAR(inside, r * (1.0 / std::cos(0.5 * phi) - 1.0), 1e-9) << deg;
    EXPECT_NEAR(std::abs(c.arcs[0].sweep_rad), phi, 1e-9);
  }
}

// Every corner, for any kappa, angle and turn direction, is a continuous, tangent-continuous
// chain from the incoming leg to the outgoing one, passing over p(kappa).
TEST(Kappa, CornersAreSmoothChainsThroughPKappa) {
  const double r = 30.0;
  for (double kappa : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    for (double deg : {-150.0, -90.0, -30.0, 5.0, 60.0, 120.0, 160.0}) {
      const double h_in = 0.3;
      const Vec2 q_in = unit_from_heading(h_in);
      const Vec2 q_out = unit_from_heading(h_in + deg_to_rad(deg));
      const Vec2 w(-20, 40);
      const Corner c = kappa_corner(w, q_in, q_out, r, kappa);
      ASSERT_GT(c.arc_count, 0);
      EXPECT_NEAR((c.arcs[0].start() - c.entry).norm(), 0.0, 1e-6);
      EXPECT_NEAR((c.arcs[static_cast<std::size_t>(c.arc_count - 1)].end() - c.exit).norm(), 0.0, 1e-6);
      EXPECT_NEAR(angle_diff(arc_heading(c.arcs[0], 0.0), h_in), 0.0, 1e-6);
      EXPECT_NEAR(angle_diff(arc_heading(c.arcs[static_cast<std::size_t>(c.arc_count - 1)], 1.0), heading_of(q_out)), 0.0, 1e-6);
      for (int k = 0; k + 1 < c.arc_count; ++k) {
        const Arc2& a = c.arcs[static_cast<std::size_t>(k)];
        const Arc2& b = c.arcs[static_cast<std::size_t>(k + 1)];
        EXPECT_NEAR((a.end() - b.start()).norm(), 0.0, 1e-6);
        EXPECT_NEAR(angle_diff(arc_heading(a, 1.0), arc_heading(b, 0.0)), 0.0, 1e-6);
      }
      // The trajectory passes over p(kappa) (eq. 1), on the middle arc.
      const double phi = std::abs(deg_to_rad(deg));
      const Vec2 bis = (q_out - q_in).normalized();
      const Vec2 p = w + bis * kappa_point_offset_m(phi, r, kappa);
      const Arc2& mid = c.arcs[c.arc_count == 3 ? 1 : 0];
      EXPECT_NEAR(distance(mid, p), 0.0, 1e-6) << "kappa " << kappa << " deg " << deg;
      EXPECT_NEAR(c.extent_m, kappa_extent_m(phi, r, kappa), 1e-9);
    }
  }
}

TEST(Kappa, ZeroFliesOverTheWaypointAndSomeKappaMatchesThePathLength) {
  const double r = 40.0;
  const double phi = deg_to_rad(90.0);
  const Vec2 w(0, 0);
  const Corner over = kappa_corner(w, Vec2(1, 0), Vec2(0, 1), r, 0.0);
  double nearest = 1e9;
  for (int i = 0; i <= 1000; ++i) nearest = std::min(nearest, (over.arcs[1].at(i / 1000.0) - w).norm());
  EXPECT_LT(nearest, 1e-3);
  // Anderson et al.: one kappa in (0, 1) gives a trajectory as long as the waypoint path.
  auto excess = [&](double kappa) {
    const Corner c = kappa_corner(w, Vec2(1, 0), Vec2(0, 1), r, kappa);
    return c.length_m() - 2.0 * c.extent_m;
  };
  EXPECT_GT(excess(0.0), 0.0);
  EXPECT_LT(excess(1.0), 0.0);
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) ((excess(0.5 * (lo + hi)) > 0.0) ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(excess(lo), 0.0, 1e-6);
  (void)phi;
}

TEST(Kappa, FlownPathIsContinuous) {
  const std::vector<Vec3> w{{0, 0, -50}, {200, 0, -50}, {200, 200, -50}, {400, 150, -50}};
  const auto pieces = flown_path(w, 50.0, 0.5);
  ASSERT_GE(pieces.size(), 5u);
  Vec2 cursor(0, 0);
  for (const FlownPiece& p : pieces) {
    const Vec2 s = p.is_arc ? p.arc.start() : p.segment.a;
    EXPECT_NEAR((s - cursor).norm(), 0.0, 1e-6);
    cursor = p.is_arc ? p.arc.end() : p.segment.b;
  }
  EXPECT_NEAR((cursor - Vec2(400, 150)).norm(), 0.0, 1e-9);
}
