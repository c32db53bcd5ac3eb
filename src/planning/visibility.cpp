#include "mavoid/planning/visibility.hpp"

#include <cmath>
#include <limits>
#include <queue>

namespace mavoid::planning {

using geometry::Vec2;
using geometry::Vec3;

VisibilityResult shortest_path_at_altitude(const world::World& world, const Vec2& start, const Vec2& goal,
                                           double altitude_m, double clearance_m) {
  // The grown corners sit a hair further out than the clearance, and legs are tested at the
  // clearance itself, so that a leg grazing a grown corner still passes the exact test.
  const double grow = clearance_m * 1.001 + 1e-6;
  std::vector<Vec2> nodes{start, goal};
  for (const world::Building& b : world.buildings()) {
    if (b.top_alt_m + clearance_m <= altitude_m || b.base_alt_m - clearance_m >= altitude_m) continue;
    const auto& v = b.footprint.vertices;
    const std::size_t n = v.size();
    const double orient = b.footprint.signed_area() > 0 ? 1.0 : -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 e0 = (v[i] - v[(i + n - 1) % n]).normalized();
      const Vec2 e1 = (v[(i + 1) % n] - v[i]).normalized();
      // Only convex corners can lie on a shortest path.
      if (orient * geometry::cross2(e0, e1) <= 0.0) continue;
      // Outward normals of the two edges; the mitred corner lies along their sum.
      const Vec2 n0 = -orient * geometry::right_normal(e0);
      const Vec2 n1 = -orient * geometry::right_normal(e1);
      const Vec2 bis = (n0 + n1).normalized();
      const double cos_half = std::max(0.2, bis.dot(n0));
      const Vec2 p = v[i] + bis * (grow / cos_half);
      if (world.bounds().horizontal.contains(p)) nodes.push_back(p);
    }
  }
  const std::size_t n = nodes.size();
  auto free = [&](std::size_t a, std::size_t b) {
    return world.segment_free(Vec3(nodes[a].x(), nodes[a].y(), -altitude_m),
                              Vec3(nodes[b].x(), nodes[b].y(), -altitude_m), clearance_m);
  };
  // Dijkstra with edges tested lazily, when a node is settled.
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> prev(n, n);
  std::vector<char> done(n, 0);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[0] = 0.0;
  open.push({0.0, 0});
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (done[u]) continue;
    done[u] = 1;
    if (u == 1) break;
    for (std::size_t v = 0; v < n; ++v) {
      if (done[v] || v == u) continue;
      const double nd = d + (nodes[v] - nodes[u]).norm();
      if (nd >= dist[v]) continue;
      if (!free(u, v)) continue;
      dist[v] = nd;
      prev[v] = u;
      open.push({nd, v});
    }
  }
  VisibilityResult r;
  if (!done[1]) return r;
  r.found = true;
  r.length_m = dist[1];
  std::vector<Vec3> rev;
  for (std::size_t v = 1; v != n; v = prev[v]) {
    rev.emplace_back(nodes[v].x(), nodes[v].y(), -altitude_m);
    if (v == 0) break;
  }
  r.waypoints.assign(rev.rbegin(), rev.rend());
  return r;
}

}  // namespace mavoid::planning
