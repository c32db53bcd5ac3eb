// Eq. 7 and eqs. 8-10 as corrected in paper-notes §2.
#include <gtest/gtest.h>

#include <cmath>

#include "mavoid/geometry/random.hpp"
#include "mavoid/reactive/scan_geometry.hpp"

namespace mavoid::reactive {
namespace {

using geometry::deg_to_rad;
using geometry::kPi;

// Eqs. 2-4 integrated by small steps: the independent reference for eq. 7.
Vec2 integrate(Vec2 p, double psi, double v, double phi, double sigma) {
  const int n = 20000;
  const double dt = sigma / n;
  const double w = 9.81 * std::tan(phi) / v;
  for (int i = 0; i < n; ++i) {
    const double mid = psi + 0.5 * w * dt;
    p += v * dt * Vec2{std::cos(mid), std::sin(mid)};
    psi += w * dt;
  }
  return p;
}

TEST(Prediction, EquationSevenMatchesTheIntegratedMotionOverManyStates) {
  geometry::Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec2 p{geometry::uniform(rng, -500, 500), geometry::uniform(rng, -500, 500)};
    const double psi = geometry::uniform(rng, -kPi, kPi);
    const double v = geometry::uniform(rng, 10, 25);
    const double phi = geometry::uniform(rng, -deg_to_rad(50), deg_to_rad(50));
    const double sigma = geometry::uniform(rng, 0, 10);
    EXPECT_LT((predict_position(p, psi, v, phi, sigma) - integrate(p, psi, v, phi, sigma)).norm(), 1e-6)
        << "trial " << trial;
  }
}

TEST(Prediction, TendsToTheStraightLineWithoutDividingByZero) {
  const Vec2 p{10, 20};
  for (const double phi : {0.0, 1e-12, -1e-9, 1e-7}) {
    const Vec2 q = predict_position(p, deg_to_rad(30), 15, phi, 4);
    EXPECT_TRUE(q.allFinite());
    EXPECT_LT((q - (p + 60.0 * Vec2{std::cos(deg_to_rad(30)), std::sin(deg_to_rad(30))})).norm(), 1e-4) << phi;
  }
  // A right bank curves the path to the right (east of a northbound track).
  EXPECT_GT(predict_position({0, 0}, 0.0, 15, deg_to_rad(20), 5).y(), 0.0);
  EXPECT_LT(predict_position({0, 0}, 0.0, 15, deg_to_rad(-20), 5).y(), 0.0);
}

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

}  // namespace
}  // namespace mavoid::reactive
