#pragma once
// Kappa-trajectories (paper §III.C, Definition III.1; Anderson, Beard and McLain, "Real time
// dynamic trajectory smoothing for uninhabited aerial vehicles", IEEE TCST 13(3), 2005).
// The flown path round waypoint w_i: along the incoming leg until circle C_i, along C_i until
// C_p(kappa), along C_p until C_{i+1}, along C_{i+1} until the outgoing leg. kappa = 1 is the
// fillet tangent to both legs (shortest); kappa = 0 passes over w_i. Geometry:
// docs/paper-readings.md section "kappa-trajectories".
#include <array>
#include <vector>

#include "mavoid/geometry/arc.hpp"

namespace mavoid::planning {

using geometry::Arc2;
using geometry::Vec2;
using geometry::Vec3;

struct Corner {
  double turn_angle_rad = 0.0;  // heading change at the waypoint, 0..pi
  double extent_m = 0.0;        // how far along each leg from w_i the trajectory leaves it
  int arc_count = 0;            // 0 (straight through), 1 (kappa = 1) or 3
  std::array<Arc2, 3> arcs{};   // in flight order
  Vec2 entry{Vec2::Zero()};                   // on the incoming leg, extent_m before w_i
  Vec2 exit{Vec2::Zero()};                    // on the outgoing leg, extent_m after w_i
  [[nodiscard]] double length_m() const;
};

// Distance from w_i along each leg at which the kappa-trajectory meets it.
double kappa_extent_m(double turn_angle_rad, double turn_radius_m, double kappa);
// The same from the cosine of the turn angle (the dot product of the unit leg directions).
double kappa_extent_from_cos_m(double cos_turn_angle, double turn_radius_m, double kappa);
// Eq. 1: distance from w_i to p(kappa) along the bisector.
double kappa_point_offset_m(double turn_angle_rad, double turn_radius_m, double kappa);

// The corner flown at w between unit leg directions q_in and q_out (horizontal).
Corner kappa_corner(const Vec2& w, const Vec2& q_in, const Vec2& q_out, double turn_radius_m,
                    double kappa);

// One piece of a flown horizontal path: a straight stretch or an arc.
struct FlownPiece {
  bool is_arc = false;
  geometry::Segment2 segment;
  Arc2 arc;
  [[nodiscard]] double length_m() const { return is_arc ? arc.length() : segment.length(); }
};

// The whole horizontal trajectory an autopilot flying kappa-corners makes along the
// waypoints: straight legs shortened by each corner's extent, with the corner arcs between.
std::vector<FlownPiece> flown_path(const std::vector<Vec3>& waypoints, double turn_radius_m,
                                   double kappa);

}  // namespace mavoid::planning
