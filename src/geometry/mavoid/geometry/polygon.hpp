#pragma once
// Simple polygons (building footprints) in the (north, east) plane.
#include <vector>

#include "mavoid/geometry/segment.hpp"

namespace mavoid::geometry {

// Vertices in order, not closed (the last vertex joins the first). Either winding.
struct Polygon2 {
  std::vector<Vec2> vertices;

  [[nodiscard]] std::size_t size() const { return vertices.size(); }
  [[nodiscard]] Segment2 edge(std::size_t i) const {
    return {vertices[i], vertices[(i + 1) % vertices.size()]};
  }
  [[nodiscard]] Box2 bounds() const;
  // Signed area, positive when the vertices run clockwise seen from above in (north, east)
  // axes, i.e. counter-clockwise in the usual (x = north, y = east) maths convention.
  [[nodiscard]] double signed_area() const;
  [[nodiscard]] Vec2 centroid() const;
};

Polygon2 make_rectangle(const Vec2& min_corner, const Vec2& max_corner);

// True for points inside or on the boundary.
bool contains(const Polygon2& poly, const Vec2& p);
// Zero inside, else the distance to the boundary.
double distance(const Polygon2& poly, const Vec2& p);
// Zero when the segment touches or enters the polygon, else the least distance.
double distance(const Polygon2& poly, const Segment2& s);
bool intersects(const Polygon2& poly, const Segment2& s);
// True when the edges of the polygon do not cross each other (adjacent edges share a vertex).
bool is_simple(const Polygon2& poly);

}  // namespace mavoid::geometry
