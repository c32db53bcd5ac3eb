#pragma once
// The aircraft's true state as the simulator knows it; the commands the flight computer sends to
// the airframe are the contract's (vehicle/commands.hpp). Frames (Beard and McLain, "Small
// Unmanned Aircraft", 2012, ch. 2): inertial local NED; body x forward, y right wing, z down;
// Euler angles roll-pitch-yaw (3-2-1).
#include <cmath>

#include "mavoid/geometry/vec.hpp"
#include "mavoid/vehicle/commands.hpp"

namespace mavoid::aircraft {

using vehicle::ActuatorCommands;
using vehicle::ControlSurfaces;

using geometry::Vec2;
using geometry::Vec3;

// What any aircraft model reports after a step; both the 6-DOF and the guidance model fill
// every field (the guidance model with its kinematic equivalents: pitch = flight-path angle,
// alpha = beta = 0).
struct AircraftState {
  double time_s = 0.0;
  Vec3 position_ned_m{Vec3::Zero()};
  Vec3 velocity_ned_mps{Vec3::Zero()};  // ground velocity, inertial frame
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;                  // heading, from north towards east
  Vec3 body_rates_radps{Vec3::Zero()};   // p, q, r
  double airspeed_mps = 0.0;             // |velocity relative to the air mass|
  double alpha_rad = 0.0;                // angle of attack
  double beta_rad = 0.0;                 // sideslip
  Vec3 wind_ned_mps{Vec3::Zero()};       // wind at the aircraft used in the last step
  double throttle = 0.0;                 // applied throttle, 0..1

  [[nodiscard]] double altitude_m() const { return -position_ned_m.z(); }
  [[nodiscard]] double groundspeed_mps() const { return velocity_ned_mps.head<2>().norm(); }
  [[nodiscard]] double course_rad() const {
    return std::atan2(velocity_ned_mps.y(), velocity_ned_mps.x());
  }
  [[nodiscard]] double climb_rate_mps() const { return -velocity_ned_mps.z(); }
};

}  // namespace mavoid::aircraft
