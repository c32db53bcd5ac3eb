#include "mavoid/tuning/gains.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mavoid::tuning {

namespace {
using aircraft::sustained_bank_rad;
double sign(double v) { return v >= 0.0 ? 1.0 : -1.0; }
}  // namespace

double holdable_bank_rad(const AutopilotParams& p, const Airframe* airframe) {
  if (airframe == nullptr) return p.roll_limit_rad;
  return sustained_bank_rad(*airframe, p.airspeed_mps, airframe->alpha0_rad - p.stall_margin_rad, p.roll_limit_rad);
}

double holdable_turn_radius_m(const AutopilotParams& p, double wind_speed_mps, const Airframe* airframe) {
  const double bank = holdable_bank_rad(p, airframe) - p.turn_bank_reserve_rad;
  if (!(bank >= geometry::kPi / 180.0)) return std::numeric_limits<double>::infinity();
  return flight::turn_radius_needed_m(p.airspeed_mps, wind_speed_mps, bank);
}

// The yaw damper's gain. Nelson, "Flight Stability and Automatic Control" (2nd ed., 1998),
// §5.3, approximates the Dutch roll by sideslip and yaw rate alone: with the dimensional
// derivatives Y_beta, Y_r, N_beta, N_r at speed u0, omega_d^2 = (Y_beta N_r - N_beta Y_r
// + u0 N_beta) / u0 and zeta_d = -(Y_beta + u0 N_r) / (2 omega_d u0). Rudder delta_r = k r adds
// N_delta_r k to N_r; k is what makes zeta_d the minimum asked for (0 when it already is).
namespace {
double yaw_damper_gain(const Airframe& a, double u0, double zeta_min) {
  const double qbar_s = 0.5 * a.air_density_kgm3 * u0 * u0 * a.wing_area_m2;
  const double b = a.wingspan_m;
  const double y_beta = qbar_s * a.c_y_beta / a.mass_kg;
  const double y_r = qbar_s * b * a.c_y_r / (2.0 * a.mass_kg * u0);
  const double n_beta = qbar_s * b * a.c_n_beta / a.jz_kgm2;
  const double n_r = qbar_s * b * b * a.c_n_r / (2.0 * u0 * a.jz_kgm2);
  const double n_delta_r = qbar_s * b * a.c_n_delta_r / a.jz_kgm2;
  auto omega_d_sq = [&](double nr) { return (y_beta * nr - n_beta * y_r + u0 * n_beta) / u0; };
  if (!(omega_d_sq(n_r) > 0.0) || n_delta_r == 0.0) return 0.0;
  if (-(y_beta + u0 * n_r) / (2.0 * std::sqrt(omega_d_sq(n_r)) * u0) >= zeta_min) return 0.0;
  // omega_d moves a little with N_r (through Y_beta N_r): a few fixed-point passes settle it.
  double n_r_needed = n_r;
  for (int i = 0; i < 5; ++i) {
    const double wd_sq = omega_d_sq(n_r_needed);
    if (!(wd_sq > 0.0)) return 0.0;
    n_r_needed = -(2.0 * zeta_min * std::sqrt(wd_sq) * u0 + y_beta) / u0;
  }
  return n_r_needed < n_r ? (n_r_needed - n_r) / n_delta_r : 0.0;
}
}  // namespace

// Successive loop closure, Beard and McLain §6.3-6.4: each outer loop's bandwidth is a
// factor W below the loop inside it; the innermost gains come from the actuator limit and the
// largest error that should just saturate it.
AutopilotGains design_gains(const AutopilotParams& p, const TransferFunctions& tf,
                            const ControlSurfaces& trim, double trim_pitch_rad, const Airframe& a) {
  AutopilotGains g;
  g.trim = trim;
  g.trim_pitch_rad = trim_pitch_rad;
  const double lift_coefficient =
      2.0 * a.mass_kg * geometry::kGravityMps2 / (a.air_density_kgm3 * p.airspeed_mps * p.airspeed_mps * a.wing_area_m2);
  g.alpha_per_load_rad = lift_coefficient / a.c_l_alpha;
  g.aileron_limit_rad = a.aileron_limit_rad;
  g.elevator_limit_rad = a.elevator_limit_rad;
  g.elevator_min_rad = -a.elevator_limit_rad;
  g.elevator_max_rad = a.elevator_limit_rad;
  if (a.c_m_delta_e != 0.0) {
    // The deflection that trims at alpha0 - margin; nose-up is the side opposite C_m_delta_e's sign.
    // Never closer to the trim than kMinNoseUpAuthority: near the bottom of the envelope the
    // trim itself is near the stall, and a pinned elevator is worse than a little margin.
    constexpr double kMinNoseUpAuthority = 2.0 * geometry::kPi / 180.0;
    const double alpha_max = a.alpha0_rad - p.stall_margin_rad;
    const double stall_elevator = -(a.c_m0 + a.c_m_alpha * alpha_max) / a.c_m_delta_e;
    if (a.c_m_delta_e < 0.0) {
      const double stop = std::min(stall_elevator, trim.elevator_rad - kMinNoseUpAuthority);
      g.elevator_min_rad = std::clamp(stop, -a.elevator_limit_rad, a.elevator_limit_rad);
    } else {
      const double stop = std::max(stall_elevator, trim.elevator_rad + kMinNoseUpAuthority);
      g.elevator_max_rad = std::clamp(stop, -a.elevator_limit_rad, a.elevator_limit_rad);
    }
  }
  const double va = p.airspeed_mps;
  // Roll attitude hold (eqs. 6.6-6.8).
  g.kp_roll = a.aileron_limit_rad / p.roll_error_max_rad * sign(tf.a_phi2);
  const double wn_roll = std::sqrt(std::abs(tf.a_phi2) * a.aileron_limit_rad / p.roll_error_max_rad);
  g.kd_roll = (2.0 * p.roll_damping * wn_roll - tf.a_phi1) / tf.a_phi2;
  g.ki_roll = 0.0;
  // Course hold (eqs. 6.12-6.13), designed at groundspeed = airspeed.
  const double wn_course = std::min(wn_roll / p.course_bandwidth_separation, p.course_max_natural_freq_radps);
  g.kp_course = 2.0 * p.course_damping * wn_course * va / geometry::kGravityMps2;
  g.ki_course = wn_course * wn_course * va / geometry::kGravityMps2;
  // Pitch attitude hold (eqs. 6.21-6.24).
  g.kp_pitch = a.elevator_limit_rad / p.pitch_error_max_rad * sign(tf.a_theta3);
  const double wn_pitch = std::sqrt(tf.a_theta2 + a.elevator_limit_rad / p.pitch_error_max_rad * std::abs(tf.a_theta3));
  g.kd_pitch = (2.0 * p.pitch_damping * wn_pitch - tf.a_theta1) / tf.a_theta3;
  g.pitch_dc_gain = g.kp_pitch * tf.a_theta3 / (tf.a_theta2 + g.kp_pitch * tf.a_theta3);
  // Altitude from pitch (eqs. 6.26-6.27).
  const double wn_alt = std::min(wn_pitch / p.altitude_bandwidth_separation, p.altitude_max_natural_freq_radps);
  g.ki_altitude = wn_alt * wn_alt / (g.pitch_dc_gain * va);
  g.kp_altitude = 2.0 * p.altitude_damping * wn_alt / (g.pitch_dc_gain * va);
  g.kd_altitude = p.climb_rate_feedback;
  // Airspeed with throttle (eqs. 6.38-6.39).
  const double wn_v = p.airspeed_natural_freq_radps;
  g.ki_throttle = wn_v * wn_v / tf.a_v2;
  g.kp_throttle = (2.0 * p.airspeed_damping * wn_v - tf.a_v1) / tf.a_v2;
  g.k_yaw_damper = a.has_rudder ? yaw_damper_gain(a, va, p.dutch_roll_damping_min) : 0.0;
  g.rudder_limit_rad = a.has_rudder ? a.rudder_limit_rad : 0.0;
  return g;
}

AutopilotGains design_gains(const AutopilotParams& p, const GuidanceParams& gp) {
  // The guidance model closes roll, airspeed and altitude itself (eqs. 5-6); only the
  // course loop is the autopilot's, placed W_chi below the roll response.
  AutopilotGains g;
  const double wn_course =
      std::min(gp.alpha_roll_per_s / p.course_bandwidth_separation, p.course_max_natural_freq_radps);
  g.kp_course = 2.0 * p.course_damping * wn_course * p.airspeed_mps / geometry::kGravityMps2;
  g.ki_course = wn_course * wn_course * p.airspeed_mps / geometry::kGravityMps2;
  g.trim.throttle = 0.5;
  return g;
}

GainsDesign design_gains_for(const AutopilotParams& p, const Airframe& airframe) {
  GainsDesign out;
  const double airspeed = p.airspeed_mps;
  const aircraft::TrimResult trim = aircraft::compute_trim(airframe, {airspeed, 0.0, 0.0});
  if (!trim.ok) {
    out.error = fmt::format("no trim for airframe '{}' at {} m/s: {}", airframe.name, airspeed, trim.message);
    return out;
  }
  out.trimmed = true;
  const TransferFunctions tf = aircraft::transfer_functions(airframe, trim);
  // The gains divide by the control effectiveness of aileron, elevator and throttle.
  for (const auto& [name, value] : {std::pair{"a_phi2 (roll per aileron)", tf.a_phi2},
                                    std::pair{"a_theta3 (pitch per elevator)", tf.a_theta3},
                                    std::pair{"a_V2 (airspeed per throttle)", tf.a_v2}}) {
    if (!std::isfinite(value) || std::abs(value) < 1e-9) {
      out.error = fmt::format("airframe '{}': {} is {} at trim: the autopilot cannot be designed for it", airframe.name, name,
                              value);
      return out;
    }
  }
  out.gains = design_gains(p, tf, trim.surfaces, trim.pitch_rad, airframe);
  return out;
}

}  // namespace mavoid::tuning
