#include "mavoid/io/geodetic.hpp"

namespace mavoid::io {

LocalFrame::LocalFrame(const world::GeoOrigin& origin)
    : origin_(origin), enu_(origin.lat_deg, origin.lon_deg, origin.alt_m) {}

Vec3 LocalFrame::to_ned(double lat_deg, double lon_deg, double alt_m) const {
  double east = 0.0;
  double north = 0.0;
  double up = 0.0;
  enu_.Forward(lat_deg, lon_deg, alt_m, east, north, up);
  return {north, east, -up};
}

Geodetic LocalFrame::to_geodetic(const Vec3& ned) const {
  Geodetic g;
  enu_.Reverse(ned.y(), ned.x(), -ned.z(), g.lat_deg, g.lon_deg, g.alt_m);
  return g;
}

}  // namespace mavoid::io
