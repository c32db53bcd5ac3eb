#pragma once
// Geometry of the laser scan scheduler (paper §IV.A), with the printed equations corrected as
// paper-notes §2 says:
// - eq. 7, the position sigma seconds ahead at constant bank phi (turn rate w = g tan phi / V):
//     N(s) = N + (V/w)(sin(psi + w s) - sin psi),  E(s) = E + (V/w)(cos psi - cos(psi + w s)),
//   which tends to the straight line N + V s cos psi, E + V s sin psi as phi -> 0 (handled by
//   a series below a small |w s|, never by dividing by a small tan phi);
// - eqs. 8-10, the gimbal angles that point the beam at a point: the point is taken into body
//   axes by the standard aerospace rotation R(phi) R(theta) R(psi) from NED, and
//   azimuth = atan2(y, x), elevation = atan2(-z, sqrt(x^2 + y^2)) (z down, elevation up).
#include "mavoid/geometry/vec.hpp"

namespace mavoid::reactive {

using geometry::Vec2;
using geometry::Vec3;

// Horizontal position (north, east) sigma_s seconds ahead of an aircraft at (north, east)
// flying at airspeed v_mps on heading psi_rad with bank phi_rad held (eqs. 2-4 integrated).
Vec2 predict_position(const Vec2& north_east_m, double psi_rad, double v_mps, double phi_rad, double sigma_s);

// Gimbal angles relative to the body: azimuth positive to the right of the nose, elevation
// positive above the body's x-y plane.
struct GimbalAngles {
  double azimuth_rad = 0.0;
  double elevation_rad = 0.0;
};

// The point in body axes (x forward, y right, z down) of an aircraft at position with attitude.
Vec3 ned_to_body(const Vec3& point_ned, const Vec3& position_ned, double roll_rad, double pitch_rad, double yaw_rad);

// The angles that point the beam from the aircraft at target (eqs. 8-10, corrected).
GimbalAngles gimbal_angles_to(const Vec3& target_ned, const Vec3& position_ned, double roll_rad, double pitch_rad,
                              double yaw_rad);

// The unit beam direction in NED for gimbal angles at an attitude (the inverse of the above).
Vec3 beam_direction_ned(const GimbalAngles& g, double roll_rad, double pitch_rad, double yaw_rad);

// Where a return of range_m puts the surface the beam met: the aircraft's turning of a range
// into a point (paper §IV.A), from its own estimate of position and attitude.
Vec3 beam_point_ned(const Vec3& position_ned, const GimbalAngles& g, double roll_rad, double pitch_rad, double yaw_rad,
                    double range_m);

}  // namespace mavoid::reactive
