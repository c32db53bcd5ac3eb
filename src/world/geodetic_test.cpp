// The local frame's conversions to and from WGS-84 (GeographicLib's azimuthal equidistant
// projection), checked against the ellipsoid's published radius of curvature.
#include <gtest/gtest.h>

#include "mavoid/world/geodetic.hpp"

namespace mavoid::world {
namespace {

using geometry::Vec3;


TEST(LocalFrame, RoundTripsAgreeToAMicrometre) {
  const LocalFrame frame(GeoOrigin{40.0, -105.0, 1600.0});
  for (const Vec3& ned : {Vec3(0, 0, 0), Vec3(100, 0, 0), Vec3(-2500, 1800, -300),
                          Vec3(12000, -9000, 40), Vec3(0.5, 0.25, -0.125)}) {
    const Geodetic g = frame.to_geodetic(ned);
    EXPECT_LT((frame.to_ned(g) - ned).norm(), 1e-6) << ned.transpose();
  }
  const Geodetic g{40.01, -104.98, 1720.0};
  const Geodetic back = frame.to_geodetic(frame.to_ned(g));
  EXPECT_NEAR(back.lat_deg, g.lat_deg, 1e-11);
  EXPECT_NEAR(back.lon_deg, g.lon_deg, 1e-11);
  EXPECT_NEAR(back.alt_m, g.alt_m, 1e-6);
}

TEST(LocalFrame, AxesAreNorthEastDown) {
  const LocalFrame frame(GeoOrigin{40.0, 10.0, 0.0});
  // Meridional radius of curvature of WGS-84 at 40 deg is 6 361 816 m, so 100 m north is
  // 100 / 6361816 rad = 0.00090062 deg.
  const Geodetic north = frame.to_geodetic(Vec3(100.0, 0.0, 0.0));
  EXPECT_NEAR(north.lat_deg - 40.0, 0.00090062, 1e-8);
  EXPECT_NEAR(north.lon_deg, 10.0, 1e-12);
  const Vec3 east = frame.to_ned(40.0, 10.001, 0.0);
  EXPECT_GT(east.y(), 85.0);
  EXPECT_NEAR(east.x(), 0.0, 1e-3);
  const Vec3 up = frame.to_ned(40.0, 10.0, 50.0);
  EXPECT_NEAR(up.z(), -50.0, 1e-9);
  EXPECT_EQ(frame.origin().lat_deg, 40.0);
}

}  // namespace
}  // namespace mavoid::world
