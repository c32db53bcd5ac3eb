// Eqs. 8-10 as corrected in paper-notes §2, and the beam they give.
#include <gtest/gtest.h>

#include <cmath>

#include "mavoid/geometry/gimbal.hpp"
#include "mavoid/geometry/random.hpp"

namespace mavoid::geometry {
namespace {

TEST(Gimbal, AnglesOfPointsAheadRightAndBelow) {
  const Vec3 at{0, 0, -50};
  // paper-notes §2: straight ahead gives azimuth 0, to the right positive azimuth, below
  // negative elevation.
  GimbalAngles a = gimbal_angles_to({100, 0, -50}, at, 0, 0, 0);
  EXPECT_NEAR(a.azimuth_rad, 0.0, 1e-12);
  EXPECT_NEAR(a.elevation_rad, 0.0, 1e-12);
  a = gimbal_angles_to({100, 100, -50}, at, 0, 0, 0);
  EXPECT_NEAR(a.azimuth_rad, kPi / 4, 1e-12);
  a = gimbal_angles_to({100, 0, -50 + 100}, at, 0, 0, 0);
  EXPECT_NEAR(a.elevation_rad, -kPi / 4, 1e-12);
  // Heading east, a point to the south is on the right.
  a = gimbal_angles_to({-100, 0, -50}, at, 0, 0, kPi / 2);
  EXPECT_NEAR(a.azimuth_rad, kPi / 2, 1e-12);
  // Pitched 10 deg up, a point level ahead is 10 deg below the nose.
  a = gimbal_angles_to({100, 0, -50}, at, 0, deg_to_rad(10), 0);
  EXPECT_NEAR(a.elevation_rad, -deg_to_rad(10), 1e-12);
  // Banked 90 deg right, a point straight below is to the right of the nose (the right wing).
  a = gimbal_angles_to({0, 0, 0}, at, kPi / 2, 0, 0);
  EXPECT_NEAR(a.azimuth_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(a.elevation_rad, 0.0, 1e-12);
}

TEST(Gimbal, BodyRotationIsTheStandardAerospaceOneOverRandomAttitudes) {
  // R(phi) R(theta) R(psi) written out (Beard and McLain eq. 2.5), against ned_to_body.
  geometry::Rng rng(9);
  for (int i = 0; i < 500; ++i) {
    const double f = geometry::uniform(rng, -1.5, 1.5), t = geometry::uniform(rng, -1.4, 1.4),
                 s = geometry::uniform(rng, -kPi, kPi);
    const Vec3 v{geometry::uniform(rng, -100, 100), geometry::uniform(rng, -100, 100), geometry::uniform(rng, -100, 100)};
    const double cf = std::cos(f), sf = std::sin(f), ct = std::cos(t), st = std::sin(t), cs = std::cos(s), ss = std::sin(s);
    Eigen::Matrix3d r;
    r << ct * cs, ct * ss, -st,
        sf * st * cs - cf * ss, sf * st * ss + cf * cs, sf * ct,
        cf * st * cs + sf * ss, cf * st * ss - sf * cs, cf * ct;
    EXPECT_LT((ned_to_body(v, Vec3::Zero(), f, t, s) - r * v).norm(), 1e-9);
  }
}

TEST(Gimbal, BeamPointIsTheTargetAtItsRange) {
  geometry::Rng rng(13);
  for (int i = 0; i < 300; ++i) {
    const double f = geometry::uniform(rng, -0.8, 0.8), t = geometry::uniform(rng, -0.4, 0.4),
                 s = geometry::uniform(rng, -kPi, kPi);
    const Vec3 from{geometry::uniform(rng, -50, 50), geometry::uniform(rng, -50, 50), -60};
    const Vec3 target{geometry::uniform(rng, -400, 400), geometry::uniform(rng, -400, 400), geometry::uniform(rng, -100, 0)};
    const GimbalAngles g = gimbal_angles_to(target, from, f, t, s);
    EXPECT_LT((beam_point_ned(from, g, f, t, s, (target - from).norm()) - target).norm(), 1e-6);
  }
}

TEST(Gimbal, BeamDirectionFollowsGimbalAndAttitude) {
  auto dir = [](double az_deg, double el_deg, double roll_deg, double pitch_deg, double yaw_deg) {
    return beam_direction_ned({deg_to_rad(az_deg), deg_to_rad(el_deg)}, deg_to_rad(roll_deg), deg_to_rad(pitch_deg),
                               deg_to_rad(yaw_deg));
  };
  EXPECT_LT((dir(0, 0, 0, 0, 0) - Vec3(1, 0, 0)).norm(), 1e-12);             // ahead: north
  EXPECT_GT(dir(30, 0, 0, 0, 0).y(), 0.0);                                   // right of the nose: east
  EXPECT_GT(dir(0, -10, 0, 0, 0).z(), 0.0);                                  // below: down
  EXPECT_LT((dir(0, 0, 0, 0, 90) - Vec3(0, 1, 0)).norm(), 1e-12);            // heading east
  EXPECT_LT((dir(90, 0, 90, 0, 0) - Vec3(0, 0, 1)).norm(), 1e-12);           // rolled right: right wing down
  EXPECT_LT((dir(0, 0, 0, 30, 0) - Vec3(std::cos(deg_to_rad(30)), 0, -0.5)).norm(), 1e-12);  // nose up
}

}  // namespace
}  // namespace mavoid::geometry
