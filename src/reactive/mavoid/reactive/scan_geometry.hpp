#pragma once
// Geometry of the laser scan scheduler (paper §IV.A), with the printed equations corrected as
// paper-notes §2 says:
// - eq. 7, the position sigma seconds ahead at constant bank phi (turn rate w = g tan phi / V):
//     N(s) = N + (V/w)(sin(psi + w s) - sin psi),  E(s) = E + (V/w)(cos psi - cos(psi + w s)),
//   which tends to the straight line N + V s cos psi, E + V s sin psi as phi -> 0 (handled by
//   a series below a small |w s|, never by dividing by a small tan phi);
// - eqs. 8-10, the gimbal angles that point the beam at a point, are geometry/gimbal.hpp's.
#include "mavoid/geometry/gimbal.hpp"
#include "mavoid/geometry/vec.hpp"

namespace mavoid::reactive {

using geometry::Vec2;
using geometry::Vec3;
using geometry::GimbalAngles;

// Horizontal position (north, east) sigma_s seconds ahead of an aircraft at (north, east)
// flying at airspeed v_mps on heading psi_rad with bank phi_rad held (eqs. 2-4 integrated).
Vec2 predict_position(const Vec2& north_east_m, double psi_rad, double v_mps, double phi_rad, double sigma_s);

}  // namespace mavoid::reactive
