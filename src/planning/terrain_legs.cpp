#include "mavoid/planning/terrain_legs.hpp"

#include <algorithm>
#include <utility>

namespace mavoid::planning {

using geometry::Vec2;
using geometry::Vec3;

TerrainLegsResult straight_legs_over_terrain(const world::Terrain& terrain, const std::vector<Vec2>& track,
                                             const TerrainLegsParams& p) {
  TerrainLegsResult out;
  const auto at_height = [&](const Vec2& ne) {
    return Vec3(ne.x(), ne.y(), -(terrain.height_at(ne) + p.height_agl_m));
  };
  if (track.empty()) return out;
  out.waypoints.push_back(at_height(track.front()));
  // Depth-first over the pieces of each leg, nearest first, so points come out in order.
  std::vector<std::pair<Vec3, bool>> pending;  // (end point, is one of the track's own)
  for (std::size_t i = 1; i < track.size(); ++i) {
    pending.clear();
    pending.emplace_back(at_height(track[i]), true);
    while (!pending.empty()) {
      Vec3& a = out.waypoints.back();
      const Vec3 b = pending.back().first;
      const double length_m = (geometry::horizontal(b) - geometry::horizontal(a)).norm();
      if (length_m <= p.max_leg_m && terrain.segment_clear(a, b, p.min_clearance_m)) {
        out.waypoints.push_back(b);
        pending.pop_back();
        continue;
      }
      const Vec2 ha = geometry::horizontal(a), hb = geometry::horizontal(b);
      if (length_m > p.min_leg_m) {
        pending.emplace_back(at_height(0.5 * (ha + hb)), false);
        ++out.added;
        continue;
      }
      // Too short to split further: lift both ends over the highest ground between them.
      const double need_alt = terrain.height_range_along(ha, hb).second + p.min_clearance_m;
      a.z() = std::min(a.z(), -need_alt);
      Vec3 lifted = b;
      lifted.z() = std::min(lifted.z(), -need_alt);
      out.waypoints.push_back(lifted);
      pending.pop_back();
      ++out.lifted;
    }
  }
  return out;
}

}  // namespace mavoid::planning
