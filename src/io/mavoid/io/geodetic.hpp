#pragma once
// Conversions between WGS-84 geodetic coordinates and the local NED frame tied to a
// world::GeoOrigin (docs/architecture.md, "Conventions").
#include <GeographicLib/LocalCartesian.hpp>

#include "mavoid/geometry/vec.hpp"
#include "mavoid/world/world.hpp"

namespace mavoid::io {

using geometry::Vec3;

struct Geodetic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;  // ellipsoidal height
};

// The local tangent plane at the origin (GeographicLib::LocalCartesian, exact on the WGS-84
// ellipsoid), with its east-north-up axes turned to our north-east-down. "Down" everywhere is
// the origin's down: the ellipsoid 1 km from the origin lies about 8 cm below the plane.
class LocalFrame {
 public:
  explicit LocalFrame(const world::GeoOrigin& origin);

  [[nodiscard]] const world::GeoOrigin& origin() const { return origin_; }
  [[nodiscard]] Vec3 to_ned(double lat_deg, double lon_deg, double alt_m) const;
  [[nodiscard]] Vec3 to_ned(const Geodetic& g) const { return to_ned(g.lat_deg, g.lon_deg, g.alt_m); }
  [[nodiscard]] Geodetic to_geodetic(const Vec3& ned) const;

 private:
  world::GeoOrigin origin_;
  GeographicLib::LocalCartesian enu_;
};

}  // namespace mavoid::io
