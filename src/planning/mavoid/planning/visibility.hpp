#pragma once
// Shortest obstacle-free path at constant altitude, ignoring the turn limit: the reference
// that the a priori planner's path length is judged against (issue: "within 1.15 x the
// shortest obstacle-free path"). A visibility graph (Lozano-Perez and Wesley, CACM 1979) over
// the footprints of the buildings that reach the flight altitude, each grown by the clearance
// with mitred corners, searched with Dijkstra.
#include <optional>
#include <vector>

#include "mavoid/world/world.hpp"

namespace mavoid::planning {

struct VisibilityResult {
  bool found = false;
  std::vector<geometry::Vec3> waypoints;
  double length_m = 0.0;
};

// Start and goal at altitude_m; obstacles are buildings whose top is within clearance_m of
// altitude_m or above. Each leg of the result keeps clearance_m from every building (checked
// with World's exact test), so the length is that of a real path; mitred rather than rounded
// corners make it longer than the true shortest by under clearance_m * (2 tan(a/2) - a) per
// bend of angle a (0.2 m for a 45 deg bend at 5 m).
VisibilityResult shortest_path_at_altitude(const world::World& world, const geometry::Vec2& start,
                                           const geometry::Vec2& goal, double altitude_m,
                                           double clearance_m);

}  // namespace mavoid::planning
