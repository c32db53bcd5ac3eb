#include "mavoid/flight/navigation.hpp"

#include <algorithm>
#include <cmath>

namespace mavoid::flight {

double NavigationEstimate::course_rad() const {
  if (groundspeed_mps() < 0.5) return yaw_rad;
  return std::atan2(velocity_ned_mps.y(), velocity_ned_mps.x());
}

namespace {
// Gain of a discrete first-order low-pass filter with cut-off f_hz at step dt_s.
double low_pass_gain(double f_hz, double dt_s) {
  return 1.0 - std::exp(-2.0 * geometry::kPi * f_hz * dt_s);
}
}  // namespace

const NavigationEstimate& Navigator::update(const SensorReadings& r, double dt_s) {
  est_.time_s = r.time_s;
  est_.roll_rad = r.roll_rad;
  est_.pitch_rad = r.pitch_rad;
  est_.yaw_rad = r.yaw_rad;
  est_.body_rates_radps = r.gyro_radps;
  est_.agl_valid = r.rangefinder_valid;
  if (r.rangefinder_valid) est_.agl_m = r.rangefinder_agl_m;
  if (!est_.initialised) {
    est_.position_ned_m = r.gps.position_ned_m;
    est_.position_ned_m.z() = -r.baro_altitude_m;
    est_.velocity_ned_mps = r.gps.velocity_ned_mps;
    est_.airspeed_mps = r.airspeed_mps;
    last_fix_time_s_ = r.gps.time_s;
    est_.initialised = true;
    samples_ = 1;
    return est_;
  }
  // Until the low-pass filters' memory is full, each new sample weighs 1/n: the estimate is the
  // mean of the samples so far, not one raw first reading decayed (a growing-memory start).
  ++samples_;
  const double mean_gain = 1.0 / static_cast<double>(samples_);
  // Horizontal: dead reckoning on the last GPS velocity, reset to each new fix carried
  // forward by the time since it was taken.
  if (r.gps.fresh && r.gps.time_s != last_fix_time_s_) {
    last_fix_time_s_ = r.gps.time_s;
    est_.velocity_ned_mps = r.gps.velocity_ned_mps;
    const double age = r.time_s - r.gps.time_s;
    est_.position_ned_m.x() = r.gps.position_ned_m.x() + est_.velocity_ned_mps.x() * age;
    est_.position_ned_m.y() = r.gps.position_ned_m.y() + est_.velocity_ned_mps.y() * age;
  } else {
    est_.position_ned_m.x() += est_.velocity_ned_mps.x() * dt_s;
    est_.position_ned_m.y() += est_.velocity_ned_mps.y() * dt_s;
  }
  const double ka = std::max(mean_gain, low_pass_gain(p_.altitude_filter_hz, dt_s));
  const double altitude = est_.altitude_m() + ka * (r.baro_altitude_m - est_.altitude_m());
  est_.position_ned_m.z() = -altitude;
  const double kv = std::max(mean_gain, low_pass_gain(p_.airspeed_filter_hz, dt_s));
  est_.airspeed_mps += kv * (r.airspeed_mps - est_.airspeed_mps);
  return est_;
}

}  // namespace mavoid::flight
