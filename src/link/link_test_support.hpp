#pragma once
// For the link's tests: mission items at local positions, as a ground station makes them.
#include <cmath>
#include <vector>

#include "mavoid/link/mav_enums.hpp"
#include "mavoid/link/messages.hpp"
#include "mavoid/world/geodetic.hpp"

namespace mavoid::link {

// NAV_WAYPOINT items in GLOBAL_RELATIVE_ALT_INT at these NED points, altitudes relative to
// ground at the origin's height.
inline std::vector<MissionItemInt> items_at(const world::LocalFrame& frame, const std::vector<geometry::Vec3>& ned) {
  std::vector<MissionItemInt> items;
  for (const geometry::Vec3& q : ned) {
    const world::Geodetic g = frame.to_geodetic(q);
    MissionItemInt it;
    it.x = static_cast<std::int32_t>(std::lround(g.lat_deg * 1e7));
    it.y = static_cast<std::int32_t>(std::lround(g.lon_deg * 1e7));
    it.z = static_cast<float>(-q.z());
    it.command = mav::kCmdNavWaypoint;
    it.frame = mav::kFrameGlobalRelativeAltInt;
    it.autocontinue = 1;
    items.push_back(it);
  }
  return items;
}

}  // namespace mavoid::link
