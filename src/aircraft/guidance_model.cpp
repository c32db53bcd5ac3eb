#include "mavoid/aircraft/guidance_model.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace mavoid::aircraft {

namespace {
}  // namespace

const char* to_string(ModelKind kind) {
  return kind == ModelKind::kSixDof ? "6dof" : "guidance";
}

std::string validate(const GuidanceParams& p) {
  auto bad = [](const char* field, double v, const char* range) {
    return fmt::format("aircraft.guidance.{} = {} is out of range {}", field, v, range);
  };
  auto positive = [](double v, double hi) { return std::isfinite(v) && v > 0.0 && v <= hi; };
  if (!positive(p.alpha_airspeed_per_s, 100.0)) return bad("alpha_airspeed_per_s", p.alpha_airspeed_per_s, "(0, 100]");
  if (!positive(p.alpha_roll_per_s, 100.0)) return bad("alpha_roll_per_s", p.alpha_roll_per_s, "(0, 100]");
  if (!positive(p.altitude_b_h, 100.0)) return bad("altitude_b_h", p.altitude_b_h, "(0, 100]");
  if (!positive(p.altitude_b_hdot, 100.0)) return bad("altitude_b_hdot", p.altitude_b_hdot, "(0, 100]");
  if (!positive(p.roll_limit_rad, 1.4)) return bad("roll_limit_rad", p.roll_limit_rad, "(0, 1.4]");
  if (!positive(p.max_climb_rate_mps, 50.0)) return bad("max_climb_rate_mps", p.max_climb_rate_mps, "(0, 50]");
  if (!positive(p.max_descent_rate_mps, 50.0)) return bad("max_descent_rate_mps", p.max_descent_rate_mps, "(0, 50]");
  if (!positive(p.min_airspeed_mps, 100.0)) return bad("min_airspeed_mps", p.min_airspeed_mps, "(0, 100]");
  if (!(std::isfinite(p.max_airspeed_mps) && p.max_airspeed_mps > p.min_airspeed_mps && p.max_airspeed_mps <= 200.0))
    return bad("max_airspeed_mps", p.max_airspeed_mps, "(min_airspeed_mps, 200]");
  return {};
}

GuidanceModel::GuidanceModel(const GuidanceParams& params) : p_(params) {}

std::string GuidanceModel::reset(const InitialCondition& ic, const Vec3& wind_ned_mps) {
  if (!(ic.airspeed_mps >= p_.min_airspeed_mps && ic.airspeed_mps <= p_.max_airspeed_mps))
    return fmt::format("airspeed {} m/s is outside the guidance model's range [{}, {}]",
                       ic.airspeed_mps, p_.min_airspeed_mps, p_.max_airspeed_mps);
  north_m_ = ic.position_ned_m.x();
  east_m_ = ic.position_ned_m.y();
  altitude_m_ = -ic.position_ned_m.z();
  airspeed_mps_ = ic.airspeed_mps;
  climb_rate_mps_ = ic.airspeed_mps * std::sin(ic.flight_path_rad);
  roll_rad_ = 0.0;
  roll_rate_radps_ = 0.0;
  // Heading that makes the ground course ic.course_rad in the horizontal wind (wind triangle).
  const Vec2 along = geometry::unit_from_heading(ic.course_rad);
  const Vec2 wind = wind_ned_mps.head<2>();
  const double cross = geometry::cross2(along, wind);  // wind component to the right of course
  const double air_horizontal = ic.airspeed_mps * std::cos(ic.flight_path_rad);
  if (std::abs(cross) >= air_horizontal)
    return fmt::format("the crosswind of {:.1f} m/s is at least the airspeed: no heading holds the course", std::abs(cross));
  heading_rad_ = geometry::wrap_pi(ic.course_rad - std::asin(cross / air_horizontal));
  const double groundspeed = air_horizontal * std::cos(heading_rad_ - ic.course_rad) + along.dot(wind);
  if (groundspeed <= 0.1)
    return fmt::format("a headwind of {:.1f} m/s against {:.1f} m/s of airspeed: the aircraft cannot make way along its course",
                       -along.dot(wind), ic.airspeed_mps);
  state_ = {};
  update_outputs(wind_ned_mps);
  return {};
}

void GuidanceModel::step(const ActuatorCommands& c, const Vec3& wind_ned_mps, double dt_s) {
  // Exact discretisation of the first-order responses (eqs. 5, 6) over the step, then the
  // kinematics (eqs. 2-4) by the midpoint rule; the guidance model is for fast runs, and at
  // 100 Hz the midpoint rule's error is far below the autopilot's tracking error.
  const double roll_cmd = std::clamp(c.roll_cmd_rad, -p_.roll_limit_rad, p_.roll_limit_rad);
  const double airspeed_cmd = std::clamp(c.airspeed_cmd_mps, p_.min_airspeed_mps, p_.max_airspeed_mps);
  const double decay_roll = std::exp(-p_.alpha_roll_per_s * dt_s);
  const double decay_v = std::exp(-p_.alpha_airspeed_per_s * dt_s);
  const double roll_new = roll_cmd + (roll_rad_ - roll_cmd) * decay_roll;
  const double v_new = airspeed_cmd + (airspeed_mps_ - airspeed_cmd) * decay_v;
  const double roll_mid = 0.5 * (roll_rad_ + roll_new);
  const double v_mid = 0.5 * (airspeed_mps_ + v_new);
  const double heading_rate = geometry::kGravityMps2 / v_mid * std::tan(roll_mid);  // eq. 4
  const double heading_mid = heading_rad_ + 0.5 * heading_rate * dt_s;

  // Altitude: h'' = b_hdot (hdot_c - hdot) + b_h (h_c - h), semi-implicit Euler, with the
  // climb rate limited to what the airframe can hold.
  const double hdot_cmd = std::clamp(c.climb_rate_cmd_mps, -p_.max_descent_rate_mps, p_.max_climb_rate_mps);
  const double hddot = p_.altitude_b_hdot * (hdot_cmd - climb_rate_mps_) +
                       p_.altitude_b_h * (c.altitude_cmd_m - altitude_m_);
  const double climb_old = climb_rate_mps_;
  climb_rate_mps_ = std::clamp(climb_rate_mps_ + hddot * dt_s, -p_.max_descent_rate_mps, p_.max_climb_rate_mps);
  climb_rate_mps_ = std::clamp(climb_rate_mps_, -0.95 * v_new, 0.95 * v_new);
  const double climb_mid = 0.5 * (climb_old + climb_rate_mps_);
  const double horizontal_air = std::sqrt(std::max(v_mid * v_mid - climb_mid * climb_mid, 0.0));

  north_m_ += (horizontal_air * std::cos(heading_mid) + wind_ned_mps.x()) * dt_s;  // eq. 2
  east_m_ += (horizontal_air * std::sin(heading_mid) + wind_ned_mps.y()) * dt_s;   // eq. 3
  altitude_m_ += (climb_mid - wind_ned_mps.z()) * dt_s;
  heading_rad_ = geometry::wrap_pi(heading_rad_ + heading_rate * dt_s);
  roll_rate_radps_ = (roll_new - roll_rad_) / dt_s;
  roll_rad_ = roll_new;
  airspeed_mps_ = v_new;
  state_.time_s += dt_s;
  state_.throttle = std::clamp(c.surfaces.throttle, 0.0, 1.0);
  update_outputs(wind_ned_mps);
}

void GuidanceModel::update_outputs(const Vec3& wind_ned_mps) {
  AircraftState& s = state_;
  s.position_ned_m = {north_m_, east_m_, -altitude_m_};
  const double horizontal_air =
      std::sqrt(std::max(airspeed_mps_ * airspeed_mps_ - climb_rate_mps_ * climb_rate_mps_, 0.0));
  s.velocity_ned_mps = {horizontal_air * std::cos(heading_rad_) + wind_ned_mps.x(),
                        horizontal_air * std::sin(heading_rad_) + wind_ned_mps.y(),
                        -climb_rate_mps_ + wind_ned_mps.z()};
  s.roll_rad = roll_rad_;
  s.pitch_rad = std::asin(std::clamp(climb_rate_mps_ / airspeed_mps_, -1.0, 1.0));
  s.yaw_rad = heading_rad_;
  const double heading_rate = geometry::kGravityMps2 / airspeed_mps_ * std::tan(roll_rad_);
  // Body rates of a coordinated turn at this bank (Beard and McLain eq. 3.2 with pitch small).
  s.body_rates_radps = {roll_rate_radps_, heading_rate * std::sin(roll_rad_), heading_rate * std::cos(roll_rad_)};
  s.airspeed_mps = airspeed_mps_;
  s.alpha_rad = 0.0;
  s.beta_rad = 0.0;
  s.wind_ned_mps = wind_ned_mps;
}

}  // namespace mavoid::aircraft
