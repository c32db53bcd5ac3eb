#pragma once
// Circular arcs in the (north, east) plane: the turning pieces of kappa-trajectories.
#include <optional>

#include "mavoid/geometry/polygon.hpp"

namespace mavoid::geometry {

struct Arc2 {
  Vec2 center{Vec2::Zero()};
  double radius_m = 0.0;
  // Angles of points on the circle measured with atan2(east, north), like headings.
  double start_angle_rad = 0.0;
  // Signed sweep: positive turns clockwise seen from above (a right turn in NED).
  double sweep_rad = 0.0;

  [[nodiscard]] Vec2 point_at_angle(double angle_rad) const {
    return center + radius_m * unit_from_heading(angle_rad);
  }
  [[nodiscard]] Vec2 start() const { return point_at_angle(start_angle_rad); }
  [[nodiscard]] Vec2 end() const { return point_at_angle(start_angle_rad + sweep_rad); }
  // Point at fraction s in [0, 1] of the sweep.
  [[nodiscard]] Vec2 at(double s) const { return point_at_angle(start_angle_rad + s * sweep_rad); }
  [[nodiscard]] double length() const { return radius_m * std::abs(sweep_rad); }
  // True when the circle's direction angle lies within the swept range.
  [[nodiscard]] bool covers_angle(double angle_rad) const;
  [[nodiscard]] Box2 bounds() const;
};

// The turn at radius_m from position, flying course_rad, towards target, up to where the
// aircraft heads straight at it (the turn of a Dubins turn-then-straight path, turning to the
// target's side): its end is where the tangent to target leaves the circle. nullopt when the
// target lies within the circle (no turn-then-straight reaches it).
std::optional<Arc2> turn_towards(const Vec2& position, double course_rad, double radius_m, const Vec2& target);

double distance(const Arc2& arc, const Vec2& p);
double distance(const Arc2& arc, const Segment2& s);
double distance(const Arc2& arc, const Polygon2& poly);

}  // namespace mavoid::geometry
