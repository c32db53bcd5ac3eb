#pragma once
// Exact 2-D segment queries: closest points, distances, intersection.
#include <optional>
#include <vector>

#include "mavoid/geometry/vec.hpp"

namespace mavoid::geometry {

struct Segment2 {
  Vec2 a{Vec2::Zero()};
  Vec2 b{Vec2::Zero()};
  [[nodiscard]] double length() const { return (b - a).norm(); }
  [[nodiscard]] Vec2 at(double t) const { return a + t * (b - a); }
  [[nodiscard]] Box2 bounds() const {
    Box2 box;
    box.extend(a);
    box.extend(b);
    return box;
  }
};

// Parameter in [0, 1] of the point of segment s closest to p.
double closest_parameter(const Segment2& s, const Vec2& p);
double distance(const Segment2& s, const Vec2& p);
// True when the closed segments share at least one point.
bool intersects(const Segment2& s, const Segment2& t);
double distance(const Segment2& s, const Segment2& t);

// The point `ahead_m` on along a polyline (its corners flown over) from where `position`
// projects onto its leg `from_leg` (points[from_leg] to points[from_leg + 1]), or nothing when
// the polyline ends first, the leg does not exist, or `position` lies more than `off_m` from it.
std::optional<Vec2> point_ahead_on_polyline(const std::vector<Vec2>& points, std::size_t from_leg, const Vec2& position,
                                            double ahead_m, double off_m);

}  // namespace mavoid::geometry
