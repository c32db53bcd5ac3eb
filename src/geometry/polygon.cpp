#include "mavoid/geometry/polygon.hpp"

#include <algorithm>
#include <limits>

namespace mavoid::geometry {

Box2 Polygon2::bounds() const {
  Box2 box;
  for (const Vec2& v : vertices) box.extend(v);
  return box;
}

double Polygon2::signed_area() const {
  double twice = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    twice += cross2(vertices[i], vertices[(i + 1) % vertices.size()]);
  }
  return 0.5 * twice;
}

Vec2 Polygon2::centroid() const {
  const double a = signed_area();
  if (std::abs(a) < 1e-12) {
    Vec2 mean = Vec2::Zero();
    for (const Vec2& v : vertices) mean += v;
    return vertices.empty() ? mean : Vec2(mean / static_cast<double>(vertices.size()));
  }
  Vec2 c = Vec2::Zero();
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vec2& p = vertices[i];
    const Vec2& q = vertices[(i + 1) % vertices.size()];
    c += (p + q) * cross2(p, q);
  }
  return c / (6.0 * a);
}

Polygon2 make_rectangle(const Vec2& lo, const Vec2& hi) {
  return Polygon2{{{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}}};
}

namespace {
// Crossing-number test; points on the boundary may come out either way, which suits callers
// that also measure the distance to every edge.
bool strictly_inside(const Polygon2& poly, const Vec2& p) {
  const std::size_t n = poly.size();
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly.vertices[i];
    const Vec2& b = poly.vertices[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}
}  // namespace

bool contains(const Polygon2& poly, const Vec2& p) {
  const std::size_t n = poly.size();
  if (n < 3) return false;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly.vertices[i];
    const Vec2& b = poly.vertices[j];
    if (distance(Segment2{a, b}, p) <= 1e-9) return true;  // on the boundary
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

double distance(const Polygon2& poly, const Vec2& p) {
  if (contains(poly, p)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) best = std::min(best, distance(poly.edge(i), p));
  return best;
}

double distance(const Polygon2& poly, const Segment2& s) {
  if (poly.size() == 0) return std::numeric_limits<double>::infinity();
  if (poly.size() >= 3 && strictly_inside(poly, s.a)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    best = std::min(best, distance(poly.edge(i), s));
    if (best == 0.0) return 0.0;
  }
  return best;
}

bool intersects(const Polygon2& poly, const Segment2& s) { return distance(poly, s) == 0.0; }

bool is_simple(const Polygon2& poly) {
  const std::size_t n = poly.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if ((poly.vertices[i] - poly.vertices[(i + 1) % n]).norm() <= 0.0) return false;
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      if (adjacent) continue;
      if (intersects(poly.edge(i), poly.edge(j))) return false;
    }
  }
  // Adjacent edges folding back onto each other enclose nothing: not a footprint.
  return std::abs(poly.signed_area()) > 1e-9;
}

}  // namespace mavoid::geometry
