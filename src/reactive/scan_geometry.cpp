#include "mavoid/reactive/scan_geometry.hpp"

#include <cmath>

namespace mavoid::reactive {

Vec2 predict_position(const Vec2& p, double psi, double v, double phi, double sigma) {
  const double w = geometry::kGravityMps2 * std::tan(phi) / v;  // eq. 4
  const double turned = w * sigma;
  if (std::abs(turned) < 1e-6) {
    // Second-order series of eq. 7 in w s: the straight line bent by the small turn.
    const double half = 0.5 * turned;
    return p + v * sigma * Vec2{std::cos(psi + half), std::sin(psi + half)};
  }
  const double r = v / w;
  return p + r * Vec2{std::sin(psi + turned) - std::sin(psi), std::cos(psi) - std::cos(psi + turned)};
}

}  // namespace mavoid::reactive
