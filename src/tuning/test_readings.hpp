#pragma once
// Test support: sensor readings equal to the truth, so that a test closes the autopilot's
// loops round a model without the sensor models' noise (they have their own tests).
#include "mavoid/aircraft/sensors.hpp"

namespace mavoid::tuning::testing {

using aircraft::AircraftState;
using vehicle::SensorReadings;

inline SensorReadings perfect_readings(const AircraftState& s) {
  SensorReadings r;
  r.time_s = s.time_s;
  r.gps.fresh = true;
  r.gps.time_s = s.time_s;
  r.gps.position_ned_m = s.position_ned_m;
  r.gps.velocity_ned_mps = s.velocity_ned_mps;
  r.gyro_radps = s.body_rates_radps;
  r.roll_rad = s.roll_rad;
  r.pitch_rad = s.pitch_rad;
  r.yaw_rad = s.yaw_rad;
  r.airspeed_mps = s.airspeed_mps;
  r.baro_altitude_m = s.altitude_m();
  r.rangefinder_agl_m = s.altitude_m();
  r.rangefinder_valid = true;
  return r;
}

}  // namespace mavoid::tuning::testing
