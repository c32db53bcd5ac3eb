#pragma once
// Kappa-trajectories (paper §III.C, Definition III.1; Anderson, Beard and McLain, "Real time
// dynamic trajectory smoothing for uninhabited aerial vehicles", IEEE TCST 13(3), 2005).
// The flown path round waypoint w_i: along the incoming leg until circle C_i, along C_i until
// C_p(kappa), along C_p until C_{i+1}, along C_{i+1} until the outgoing leg. kappa = 1 is the
// fillet tangent to both legs (shortest); kappa = 0 passes over w_i. Geometry:
// docs/paper-readings.md section "kappa-trajectories".
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "mavoid/geometry/arc.hpp"
#include "mavoid/geometry/segment.hpp"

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

// One piece of the kappa-trajectory: a straight stretch of a leg or an arc of a corner.
struct FlownPiece {
  bool is_arc = false;
  geometry::Segment2 segment;
  Arc2 arc;
  Vec2 direction_ne{1.0, 0.0};  // a stretch's: its leg's direction
  std::size_t leg = 0;          // the waypoint a stretch leads to, or a corner's arcs turn round
  int corner_piece = -1;        // an arc's place in its corner (0..2); -1 on a stretch
  double start_alt_m = 0.0, end_alt_m = 0.0;  // linear along each leg, across each corner
  [[nodiscard]] double length_m() const { return is_arc ? arc.length() : segment.length(); }
};

struct TrajectoryOptions {
  // Arcs sweeping more than 0.9 pi are cut in two: the half-plane at the end of such an arc,
  // by which a path manager switches to the next piece, would be crossed already at its start.
  bool split_long_arcs = false;
  // Waypoint i is called i - index_offset in `leg` and in messages: the path manager puts a
  // virtual waypoint before the mission's first (point_before_start).
  std::size_t index_offset = 0;
};

// The trajectory an autopilot flying kappa-corners makes along the waypoints (paper §III.C):
// straight legs shortened by each corner's extent, with the corner's arcs between. The one
// construction of it: the path manager flies it, the plan's picture draws it, the tests check
// it. Empty string, or why it cannot be flown: fewer than two waypoints, a radius that is not
// positive, two waypoints at one place, a corner that needs more of a leg than the leg (or the
// corner before) leaves. Reuses out's storage.
std::string kappa_trajectory(const std::vector<Vec3>& waypoints, double turn_radius_m, double kappa,
                             std::vector<FlownPiece>& out, const TrajectoryOptions& options = {});

// The same for drawing a path that may not be flyable: as far as it can be flown, then the
// waypoints left joined by straight stretches.
std::vector<FlownPiece> flown_path(const std::vector<Vec3>& waypoints, double turn_radius_m,
                                   double kappa);

}  // namespace mavoid::planning
