#pragma once
// Mass, geometry, aerodynamic and propulsion parameters of a small fixed-wing airframe, in the
// form of Beard and McLain, "Small Unmanned Aircraft: Theory and Practice" (Princeton, 2012),
// ch. 4 (forces and moments) and appendix E (parameter tables). Angles in radians, SI units.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace mavoid::aircraft {

// How thrust is made.
//   kBeardMcLain: eq. 4.18 of the book, thrust = 0.5 rho S_prop C_prop ((k_motor delta_t)^2 - Va^2).
//   kPropellerPolynomial: a measured propeller and motor. The motor's shaft power is a
//     polynomial in throttle, P(delta_t); the propeller's thrust and power coefficients are
//     polynomials in the advance ratio J = Va / (n D) (n in rev/s, D the diameter):
//     thrust = rho n^2 D^4 C_T(J), power = rho n^3 D^5 C_P(J) (the wind-tunnel form of, e.g.,
//     Brandt and Selig, AIAA 2011-1255). n is where the propeller absorbs the motor's power
//     (quasi-steady: the spin-up of motor and propeller is not modelled).
enum class Propulsion { kBeardMcLain, kPropellerPolynomial };

struct PropellerPolynomial {
  static constexpr std::size_t kMaxCoefficients = 7;
  // The model brackets the propeller's advance ratio by scanning up from J = 0 in these steps,
  // to at most kMaxAdvanceRatio; validate() refuses a C_P whose first zero that scan would miss.
  static constexpr double kAdvanceRatioScanStep = 0.1;
  static constexpr double kMaxAdvanceRatio = 2.0;
  double diameter_m = 0.0;
  // Coefficients in ascending powers (c[0] + c[1] J + c[2] J^2 + ...), zero-padded.
  std::array<double, kMaxCoefficients> c_t{};
  std::array<double, kMaxCoefficients> c_p{};
  std::array<double, kMaxCoefficients> motor_power_w{};  // P(delta_t), W, ascending powers
  double max_speed_rps = 0.0;                            // the motor's speed limit, rev/s

  using Coefficients = std::array<double, kMaxCoefficients>;
  // c[0] + c[1] x + c[2] x^2 + ... (Horner's rule).
  static double evaluate(const Coefficients& c, double x) {
    double y = 0.0;
    for (auto it = c.rbegin(); it != c.rend(); ++it) y = y * x + *it;
    return y;
  }
};

struct Airframe {
  std::string name;
  std::string source;  // where the numbers are published

  // Mass and inertia (body axes).
  double mass_kg = 0.0;
  double jx_kgm2 = 0.0, jy_kgm2 = 0.0, jz_kgm2 = 0.0, jxz_kgm2 = 0.0;

  // Geometry and air.
  double wing_area_m2 = 0.0;       // S
  double wingspan_m = 0.0;         // b
  double chord_m = 0.0;            // c
  double air_density_kgm3 = 0.0;   // rho
  double oswald_efficiency = 0.0;  // e

  Propulsion propulsion = Propulsion::kBeardMcLain;
  // Propulsion, Beard and McLain eq. 4.18 (kBeardMcLain):
  // thrust = 0.5 rho S_prop C_prop ((k_motor delta_t)^2 - Va^2), torque = -k_Tp (k_Omega delta_t)^2.
  double prop_area_m2 = 0.0;
  double c_prop = 0.0;
  double k_motor = 0.0;
  double k_tp = 0.0;
  double k_omega = 0.0;
  // kPropellerPolynomial; its reaction torque P / (2 pi n) rolls the airframe left.
  PropellerPolynomial propeller;

  // Longitudinal coefficients. Lift and drag blend from linear to flat-plate past alpha0 with
  // the sigmoid of rate m_blend (Beard and McLain eqs. 4.9-4.11).
  double c_l0 = 0.0, c_l_alpha = 0.0, c_l_q = 0.0, c_l_delta_e = 0.0;
  double c_d0 = 0.0, c_d_alpha = 0.0, c_d_q = 0.0, c_d_delta_e = 0.0, c_d_p = 0.0;
  double c_m0 = 0.0, c_m_alpha = 0.0, c_m_q = 0.0, c_m_delta_e = 0.0;
  double m_blend = 0.0;       // M
  double alpha0_rad = 0.0;    // alpha_0, stall blending point
  double epsilon = 0.0;       // not used by the model (kept with the published table)

  // Lateral coefficients (C_l is rolling moment, C_n yawing moment, C_Y side force).
  double c_y0 = 0.0, c_y_beta = 0.0, c_y_p = 0.0, c_y_r = 0.0, c_y_delta_a = 0.0, c_y_delta_r = 0.0;
  double c_ell0 = 0.0, c_ell_beta = 0.0, c_ell_p = 0.0, c_ell_r = 0.0, c_ell_delta_a = 0.0,
         c_ell_delta_r = 0.0;
  double c_n0 = 0.0, c_n_beta = 0.0, c_n_p = 0.0, c_n_r = 0.0, c_n_delta_a = 0.0, c_n_delta_r = 0.0;

  // Actuator limits (symmetric, rad) and whether a rudder exists (a flying wing has none).
  double elevator_limit_rad = 0.0;
  double aileron_limit_rad = 0.0;
  double rudder_limit_rad = 0.0;
  bool has_rudder = false;

  // Operating envelope used by validation, trim and the autopilot's defaults.
  double min_airspeed_mps = 0.0;
  double max_airspeed_mps = 0.0;

  [[nodiscard]] double aspect_ratio() const { return wingspan_m * wingspan_m / wing_area_m2; }
};

// The Zagi flying wing of Beard and McLain appendix E (tables E.1 and E.2). Its span is
// 1.42 m (56 in); the paper's aircraft are "wingspans less than 48 inches" (§I), and BYU's
// were Zagi-class flying wings; it is the book's own small airframe. Its
// C_n_beta (+0.00040) is too weak to turn the nose with the flight path in a banked turn
// without a rudder (docs/flight-simulation.md), so it is not the default 6-DOF airframe.
Airframe zagi_airframe();
// The Aerosonde of Beard and McLain appendix E: 2.9 m span, 13.5 kg, with a rudder. The
// default 6-DOF airframe (sim::SimParams, aircraft.airframe in scenario files).
Airframe aerosonde_airframe();
// The Ultra Stick 25e of the University of Minnesota UAV Laboratory: 1.26 m (49.75 in) span,
// 1.79 kg, a conventional tail with rudder, an APC 12x6E propeller on an E-flite Power 25.
// Its aerodynamics are the laboratory's vortex-lattice (AVL) model at 16 m/s, its propulsion
// their wind-tunnel polynomials (airframes/ultrastick25e.yaml gives the derivation).
Airframe ultrastick25e_airframe();

// The built-in airframe of that name (aerosonde, zagi, ultrastick25e), or nothing.
std::optional<Airframe> builtin_airframe(std::string_view name);
// "aerosonde, zagi, ultrastick25e", for messages and help texts.
const char* builtin_airframe_names();

// Thrust along body x and rolling moment of the propulsion at airspeed Va and throttle
// delta_t in [0, 1]; speed_rps is the propeller's speed (kPropellerPolynomial only).
struct PropulsionOutput {
  double thrust_n = 0.0;
  double torque_nm = 0.0;
  double speed_rps = 0.0;
};
PropulsionOutput propulsion_output(const Airframe& a, double airspeed_mps, double throttle);
// Shaft power of the motor at delta_t, W (kPropellerPolynomial), never below zero.
double motor_power_w(const PropellerPolynomial& p, double throttle);

// Empty when every field is finite and in range; otherwise a message naming the first bad
// field and its allowed range.
std::string validate(const Airframe& a);

}  // namespace mavoid::aircraft
