// The 6-DOF rigid-body model of Beard and McLain, "Small Unmanned Aircraft" (2012), written
// from the book's equations: kinematics and dynamics eqs. 3.14-3.17 with the inertia terms
// Gamma_1..Gamma_8 of eq. 3.13 and the quaternion attitude of appendix B; forces and moments of
// ch. 4 (eqs. 4.9-4.11 for lift and drag, 4.18 or a measured propeller polynomial for the
// thrust); trim by Newton's method on
// the conditions of §5.3; transfer-function coefficients of §5.4.
#include "mavoid/aircraft/rigid_body.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace mavoid::aircraft {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMinAirspeed = 0.1;  // below this the aerodynamic terms are taken as zero

enum : std::size_t { kPn, kPe, kPd, kU, kV, kW, kE0, kE1, kE2, kE3, kP, kQ, kR };

using Mat3 = Eigen::Matrix3d;

// Inertia combinations of eq. 3.13.
struct Gammas {
  double g1, g2, g3, g4, g5, g6, g7, g8;
};

Gammas gammas(const Airframe& a) {
  const double jx = a.jx_kgm2, jy = a.jy_kgm2, jz = a.jz_kgm2, jxz = a.jxz_kgm2;
  const double g = jx * jz - jxz * jxz;
  return {jxz * (jx - jy + jz) / g,
          (jz * (jz - jy) + jxz * jxz) / g,
          jz / g,
          jxz / g,
          (jz - jx) / jy,
          jxz / jy,
          ((jx - jy) * jx + jxz * jxz) / g,
          jx / g};
}

// Rotation from body to NED for the unit quaternion (e0, e1, e2, e3) (appendix B).
Mat3 body_to_ned(const RigidBodyState& x) {
  const double e0 = x[kE0], e1 = x[kE1], e2 = x[kE2], e3 = x[kE3];
  Mat3 r;
  r << e1 * e1 + e0 * e0 - e2 * e2 - e3 * e3, 2.0 * (e1 * e2 - e3 * e0), 2.0 * (e1 * e3 + e2 * e0),
      2.0 * (e1 * e2 + e3 * e0), e2 * e2 + e0 * e0 - e1 * e1 - e3 * e3, 2.0 * (e2 * e3 - e1 * e0),
      2.0 * (e1 * e3 - e2 * e0), 2.0 * (e2 * e3 + e1 * e0), e3 * e3 + e0 * e0 - e1 * e1 - e2 * e2;
  return r;
}

// Quaternion of the 3-2-1 Euler angles (appendix B).
void set_attitude(RigidBodyState& x, double phi, double theta, double psi) {
  const double cp = std::cos(phi / 2.0), sp = std::sin(phi / 2.0);
  const double ct = std::cos(theta / 2.0), st = std::sin(theta / 2.0);
  const double cs = std::cos(psi / 2.0), ss = std::sin(psi / 2.0);
  x[kE0] = cs * ct * cp + ss * st * sp;
  x[kE1] = cs * ct * sp - ss * st * cp;
  x[kE2] = cs * st * cp + ss * ct * sp;
  x[kE3] = ss * ct * cp - cs * st * sp;
}

struct Euler {
  double phi, theta, psi;
};

Euler euler_of(const RigidBodyState& x) {
  const double e0 = x[kE0], e1 = x[kE1], e2 = x[kE2], e3 = x[kE3];
  return {std::atan2(2.0 * (e0 * e1 + e2 * e3), e0 * e0 + e3 * e3 - e1 * e1 - e2 * e2),
          std::asin(std::clamp(2.0 * (e0 * e2 - e1 * e3), -1.0, 1.0)),
          std::atan2(2.0 * (e0 * e3 + e1 * e2), e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3)};
}

Vec3 body_velocity(const RigidBodyState& x) { return {x[kU], x[kV], x[kW]}; }

struct AirData {
  Vec3 air_body;  // velocity relative to the air mass, body axes
  double va, alpha, beta;
};

AirData air_data(const RigidBodyState& x, const Vec3& wind_ned) {
  const Vec3 air = body_velocity(x) - body_to_ned(x).transpose() * wind_ned;
  const double va = air.norm();
  if (va < 1e-12) return {air, va, 0.0, 0.0};
  return {air, va, std::atan2(air.z(), air.x()), std::asin(std::clamp(air.y() / va, -1.0, 1.0))};
}

double logistic(double s) { return 1.0 / (1.0 + std::exp(-s)); }

// sigma(alpha) of eq. 4.10, (1 + e^{-M(a-a0)} + e^{M(a+a0)}) / ((1 + e^{-M(a-a0)})(1 + e^{M(a+a0)})),
// rewritten with logistic functions so that it cannot overflow to inf/inf.
double stall_blend(const Airframe& a, double alpha) {
  const double m = a.m_blend, a0 = a.alpha0_rad;
  const double s1 = logistic(m * (alpha + a0));  // 1 - 1 / (1 + e^{M(a+a0)})
  return 1.0 - s1 + s1 * logistic(m * (alpha - a0));
}

// C_L(alpha), eq. 4.9, with sin(alpha) and cos(alpha) passed in.
double lift_coefficient(const Airframe& a, double alpha, double sa, double ca) {
  const double sigma = stall_blend(a, alpha);
  const double sign = alpha > 0.0 ? 1.0 : (alpha < 0.0 ? -1.0 : 0.0);
  return (1.0 - sigma) * (a.c_l0 + a.c_l_alpha * alpha) + sigma * 2.0 * sign * sa * sa * ca;
}

double drag_coefficient(const Airframe& a, double alpha) {
  const double cl_lin = a.c_l0 + a.c_l_alpha * alpha;
  return a.c_d_p + cl_lin * cl_lin / (kPi * a.oswald_efficiency * a.aspect_ratio());
}

// The variable trim solves for and the propulsion is driven by: delta_t^2 for eq. 4.18, so
// that "would need negative thrust" is a value, not a non-smooth minimum; delta_t itself for
// the propeller polynomial, whose thrust is smooth in it above idle.
double throttle_variable(const Airframe& a, double throttle) {
  return a.propulsion == Propulsion::kBeardMcLain ? throttle * throttle : throttle;
}
double throttle_of_variable(const Airframe& a, double var) {
  return a.propulsion == Propulsion::kBeardMcLain ? std::sqrt(std::max(0.0, var)) : var;
}


// Root of h on [lo, hi] with h(lo) > 0 >= h(hi), by bisection (the functions here are cheap
// and the bracket short; 40 halvings give 1e-12 of the bracket).
template <class F>
double bisect(F h, double lo, double hi) {
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (h(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Upper end of the advance ratios searched (past the data of any small-UAV propeller), and the
// scan's step (validate() checks that C_P's first zero cannot hide between two samples).
constexpr double kMaxAdvanceRatio = PropellerPolynomial::kMaxAdvanceRatio;
constexpr double kAdvanceRatioStep = PropellerPolynomial::kAdvanceRatioScanStep;

// The propeller of a measured motor (Airframe::Propulsion::kPropellerPolynomial). At Va > 0
// the propeller's speed is sought as the advance ratio J at which it absorbs the motor's
// power: rho n^3 D^5 C_P(J) = P with n = Va / (J D), i.e. h(J) = rho Va^3 D^2 C_P(J) - P J^3
// = 0. h(0) > 0, and h < 0 before C_P's first zero (the windmilling point, reached when the
// motor gives no power), so the first sign change scanning up from J = 0 brackets the one
// root on the polynomials' own side of the data.
PropulsionOutput propeller_polynomial(const Airframe& a, double va, double throttle) {
  const PropellerPolynomial& p = a.propeller;
  const double rho = a.air_density_kgm3, d = p.diameter_m;
  const double power = motor_power_w(p, throttle);
  double n = 0.0;
  if (va < 1e-6) {
    const double cp0 = PropellerPolynomial::evaluate(p.c_p, 0.0);
    n = std::cbrt(power / (rho * std::pow(d, 5) * cp0));
  } else {
    const double k = rho * va * va * va * d * d;
    auto h = [&](double j) { return k * PropellerPolynomial::evaluate(p.c_p, j) - power * j * j * j; };
    double lo = 0.0, hi = kAdvanceRatioStep;
    while (hi < kMaxAdvanceRatio && h(hi) > 0.0) {
      lo = hi;
      hi += kAdvanceRatioStep;
    }
    hi = std::min(hi, kMaxAdvanceRatio);
    // Newton's method kept inside the bracket (a step that leaves it is a bisection instead);
    // it runs four times per RK4 step, so it must converge in a few iterations, not forty.
    double j = 0.5 * (lo + hi);
    for (int i = 0; i < 40; ++i) {
      double cp = 0.0, cp_slope = 0.0;  // C_P(j) and dC_P/dJ by Horner's rule
      for (auto it = p.c_p.rbegin(); it != p.c_p.rend(); ++it) {
        cp_slope = cp_slope * j + cp;
        cp = cp * j + *it;
      }
      const double f = k * cp - power * j * j * j;
      (f > 0.0 ? lo : hi) = j;
      const double slope = k * cp_slope - 3.0 * power * j * j;
      const double newton = slope != 0.0 ? j - f / slope : j;
      if (std::abs(newton - j) <= 1e-14 || hi - lo <= 1e-15) {
        j = newton;
        break;
      }
      j = newton > lo && newton < hi ? newton : 0.5 * (lo + hi);
    }
    n = va / (j * d);
  }
  n = std::min(n, p.max_speed_rps);
  PropulsionOutput out;
  out.speed_rps = n;
  if (!(n > 0.0)) return out;
  const double j = va / (n * d);
  const double n2d4 = rho * n * n * d * d * d * d;
  out.thrust_n = n2d4 * PropellerPolynomial::evaluate(p.c_t, j);
  out.torque_nm = -n2d4 * d * PropellerPolynomial::evaluate(p.c_p, j) / (2.0 * kPi);
  return out;
}

PropulsionOutput propulsion_impl(const Airframe& a, double va, double throttle_var) {
  if (a.propulsion == Propulsion::kPropellerPolynomial) {
    return propeller_polynomial(a, va, throttle_var);
  }
  // Eq. 4.18.
  PropulsionOutput out;
  out.thrust_n = 0.5 * a.air_density_kgm3 * a.prop_area_m2 * a.c_prop *
                 (a.k_motor * a.k_motor * throttle_var - va * va);
  out.torque_nm = -a.k_tp * a.k_omega * a.k_omega * throttle_var;
  return out;
}

// Forces and moments with the propulsion driven by throttle_var (throttle_variable above).
ForcesMoments forces_impl(const Airframe& a, const RigidBodyState& x, const ControlSurfaces& u,
                          double throttle_var, const Vec3& wind_ned) {
  ForcesMoments out;
  const double m = a.mass_kg;
  const double e0 = x[kE0], e1 = x[kE1], e2 = x[kE2], e3 = x[kE3];
  Vec3 f{m * geometry::kGravityMps2 * 2.0 * (e1 * e3 - e2 * e0), m * geometry::kGravityMps2 * 2.0 * (e2 * e3 + e1 * e0),
         m * geometry::kGravityMps2 * (e3 * e3 + e0 * e0 - e1 * e1 - e2 * e2)};
  Vec3 mom = Vec3::Zero();

  const AirData ad = air_data(x, wind_ned);
  out.airspeed_mps = ad.va;
  out.alpha_rad = ad.alpha;
  out.beta_rad = ad.beta;
  const double va = ad.va;

  // Propulsion: thrust along body x, torque about it.
  const double rho = a.air_density_kgm3;
  const PropulsionOutput prop = propulsion_impl(a, va, throttle_var);
  f.x() += prop.thrust_n;
  mom.x() += prop.torque_nm;

  if (va >= kMinAirspeed) {
    const double alpha = ad.alpha, beta = ad.beta;
    const double p = x[kP], q = x[kQ], r = x[kR];
    const double qbar_s = 0.5 * rho * va * va * a.wing_area_m2;
    const double c_2va = a.chord_m / (2.0 * va), b_2va = a.wingspan_m / (2.0 * va);
    // cos and sin of alpha = atan2(w_r, u_r) from the components (no trigonometric calls).
    const double uw = std::hypot(ad.air_body.x(), ad.air_body.z());
    const double ca = uw > 0.0 ? ad.air_body.x() / uw : 1.0;
    const double sa = uw > 0.0 ? ad.air_body.z() / uw : 0.0;
    const double lift = qbar_s * (lift_coefficient(a, alpha, sa, ca) + a.c_l_q * c_2va * q +
                                  a.c_l_delta_e * u.elevator_rad);
    const double drag = qbar_s * (drag_coefficient(a, alpha) + a.c_d_q * c_2va * q +
                                  a.c_d_delta_e * u.elevator_rad);
    // Stability axes to body, eq. 4.19: [fx fz] = R(alpha) [-drag -lift].
    f.x() += -ca * drag + sa * lift;
    f.z() += -sa * drag - ca * lift;
    f.y() += qbar_s * (a.c_y0 + a.c_y_beta * beta + a.c_y_p * b_2va * p + a.c_y_r * b_2va * r +
                       a.c_y_delta_a * u.aileron_rad + a.c_y_delta_r * u.rudder_rad);
    mom.x() += qbar_s * a.wingspan_m *
               (a.c_ell0 + a.c_ell_beta * beta + a.c_ell_p * b_2va * p + a.c_ell_r * b_2va * r +
                a.c_ell_delta_a * u.aileron_rad + a.c_ell_delta_r * u.rudder_rad);
    mom.y() += qbar_s * a.chord_m *
               (a.c_m0 + a.c_m_alpha * alpha + a.c_m_q * c_2va * q + a.c_m_delta_e * u.elevator_rad);
    mom.z() += qbar_s * a.wingspan_m *
               (a.c_n0 + a.c_n_beta * beta + a.c_n_p * b_2va * p + a.c_n_r * b_2va * r +
                a.c_n_delta_a * u.aileron_rad + a.c_n_delta_r * u.rudder_rad);
  }
  out.force_body_n = f;
  out.moment_body_nm = mom;
  return out;
}

RigidBodyState derivatives_impl(const Airframe& a, const Gammas& g, const RigidBodyState& x,
                                const ForcesMoments& fm) {
  RigidBodyState d{};
  const double u = x[kU], v = x[kV], w = x[kW];
  const double p = x[kP], q = x[kQ], r = x[kR];
  const double e0 = x[kE0], e1 = x[kE1], e2 = x[kE2], e3 = x[kE3];

  // Position, eq. 3.14 (body velocity rotated to NED).
  const Vec3 pos_dot = body_to_ned(x) * body_velocity(x);
  d[kPn] = pos_dot.x();
  d[kPe] = pos_dot.y();
  d[kPd] = pos_dot.z();

  // Velocity, eq. 3.15.
  const Vec3& f = fm.force_body_n;
  d[kU] = r * v - q * w + f.x() / a.mass_kg;
  d[kV] = p * w - r * u + f.y() / a.mass_kg;
  d[kW] = q * u - p * v + f.z() / a.mass_kg;

  // Attitude, quaternion form of eq. 3.16 (appendix B).
  d[kE0] = 0.5 * (-p * e1 - q * e2 - r * e3);
  d[kE1] = 0.5 * (p * e0 + r * e2 - q * e3);
  d[kE2] = 0.5 * (q * e0 - r * e1 + p * e3);
  d[kE3] = 0.5 * (r * e0 + q * e1 - p * e2);

  // Rates, eq. 3.17.
  const Vec3& m = fm.moment_body_nm;
  d[kP] = g.g1 * p * q - g.g2 * q * r + g.g3 * m.x() + g.g4 * m.z();
  d[kQ] = g.g5 * p * r - g.g6 * (p * p - r * r) + m.y() / a.jy_kgm2;
  d[kR] = g.g7 * p * q - g.g1 * q * r + g.g4 * m.x() + g.g8 * m.z();
  return d;
}

ControlSurfaces clamped(const Airframe& a, const ControlSurfaces& in) {
  auto limit = [](double value, double lim) {
    return std::isfinite(value) ? std::clamp(value, -lim, lim) : 0.0;
  };
  ControlSurfaces out;
  out.elevator_rad = limit(in.elevator_rad, a.elevator_limit_rad);
  out.aileron_rad = limit(in.aileron_rad, a.aileron_limit_rad);
  out.rudder_rad = a.has_rudder ? limit(in.rudder_rad, a.rudder_limit_rad) : 0.0;
  out.throttle = std::isfinite(in.throttle) ? std::clamp(in.throttle, 0.0, 1.0) : 0.0;
  return out;
}

// ---------------------------------------------------------------------------------------------
// Trim (§5.3). Unknowns z = (alpha, beta or delta_r, phi, delta_e, delta_a, delta_t^2):
// without a rudder the sideslip is free and set by the yaw-moment balance; with one, beta = 0
// and delta_r is solved for instead. Given z, the state follows: body air velocity from
// (Va, alpha, beta); theta from the requirement that the climb rate be Va sin(gamma); body
// rates from the turn rate Va cos(gamma) / R with phi_dot = theta_dot = 0. The residual is
// (u_dot, v_dot, w_dot, p_dot, q_dot, r_dot), zero in trim; psi_dot and h_dot hold by
// construction.

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

struct TrimProblem {
  const Airframe& a;
  Gammas g;
  double va, gamma, turn_rate;

  struct Point {
    RigidBodyState x{};
    ControlSurfaces u;
    double throttle_var = 0.0, alpha = 0.0, beta = 0.0, phi = 0.0, theta = 0.0;
    bool valid = false;
  };

  [[nodiscard]] Point build(const Vec6& z) const {
    Point pt;
    pt.alpha = z[0];
    pt.beta = a.has_rudder ? 0.0 : z[1];
    pt.phi = z[2];
    pt.u.elevator_rad = z[3];
    pt.u.aileron_rad = z[4];
    pt.u.rudder_rad = a.has_rudder ? z[1] : 0.0;
    pt.throttle_var = z[5];
    pt.u.throttle = throttle_of_variable(a, z[5]);

    const double u = va * std::cos(pt.alpha) * std::cos(pt.beta);
    const double v = va * std::sin(pt.beta);
    const double w = va * std::sin(pt.alpha) * std::cos(pt.beta);
    // Climb rate u sin(theta) - (v sin(phi) + w cos(phi)) cos(theta) = Va sin(gamma).
    const double bb = v * std::sin(pt.phi) + w * std::cos(pt.phi);
    const double rr = std::hypot(u, bb);
    const double s = va * std::sin(gamma) / rr;
    if (!(std::abs(s) <= 1.0)) return pt;
    pt.theta = std::atan2(bb, u) + std::asin(s);

    RigidBodyState& x = pt.x;
    x[kU] = u;
    x[kV] = v;
    x[kW] = w;
    set_attitude(x, pt.phi, pt.theta, 0.0);
    x[kP] = -turn_rate * std::sin(pt.theta);
    x[kQ] = turn_rate * std::sin(pt.phi) * std::cos(pt.theta);
    x[kR] = turn_rate * std::cos(pt.phi) * std::cos(pt.theta);
    pt.valid = true;
    return pt;
  }

  [[nodiscard]] Vec6 residual(const Vec6& z) const {
    const Point pt = build(z);
    if (!pt.valid) return Vec6::Constant(std::numeric_limits<double>::quiet_NaN());
    const ForcesMoments fm = forces_impl(a, pt.x, pt.u, pt.throttle_var, Vec3::Zero());
    const RigidBodyState d = derivatives_impl(a, g, pt.x, fm);
    Vec6 f;
    f << d[kU], d[kV], d[kW], d[kP], d[kQ], d[kR];
    return f;
  }
};

double norm_or_inf(const Vec6& f) {
  const double n = f.norm();
  return std::isfinite(n) ? n : std::numeric_limits<double>::infinity();
}

}  // namespace

ForcesMoments forces_moments(const Airframe& a, const RigidBodyState& x, const ControlSurfaces& u,
                             const Vec3& wind_ned_mps) {
  return forces_impl(a, x, u, throttle_variable(a, u.throttle), wind_ned_mps);
}

double motor_power_w(const PropellerPolynomial& p, double throttle) {
  // Below zero throttle the motor is off, whatever the polynomial does out there.
  return std::max(0.0, PropellerPolynomial::evaluate(p.motor_power_w, std::max(0.0, throttle)));
}

PropulsionOutput propulsion_output(const Airframe& a, double airspeed_mps, double throttle) {
  return propulsion_impl(a, airspeed_mps, throttle_variable(a, throttle));
}

RigidBodyState derivatives(const Airframe& a, const RigidBodyState& x, const ControlSurfaces& u,
                           const Vec3& wind_ned_mps) {
  return derivatives_impl(a, gammas(a), x, forces_moments(a, x, u, wind_ned_mps));
}

TrimResult compute_trim(const Airframe& a, const TrimRequest& request) {
  TrimResult result;
  const double va = request.airspeed_mps, gamma = request.flight_path_rad;
  const double radius = request.turn_radius_m;
  const bool straight = radius == 0.0 || std::isinf(radius);
  const std::string what =
      straight ? fmt::format("trim at Va = {:.2f} m/s, gamma = {:.2f} deg, straight", va, geometry::rad_to_deg(gamma))
               : fmt::format("trim at Va = {:.2f} m/s, gamma = {:.2f} deg, R = {:.1f} m", va,
                             geometry::rad_to_deg(gamma), radius);
  if (std::string bad = validate(a); !bad.empty()) {
    result.message = what + ": " + bad;
    return result;
  }
  if (!(std::isfinite(va) && va >= 1.0)) {
    result.message = what + ": airspeed must be finite and at least 1 m/s";
    return result;
  }
  if (!(std::abs(gamma) < kPi / 2.0)) {
    result.message = what + ": flight-path angle must be within (-90, 90) deg";
    return result;
  }
  if (std::isnan(radius)) {
    result.message = what + ": turn radius is NaN";
    return result;
  }

  const TrimProblem prob{a, gammas(a), va, gamma, straight ? 0.0 : va * std::cos(gamma) / radius};

  // Initial guess: bank for a coordinated turn, alpha and delta_e from the linear lift and
  // pitch-moment balance at the load factor of that bank, delta_t^2 from thrust = drag + weight
  // component.
  const double phi0 = straight ? 0.0 : std::atan(va * va * std::cos(gamma) / (geometry::kGravityMps2 * radius));
  const double qbar_s = 0.5 * a.air_density_kgm3 * va * va * a.wing_area_m2;
  const double cl_req = a.mass_kg * geometry::kGravityMps2 * std::cos(gamma) / (std::cos(phi0) * qbar_s);
  Eigen::Matrix2d lin;
  lin << a.c_l_alpha, a.c_l_delta_e, a.c_m_alpha, a.c_m_delta_e;
  Eigen::Vector2d ae{0.0, 0.0};
  if (std::abs(lin.determinant()) > 1e-9) {
    ae = lin.partialPivLu().solve(Eigen::Vector2d{cl_req - a.c_l0, -a.c_m0});
  } else if (a.c_l_alpha > 0.0) {
    ae[0] = (cl_req - a.c_l0) / a.c_l_alpha;
  }
  ae[0] = std::clamp(ae[0], -0.3, 0.3);
  ae[1] = std::clamp(ae[1], -a.elevator_limit_rad, a.elevator_limit_rad);
  const double drag0 = qbar_s * (drag_coefficient(a, ae[0]) + a.c_d_delta_e * ae[1]) +
                       a.mass_kg * geometry::kGravityMps2 * std::sin(gamma);
  double t0 = 0.0;
  if (a.propulsion == Propulsion::kBeardMcLain) {
    const double prop = 0.5 * a.air_density_kgm3 * a.prop_area_m2 * a.c_prop;
    if (prop > 0.0 && a.k_motor > 0.0) t0 = (va * va + drag0 / prop) / (a.k_motor * a.k_motor);
  } else {
    // Thrust rises with throttle: bisect [0, 1] for thrust = drag (1 if even full is short).
    t0 = bisect([&](double t) { return drag0 - propeller_polynomial(a, va, t).thrust_n; }, 0.0, 1.0);
  }

  Vec6 z;
  z << ae[0], 0.0, phi0, ae[1], 0.0, t0;
  Vec6 f = prob.residual(z);
  double fn = norm_or_inf(f);
  for (int iter = 0; iter < 60 && fn > 1e-13; ++iter) {
    Mat6 jac;
    for (int i = 0; i < 6; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(z[i]));
      Vec6 zp = z, zm = z;
      zp[i] += h;
      zm[i] -= h;
      jac.col(i) = (prob.residual(zp) - prob.residual(zm)) / (2.0 * h);
    }
    if (!jac.allFinite()) break;
    const Vec6 dz = jac.completeOrthogonalDecomposition().solve(-f);
    if (!dz.allFinite()) break;
    // Backtracking: halve the step until the residual drops.
    double lambda = 1.0;
    bool accepted = false;
    while (lambda > 1e-4) {
      const Vec6 zt = z + lambda * dz;
      const Vec6 ft = prob.residual(zt);
      const double ftn = norm_or_inf(ft);
      if (ftn < fn) {
        z = zt;
        f = ft;
        fn = ftn;
        accepted = true;
        break;
      }
      lambda *= 0.5;
    }
    if (!accepted) break;
  }

  const TrimProblem::Point pt = prob.build(z);
  result.residual = fn;
  result.alpha_rad = pt.alpha;
  result.beta_rad = pt.beta;
  result.roll_rad = pt.phi;
  result.pitch_rad = pt.theta;
  result.surfaces = pt.u;
  result.state = pt.x;

  std::string why;
  auto add = [&why](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
  const bool idle = a.propulsion == Propulsion::kPropellerPolynomial &&
                    !(motor_power_w(a.propeller, pt.throttle_var) > 0.0);
  if ((!pt.valid || !(fn <= 1e-8)) && idle) {
    // Below idle the throttle moves nothing, so Newton's method stalls there: the descent asks
    // for less thrust than the windmilling propeller's.
    add(fmt::format("needs less thrust than the idling propeller gives (Newton's method stopped at "
                    "throttle {:.3f}, residual {:.3g})",
                    pt.throttle_var, fn));
  } else if (!pt.valid || !(fn <= 1e-8)) {
    // Typically no equilibrium exists: the lift needed is beyond the C_L(alpha) maximum.
    add(fmt::format("Newton's method did not converge (residual {:.3g}, last iterate alpha = "
                    "{:.1f} deg, elevator {:.1f} deg, stall alpha0 = {:.1f} deg)",
                    fn, geometry::rad_to_deg(pt.alpha), geometry::rad_to_deg(pt.u.elevator_rad), geometry::rad_to_deg(a.alpha0_rad)));
  } else {
    if (!(std::abs(pt.alpha) < a.alpha0_rad)) {
      add(fmt::format("angle of attack {:.1f} deg is beyond stall (alpha0 = {:.1f} deg)",
                      geometry::rad_to_deg(pt.alpha), geometry::rad_to_deg(a.alpha0_rad)));
    }
    if (idle) {
      add(fmt::format("needs less thrust than the idling propeller gives (throttle {:.3f})", pt.throttle_var));
    } else if (pt.throttle_var < 0.0) {
      add(fmt::format("needs negative thrust (delta_t^2 = {:.3g})", pt.throttle_var));
    } else if (pt.u.throttle > 1.0) {
      add(fmt::format("needs throttle {:.3f} > 1", pt.u.throttle));
    }
    if (std::abs(pt.u.elevator_rad) > a.elevator_limit_rad) {
      add(fmt::format("elevator {:.1f} deg is beyond the +-{:.1f} deg limit",
                      geometry::rad_to_deg(pt.u.elevator_rad), geometry::rad_to_deg(a.elevator_limit_rad)));
    }
    if (std::abs(pt.u.aileron_rad) > a.aileron_limit_rad) {
      add(fmt::format("aileron {:.1f} deg is beyond the +-{:.1f} deg limit", geometry::rad_to_deg(pt.u.aileron_rad),
                      geometry::rad_to_deg(a.aileron_limit_rad)));
    }
    if (a.has_rudder && std::abs(pt.u.rudder_rad) > a.rudder_limit_rad) {
      add(fmt::format("rudder {:.1f} deg is beyond the +-{:.1f} deg limit", geometry::rad_to_deg(pt.u.rudder_rad),
                      geometry::rad_to_deg(a.rudder_limit_rad)));
    }
  }
  if (why.empty()) {
    result.ok = true;
  } else {
    result.message = what + ": " + why;
  }
  return result;
}

ClimbEnvelope climb_envelope(const Airframe& a, double airspeed_mps, double max_pitch_rad) {
  ClimbEnvelope out;
  const auto trims = [&](double gamma_rad) {
    const TrimResult t = compute_trim(a, {airspeed_mps, gamma_rad, 0.0});
    return t.ok && std::abs(t.pitch_rad) <= max_pitch_rad;
  };
  if (const TrimResult level = compute_trim(a, {airspeed_mps, 0.0, 0.0}); !level.ok) {
    out.why = level.message;
    return out;
  }
  // The trims that exist form one interval of flight-path angles round level flight.
  const auto edge = [&](double sign) {
    double lo = 0.0, hi = sign * 80.0 * std::numbers::pi / 180.0;
    if (trims(hi)) return std::abs(hi);
    while (std::abs(hi - lo) > 0.05 * std::numbers::pi / 180.0) {
      const double mid = 0.5 * (lo + hi);
      (trims(mid) ? lo : hi) = mid;
    }
    return std::abs(lo);
  };
  out.max_climb_rad = edge(1.0);
  out.max_descent_rad = edge(-1.0);
  return out;
}

double sustained_bank_rad(const Airframe& a, double airspeed_mps, double alpha_max_rad, double max_bank_rad) {
  const auto holds = [&](double bank_rad) {
    const double radius = bank_rad > 0.0 ? airspeed_mps * airspeed_mps / (geometry::kGravityMps2 * std::tan(bank_rad)) : 0.0;
    const TrimResult t = compute_trim(a, {airspeed_mps, 0.0, radius});
    return t.ok && t.alpha_rad <= alpha_max_rad;
  };
  if (!holds(0.0)) return 0.0;
  if (holds(max_bank_rad)) return max_bank_rad;
  double lo = 0.0, hi = max_bank_rad;  // the trims that exist form one interval of banks from level
  while (hi - lo > 0.05 * std::numbers::pi / 180.0) {
    const double mid = 0.5 * (lo + hi);
    (holds(mid) ? lo : hi) = mid;
  }
  return lo;
}

TransferFunctions transfer_functions(const Airframe& a, const TrimResult& trim) {
  TransferFunctions tf;
  const RigidBodyState& x = trim.state;
  const double va = std::sqrt(x[kU] * x[kU] + x[kV] * x[kV] + x[kW] * x[kW]);  // still air
  tf.airspeed_mps = va;
  if (!(va > 0.0)) return tf;
  const Gammas g = gammas(a);
  const double rho = a.air_density_kgm3, s = a.wing_area_m2, b = a.wingspan_m, c = a.chord_m;
  const double c_p_p = g.g3 * a.c_ell_p + g.g4 * a.c_n_p;
  const double c_p_delta_a = g.g3 * a.c_ell_delta_a + g.g4 * a.c_n_delta_a;
  tf.a_phi1 = -0.5 * rho * va * va * s * b * c_p_p * b / (2.0 * va);
  tf.a_phi2 = 0.5 * rho * va * va * s * b * c_p_delta_a;
  tf.a_theta1 = -rho * va * va * c * s * a.c_m_q * c / (2.0 * a.jy_kgm2 * 2.0 * va);
  tf.a_theta2 = -rho * va * va * c * s * a.c_m_alpha / (2.0 * a.jy_kgm2);
  tf.a_theta3 = rho * va * va * c * s * a.c_m_delta_e / (2.0 * a.jy_kgm2);
  const double de = trim.surfaces.elevator_rad, dt = trim.surfaces.throttle;
  // dT/dVa and dT/d(delta_t): in closed form for eq. 4.18 (as in the book), by central
  // differences for the propeller polynomial.
  double thrust_va_slope = 0.0, thrust_throttle_slope = 0.0;
  if (a.propulsion == Propulsion::kBeardMcLain) {
    thrust_va_slope = -rho * a.prop_area_m2 * a.c_prop * va;
    thrust_throttle_slope = rho * a.prop_area_m2 * a.c_prop * a.k_motor * a.k_motor * dt;
  } else {
    constexpr double kDv = 0.01, kDt = 1e-4;
    thrust_va_slope = (propeller_polynomial(a, va + kDv, dt).thrust_n -
                       propeller_polynomial(a, va - kDv, dt).thrust_n) / (2.0 * kDv);
    thrust_throttle_slope = (propeller_polynomial(a, va, dt + kDt).thrust_n -
                             propeller_polynomial(a, va, dt - kDt).thrust_n) / (2.0 * kDt);
  }
  tf.a_v1 = rho * va * s / a.mass_kg *
                (a.c_d0 + a.c_d_alpha * trim.alpha_rad + a.c_d_delta_e * de) -
            thrust_va_slope / a.mass_kg;
  tf.a_v2 = thrust_throttle_slope / a.mass_kg;
  tf.a_v3 = geometry::kGravityMps2 * std::cos(trim.pitch_rad - trim.alpha_rad);
  return tf;
}

// ---------------------------------------------------------------------------------------------

RigidBodyModel::RigidBodyModel(Airframe airframe) : airframe_(std::move(airframe)) {
  x_[kE0] = 1.0;
  update_outputs(applied_, Vec3::Zero());
}

std::string RigidBodyModel::reset(const InitialCondition& ic, const Vec3& wind_ned_mps) {
  if (std::string bad = validate(airframe_); !bad.empty()) return bad;
  if (!ic.position_ned_m.allFinite() || !std::isfinite(ic.course_rad) || !wind_ned_mps.allFinite()) {
    return "initial condition or wind is not finite";
  }
  TrimResult trim = compute_trim(
      airframe_, {ic.airspeed_mps, ic.flight_path_rad, std::numeric_limits<double>::infinity()});
  if (!trim.ok) return trim.message;

  // Wind triangle. The trimmed air-relative velocity, rotated by heading psi, plus the wind
  // must point along the course chi. At psi = 0 its horizontal part has length vh and
  // direction delta (0 unless the trim has sideslip or bank); the air-relative course is then
  // chi_a = psi + delta, and the crosswind w_perp must be cancelled: vh sin(chi_a - chi) = -w_perp.
  const Vec3 air_ned0 = body_to_ned(trim.state) * body_velocity(trim.state);
  const double vh = std::hypot(air_ned0.x(), air_ned0.y());
  const double delta = std::atan2(air_ned0.y(), air_ned0.x());
  const double chi = ic.course_rad;
  const double w_par = wind_ned_mps.x() * std::cos(chi) + wind_ned_mps.y() * std::sin(chi);
  const double w_perp = -wind_ned_mps.x() * std::sin(chi) + wind_ned_mps.y() * std::cos(chi);
  if (!(std::abs(w_perp) < vh)) {
    return fmt::format("crosswind {:.2f} m/s is at least the horizontal airspeed {:.2f} m/s: course "
                       "{:.1f} deg cannot be held",
                       std::abs(w_perp), vh, geometry::rad_to_deg(chi));
  }
  const double crab = std::asin(-w_perp / vh);
  const double ground_speed = vh * std::cos(crab) + w_par;
  if (!(ground_speed > 0.1)) {
    return fmt::format("wind of {:.2f} m/s against course {:.1f} deg leaves a ground speed of "
                       "{:.2f} m/s: the course cannot be flown",
                       -w_par, geometry::rad_to_deg(chi), ground_speed);
  }
  const double psi = geometry::wrap_pi(chi + crab - delta);

  RigidBodyState x = trim.state;
  set_attitude(x, trim.roll_rad, trim.pitch_rad, psi);
  // u, v, w are ground velocity in body axes: the trimmed air-relative velocity plus the wind.
  const Vec3 ground_body = body_velocity(trim.state) + body_to_ned(x).transpose() * wind_ned_mps;
  x[kU] = ground_body.x();
  x[kV] = ground_body.y();
  x[kW] = ground_body.z();
  x[kPn] = ic.position_ned_m.x();
  x[kPe] = ic.position_ned_m.y();
  x[kPd] = ic.position_ned_m.z();

  x_ = x;
  trim_ = std::move(trim);
  applied_ = trim_.surfaces;
  state_ = AircraftState{};
  update_outputs(applied_, wind_ned_mps);
  return {};
}

void RigidBodyModel::step(const ActuatorCommands& commands, const Vec3& wind_ned_mps, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const ControlSurfaces u = clamped(airframe_, commands.surfaces);
  const Vec3 wind = wind_ned_mps.allFinite() ? wind_ned_mps : Vec3::Zero();
  const Gammas g = gammas(airframe_);
  const double throttle_var = throttle_variable(airframe_, u.throttle);
  auto f = [&](const RigidBodyState& x) {
    return derivatives_impl(airframe_, g, x, forces_impl(airframe_, x, u, throttle_var, wind));
  };
  auto add = [](const RigidBodyState& x, const RigidBodyState& k, double h) {
    RigidBodyState y;
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = x[i] + h * k[i];
    return y;
  };
  const RigidBodyState k1 = f(x_);
  const RigidBodyState k2 = f(add(x_, k1, dt_s / 2.0));
  const RigidBodyState k3 = f(add(x_, k2, dt_s / 2.0));
  const RigidBodyState k4 = f(add(x_, k3, dt_s));
  for (std::size_t i = 0; i < x_.size(); ++i) {
    x_[i] += dt_s / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  const double qn =
      std::sqrt(x_[kE0] * x_[kE0] + x_[kE1] * x_[kE1] + x_[kE2] * x_[kE2] + x_[kE3] * x_[kE3]);
  for (std::size_t i = kE0; i <= kE3; ++i) x_[i] /= qn;

  applied_ = u;
  state_.time_s += dt_s;
  update_outputs(u, wind);
}

void RigidBodyModel::set_raw_state(const RigidBodyState& x, const Vec3& wind_ned_mps) {
  x_ = x;
  update_outputs(applied_, wind_ned_mps);
}

void RigidBodyModel::update_outputs(const ControlSurfaces& u, const Vec3& wind_ned_mps) {
  const Euler e = euler_of(x_);
  const AirData ad = air_data(x_, wind_ned_mps);
  state_.position_ned_m = {x_[kPn], x_[kPe], x_[kPd]};
  state_.velocity_ned_mps = body_to_ned(x_) * body_velocity(x_);
  state_.roll_rad = e.phi;
  state_.pitch_rad = e.theta;
  state_.yaw_rad = e.psi;
  state_.body_rates_radps = {x_[kP], x_[kQ], x_[kR]};
  state_.airspeed_mps = ad.va;
  state_.alpha_rad = ad.alpha;
  state_.beta_rad = ad.beta;
  state_.wind_ned_mps = wind_ned_mps;
  state_.throttle = u.throttle;
}

}  // namespace mavoid::aircraft
