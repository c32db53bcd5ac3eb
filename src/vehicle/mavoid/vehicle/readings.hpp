#pragma once
// The contract between the flight computer and the airframe, inward half: what the flight
// computer reads each step, from a simulated aircraft's sensor models (aircraft/sensors.hpp) or
// a real aircraft's sensors. The outward half is vehicle/commands.hpp.
#include <cstdint>

#include "mavoid/geometry/gimbal.hpp"
#include "mavoid/geometry/vec.hpp"

namespace mavoid::vehicle {

using geometry::Vec2;
using geometry::Vec3;

struct GpsFix {
  bool fresh = false;        // a new fix arrived at this sample
  double time_s = 0.0;       // when the last fix was taken
  Vec3 position_ned_m{Vec3::Zero()};
  Vec3 velocity_ned_mps{Vec3::Zero()};
};

// A laser return, when one arrived this step: the angles it was fired at (the aircraft's own
// command, within the gimbal's limits) and the range, or nothing (hit false).
struct LaserReturn {
  bool fresh = false;
  double t_s = 0.0;
  geometry::GimbalAngles fired;
  bool hit = false;
  double range_m = 0.0;
  std::uint32_t shot = 0;
};

struct SensorReadings {
  double time_s = 0.0;
  GpsFix gps;                               // the latest fix (fresh marks a new one)
  Vec3 gyro_radps{Vec3::Zero()};            // p, q, r
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;  // AHRS attitude solution
  double airspeed_mps = 0.0;                // pitot
  double baro_altitude_m = 0.0;             // above the local origin
  double rangefinder_agl_m = 0.0;           // height above ground, when valid
  bool rangefinder_valid = false;           // false beyond its range
  LaserReturn laser;                        // the laser ranger's return, when fresh
};

}  // namespace mavoid::vehicle
