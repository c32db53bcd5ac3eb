#include "mavoid/geometry/arc.hpp"

#include <algorithm>
#include <limits>

namespace mavoid::geometry {

bool Arc2::covers_angle(double angle_rad) const {
  if (std::abs(sweep_rad) >= 2.0 * kPi) return true;
  // Angular offset from the start in the direction of the sweep.
  const double offset = sweep_rad >= 0.0 ? wrap_two_pi(angle_rad - start_angle_rad)
                                         : wrap_two_pi(start_angle_rad - angle_rad);
  return offset <= std::abs(sweep_rad) + 1e-12;
}

Box2 Arc2::bounds() const {
  Box2 box;
  box.extend(start());
  box.extend(end());
  // Extreme points of the circle at direction angles 0, 90, 180, 270 deg.
  for (int k = 0; k < 4; ++k) {
    const double angle = k * 0.5 * kPi;
    if (covers_angle(angle)) box.extend(point_at_angle(angle));
  }
  return box;
}

double distance(const Arc2& arc, const Vec2& p) {
  const Vec2 d = p - arc.center;
  const double r = d.norm();
  if (r > 0.0 && arc.covers_angle(heading_of(d))) return std::abs(r - arc.radius_m);
  return std::min((arc.start() - p).norm(), (arc.end() - p).norm());
}

double distance(const Arc2& arc, const Segment2& s) {
  // The distance between an arc and a segment is attained at an endpoint of one of them,
  // at a crossing (distance zero), or where the circle's radius is perpendicular to the
  // segment's line. Each case is checked exactly.
  double best = std::min({distance(arc, s.a), distance(arc, s.b), distance(s, arc.start()),
                          distance(s, arc.end())});
  const Vec2 d = s.b - s.a;
  const double len2 = d.squaredNorm();
  if (len2 <= 0.0) return best;
  // Crossings of the segment's line with the circle: |a + t d - c|^2 = r^2.
  const Vec2 f = s.a - arc.center;
  const double b = 2.0 * f.dot(d);
  const double c = f.squaredNorm() - arc.radius_m * arc.radius_m;
  const double disc = b * b - 4.0 * len2 * c;
  if (disc >= 0.0) {
    const double root = std::sqrt(disc);
    for (double t : {(-b - root) / (2.0 * len2), (-b + root) / (2.0 * len2)}) {
      if (t >= 0.0 && t <= 1.0 && arc.covers_angle(heading_of(s.at(t) - arc.center))) return 0.0;
    }
  }
  // Foot of the perpendicular from the centre to the line, if inside the segment.
  const double t_foot = -f.dot(d) / len2;
  if (t_foot > 0.0 && t_foot < 1.0) {
    const Vec2 foot = s.at(t_foot);
    const Vec2 radial = foot - arc.center;
    const double r = radial.norm();
    if (r > 0.0 && arc.covers_angle(heading_of(radial))) {
      best = std::min(best, std::abs(r - arc.radius_m));
    }
  }
  return best;
}

double distance(const Arc2& arc, const Polygon2& poly) {
  if (poly.size() == 0) return std::numeric_limits<double>::infinity();
  if (contains(poly, arc.start())) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    best = std::min(best, distance(arc, poly.edge(i)));
    if (best == 0.0) return 0.0;
  }
  return best;
}

std::optional<Arc2> turn_towards(const Vec2& position, double course_rad, double radius_m, const Vec2& target) {
  const Vec2 right = right_normal(unit_from_heading(course_rad));
  const double sign = (target - position).dot(right) >= 0.0 ? 1.0 : -1.0;
  const Vec2 centre = position + sign * radius_m * right;
  const Vec2 to_target = target - centre;
  if (to_target.norm() <= radius_m) return std::nullopt;
  // The tangent point: the radius there makes acos(r / d) with the line from the centre to the
  // target, on the side the turn comes from.
  const double tangent_rad = heading_of(to_target) - sign * std::acos(radius_m / to_target.norm());
  Arc2 turn;
  turn.center = centre;
  turn.radius_m = radius_m;
  turn.start_angle_rad = heading_of(position - centre);
  turn.sweep_rad = sign * wrap_two_pi(sign * (tangent_rad - turn.start_angle_rad));
  return turn;
}

}  // namespace mavoid::geometry
