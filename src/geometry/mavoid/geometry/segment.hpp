#pragma once
// Exact 2-D segment queries: closest points, distances, intersection.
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

}  // namespace mavoid::geometry
