#pragma once
// A two-axis gimbal on an aircraft body: the angles that point a beam at a point (paper eqs.
// 8-10, corrected as paper-notes §2 says) and the beam those angles give. The point is taken
// into body axes by the standard aerospace rotation R(phi) R(theta) R(psi) from NED (Beard and
// McLain eq. 2.5); azimuth = atan2(y, x), elevation = atan2(-z, sqrt(x^2 + y^2)) (z down,
// elevation up). Both the aircraft, which aims its laser, and the simulated laser, which fires
// along the aim, use this one definition.
#include "mavoid/geometry/vec.hpp"

namespace mavoid::geometry {

// Gimbal angles relative to the body: azimuth positive to the right of the nose, elevation
// positive above the body's x-y plane.
struct GimbalAngles {
  double azimuth_rad = 0.0;
  double elevation_rad = 0.0;
};

// What the laser ranger can reach: its range and the gimbal's stops. One description of the
// hardware, which the simulated laser (aircraft::LaserParams) fires within and the flight
// software's scan (reactive::ScanParams) aims within, as a real autopilot takes its
// rangefinder's limits as parameters.
struct LaserReach {
  double range_m = 400.0;
  double azimuth_limit_rad = deg_to_rad(60.0);   // either side of the nose
  double elevation_min_rad = deg_to_rad(-45.0);
  double elevation_max_rad = deg_to_rad(20.0);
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

}  // namespace mavoid::geometry
