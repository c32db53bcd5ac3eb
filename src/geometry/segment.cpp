#include "mavoid/geometry/segment.hpp"

#include <algorithm>

namespace mavoid::geometry {

double closest_parameter(const Segment2& s, const Vec2& p) {
  const Vec2 d = s.b - s.a;
  const double len2 = d.squaredNorm();
  if (len2 <= 0.0) return 0.0;
  return std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0);
}

double distance(const Segment2& s, const Vec2& p) { return (s.at(closest_parameter(s, p)) - p).norm(); }

namespace {
// Orientation of c relative to the directed line a->b: +1, -1 or 0 (collinear).
int orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double v = cross2(b - a, c - a);
  // Scale-aware tolerance so that collinear configurations built from rounded inputs count.
  const double tol = 1e-12 * ((b - a).norm() + 1.0) * ((c - a).norm() + 1.0);
  if (v > tol) return 1;
  if (v < -tol) return -1;
  return 0;
}
bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return p.x() <= std::max(a.x(), b.x()) + 1e-12 && p.x() >= std::min(a.x(), b.x()) - 1e-12 &&
         p.y() <= std::max(a.y(), b.y()) + 1e-12 && p.y() >= std::min(a.y(), b.y()) - 1e-12;
}
}  // namespace

bool intersects(const Segment2& s, const Segment2& t) {
  const int o1 = orientation(s.a, s.b, t.a);
  const int o2 = orientation(s.a, s.b, t.b);
  const int o3 = orientation(t.a, t.b, s.a);
  const int o4 = orientation(t.a, t.b, s.b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && on_segment(s.a, s.b, t.a)) return true;
  if (o2 == 0 && on_segment(s.a, s.b, t.b)) return true;
  if (o3 == 0 && on_segment(t.a, t.b, s.a)) return true;
  if (o4 == 0 && on_segment(t.a, t.b, s.b)) return true;
  return false;
}

double distance(const Segment2& s, const Segment2& t) {
  if (intersects(s, t)) return 0.0;
  return std::min({distance(s, t.a), distance(s, t.b), distance(t, s.a), distance(t, s.b)});
}

std::optional<Vec2> point_ahead_on_polyline(const std::vector<Vec2>& points, std::size_t from_leg, const Vec2& position,
                                            double ahead_m, double off_m) {
  if (from_leg + 1 >= points.size()) return std::nullopt;
  const Segment2 first{points[from_leg], points[from_leg + 1]};
  const double t = closest_parameter(first, position);
  if ((first.at(t) - position).norm() > off_m) return std::nullopt;
  double left_m = ahead_m + t * first.length();  // from the leg's start
  for (std::size_t i = from_leg; i + 1 < points.size(); ++i) {
    const double len = (points[i + 1] - points[i]).norm();
    if (left_m <= len) return Vec2(len > 0.0 ? Vec2(points[i] + (left_m / len) * (points[i + 1] - points[i])) : points[i]);
    left_m -= len;
  }
  return std::nullopt;
}

}  // namespace mavoid::geometry
