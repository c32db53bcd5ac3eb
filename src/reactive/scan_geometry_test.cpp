// Eq. 7 as corrected in paper-notes §2.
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

}  // namespace
}  // namespace mavoid::reactive
