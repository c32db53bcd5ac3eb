#include "mavoid/world/geodetic.hpp"

#include <GeographicLib/Geodesic.hpp>

namespace mavoid::world {

LocalFrame::LocalFrame(const GeoOrigin& origin)
    : origin_(origin), projection_(GeographicLib::Geodesic::WGS84()) {}

Vec2 LocalFrame::to_north_east(double lat_deg, double lon_deg) const {
  double east = 0.0, north = 0.0, azimuth = 0.0, scale = 0.0;
  projection_.Forward(origin_.lat_deg, origin_.lon_deg, lat_deg, lon_deg, east, north, azimuth, scale);
  return {north, east};
}

Vec3 LocalFrame::to_ned(double lat_deg, double lon_deg, double alt_m) const {
  const Vec2 ne = to_north_east(lat_deg, lon_deg);
  return {ne.x(), ne.y(), -(alt_m - origin_.alt_m)};
}

Geodetic LocalFrame::to_geodetic(const Vec3& ned) const {
  Geodetic g;
  double azimuth = 0.0, scale = 0.0;
  projection_.Reverse(origin_.lat_deg, origin_.lon_deg, ned.y(), ned.x(), g.lat_deg, g.lon_deg, azimuth, scale);
  g.alt_m = origin_.alt_m - ned.z();
  return g;
}

}  // namespace mavoid::world
