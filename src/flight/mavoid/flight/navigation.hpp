#pragma once
// The autopilot's navigation filter: a state estimate from sensor readings alone. GPS position
// is propagated between fixes with the GPS velocity (dead reckoning), altitude comes from the
// barometer smoothed by a first-order low-pass filter, airspeed from the pitot likewise, attitude
// and rates from the AHRS and gyros (Beard and McLain, "Small Unmanned Aircraft" §8.3's
// low-pass filters; a full EKF is not needed at this sensor quality).
#include "mavoid/vehicle/readings.hpp"

namespace mavoid::flight {

using geometry::Vec2;
using geometry::Vec3;
using vehicle::LaserReturn;
using vehicle::SensorReadings;

struct NavigationEstimate {
  double time_s = 0.0;
  Vec3 position_ned_m{Vec3::Zero()};
  Vec3 velocity_ned_mps{Vec3::Zero()};
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  Vec3 body_rates_radps{Vec3::Zero()};
  double airspeed_mps = 0.0;
  double agl_m = 0.0;
  bool agl_valid = false;
  bool initialised = false;
  [[nodiscard]] double altitude_m() const { return -position_ned_m.z(); }
  [[nodiscard]] double groundspeed_mps() const { return velocity_ned_mps.head<2>().norm(); }
  [[nodiscard]] double course_rad() const;  // from the velocity, the yaw when nearly still
};

struct NavigationParams {
  double altitude_filter_hz = 2.0;
  double airspeed_filter_hz = 3.0;
};

class Navigator {
 public:
  explicit Navigator(const NavigationParams& p = {}) : p_(p) {}
  const NavigationEstimate& update(const SensorReadings& r, double dt_s);
  [[nodiscard]] const NavigationEstimate& estimate() const { return est_; }

 private:
  NavigationParams p_;
  NavigationEstimate est_;
  double last_fix_time_s_ = -1.0;
  std::size_t samples_ = 0;  // barometer and pitot samples taken so far
};

}  // namespace mavoid::flight
