#pragma once
// Conversions between WGS-84 latitude and longitude with heights above mean sea level and the
// local NED frame tied to a world::GeoOrigin (docs/architecture.md, "The local frame").
#include <GeographicLib/AzimuthalEquidistant.hpp>

#include "mavoid/geometry/vec.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::world {

using geometry::Vec2;
using geometry::Vec3;

struct Geodetic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;  // height above mean sea level (the DEM's vertical datum)
};

// The frame every part of mavoid uses, and the one autopilots fly in: horizontal positions
// are the azimuthal equidistant projection about the origin on the WGS-84 ellipsoid
// (GeographicLib, exact: north and east are true distances along the geodesics from the
// origin, with a scale error under 1e-5 within 25 km), and altitude is height above mean sea
// level less the origin's. "Down" is the local vertical wherever the aircraft is, so a point
// 21 km away at the origin's height above the sea has altitude 0, as its barometer and a
// terrain-following autopilot read it; the Earth's curvature lives in the map projection,
// not in the altitudes. There is no tangent plane whose ground falls away with distance.
class LocalFrame {
 public:
  explicit LocalFrame(const GeoOrigin& origin);

  [[nodiscard]] const GeoOrigin& origin() const { return origin_; }
  [[nodiscard]] Vec3 to_ned(double lat_deg, double lon_deg, double alt_m) const;
  [[nodiscard]] Vec3 to_ned(const Geodetic& g) const { return to_ned(g.lat_deg, g.lon_deg, g.alt_m); }
  [[nodiscard]] Vec2 to_north_east(double lat_deg, double lon_deg) const;
  [[nodiscard]] Geodetic to_geodetic(const Vec3& ned) const;

 private:
  GeoOrigin origin_;
  GeographicLib::AzimuthalEquidistant projection_;
};

}  // namespace mavoid::world
