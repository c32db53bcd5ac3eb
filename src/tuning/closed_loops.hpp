#pragma once
// Test support: the loops of flight::Autopilot::update written out one by one (the same laws,
// limits and anti-windup), acting on the true state, so that a test closes each alone round a
// model of the aircraft. Each test's InnerLoopsAreTheAutopilotsLaws checks them against the
// Autopilot itself.
#include <algorithm>
#include <cmath>

#include "mavoid/aircraft/state.hpp"
#include "mavoid/flight/autopilot.hpp"
#include "mavoid/geometry/vec.hpp"

namespace mavoid::tuning::testing {

struct ClosedLoops {
  ClosedLoops(const flight::AutopilotGains& gains, const flight::AutopilotParams& params, double step_s)
      : g(gains), p(params), dt_s(step_s) {}

  const flight::AutopilotGains& g;
  flight::AutopilotParams p;
  double dt_s;
  double course_integral = 0.0, altitude_integral = 0.0, throttle_integral = 0.0;
  double yaw_rate_lowpass = 0.0;  // the yaw damper's washout
  double max_abs_roll_cmd = 0.0;

  // Roll hold -> aileron (eqs. 6.6-6.8).
  [[nodiscard]] double aileron(double roll_cmd, const aircraft::AircraftState& s) const {
    return std::clamp(g.trim.aileron_rad + g.kp_roll * (roll_cmd - s.roll_rad) - g.kd_roll * s.body_rates_radps.x(),
                      -g.aileron_limit_rad, g.aileron_limit_rad);
  }
  // Course hold -> roll command (PI, integrating only when unsaturated).
  double roll_cmd(double course_cmd, const aircraft::AircraftState& s) {
    const double e = geometry::wrap_pi(course_cmd - s.course_rad());
    const double raw = g.kp_course * e + g.ki_course * course_integral;
    const double limited = std::clamp(raw, -p.roll_limit_rad, p.roll_limit_rad);
    if (limited == raw) course_integral += e * dt_s;
    max_abs_roll_cmd = std::max(max_abs_roll_cmd, std::abs(limited));
    return limited;
  }
  // Pitch hold -> elevator (eqs. 6.21-6.24), within the elevator's limits (the nose-up one is
  // the stall protection's).
  [[nodiscard]] double elevator(double pitch_cmd, const aircraft::AircraftState& s) const {
    const double raw =
        g.trim.elevator_rad + g.kp_pitch * (pitch_cmd - s.pitch_rad) - g.kd_pitch * s.body_rates_radps.y();
    return std::clamp(raw, g.elevator_min_rad, g.elevator_max_rad);
  }
  // Yaw damper -> rudder: the trim's plus the gain times the washed-out yaw rate.
  double rudder(const aircraft::AircraftState& s) {
    if (g.k_yaw_damper == 0.0) return g.trim.rudder_rad;
    const double r = s.body_rates_radps.z();
    yaw_rate_lowpass += (r - yaw_rate_lowpass) * std::min(1.0, dt_s / p.yaw_damper_washout_s);
    return std::clamp(g.trim.rudder_rad + g.k_yaw_damper * (r - yaw_rate_lowpass), -g.rudder_limit_rad, g.rudder_limit_rad);
  }
  // Altitude hold -> pitch command (trim pitch and bank feed-forward plus PI, eqs. 6.26-6.27,
  // and the climb-rate feedback toward level flight).
  double pitch_cmd(double altitude_cmd, const aircraft::AircraftState& s) {
    const double e = altitude_cmd - s.altitude_m();
    const double bank = std::min(std::abs(s.roll_rad), 1.2);
    const double raw = g.trim_pitch_rad + g.alpha_per_load_rad * (1.0 / std::cos(bank) - 1.0) + g.kp_altitude * e +
                       g.ki_altitude * altitude_integral - g.kd_altitude * s.climb_rate_mps() / s.airspeed_mps;
    const double limited = std::clamp(raw, -p.pitch_limit_rad, p.pitch_limit_rad);
    if (limited == raw) altitude_integral += e * dt_s;
    return limited;
  }
  // Airspeed hold -> throttle (eqs. 6.38-6.39).
  double throttle(double airspeed_cmd, const aircraft::AircraftState& s) {
    const double e = airspeed_cmd - s.airspeed_mps;
    const double raw = g.trim.throttle + g.kp_throttle * e + g.ki_throttle * throttle_integral;
    const double limited = std::clamp(raw, 0.0, 1.0);
    if (limited == raw) throttle_integral += e * dt_s;
    return limited;
  }
  // Wings level, altitude and airspeed held: a test replaces the surface of the loop it steps.
  vehicle::ControlSurfaces hold(const aircraft::AircraftState& s, double altitude_cmd, double airspeed_cmd) {
    vehicle::ControlSurfaces u = g.trim;
    u.rudder_rad = rudder(s);
    u.aileron_rad = aileron(0.0, s);
    u.elevator_rad = elevator(pitch_cmd(altitude_cmd, s), s);
    u.throttle = throttle(airspeed_cmd, s);
    return u;
  }
};

}  // namespace mavoid::tuning::testing
