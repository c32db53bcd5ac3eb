#pragma once
// A height-above-ground mission for an autopilot that has no terrain data: it flies straight
// legs between waypoints at the altitudes given (MAV_FRAME_GLOBAL), so the waypoints must be
// dense enough over rising ground that no leg cuts into it.
#include <cstddef>
#include <vector>

#include "mavoid/geometry/vec.hpp"
#include "mavoid/world/terrain.hpp"

namespace mavoid::planning {

struct TerrainLegsParams {
  double height_agl_m = 50.0;    // each point's height over the terrain below it
  double min_clearance_m = 5.0;  // what every straight leg keeps over the terrain
  double min_leg_m = 10.0;       // legs are split no shorter than this; a shorter one is lifted
  // Legs are split no longer than this, so that an autopilot's straight line between two
  // latitudes and longitudes and the local frame's stay within 0.1 m of each other (they part
  // by about L^2 tan(lat) / 8R).
  double max_leg_m = 2000.0;
};

struct TerrainLegsResult {
  std::vector<geometry::Vec3> waypoints;  // NED, local altitudes
  std::size_t added = 0;   // points put between the track's own
  std::size_t lifted = 0;  // legs whose ends were raised above height_agl_m to clear the ground
};

// The track's points at height_agl_m over the terrain, with midpoints added wherever the
// straight leg between two points comes closer than min_clearance_m to the surface (exact:
// Terrain::segment_clear), recursively. A leg that still dips at min_leg_m has both ends
// raised to clear the highest point under it; raising a point only raises the legs beside
// it, so every leg of the result keeps min_clearance_m.
TerrainLegsResult straight_legs_over_terrain(const world::Terrain& terrain, const std::vector<geometry::Vec2>& track,
                                             const TerrainLegsParams& params);

}  // namespace mavoid::planning
