#pragma once
// Mass, geometry, aerodynamic and propulsion parameters of a small fixed-wing airframe, in the
// form of Beard and McLain, "Small Unmanned Aircraft: Theory and Practice" (Princeton, 2012),
// ch. 4 (forces and moments) and appendix E (parameter tables). Angles in radians, SI units.
#include <string>

namespace mavoid::vehicle {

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

  // Propulsion, Beard and McLain eq. 4.18:
  // thrust = 0.5 rho S_prop C_prop ((k_motor delta_t)^2 - Va^2), torque = -k_Tp (k_Omega delta_t)^2.
  double prop_area_m2 = 0.0;
  double c_prop = 0.0;
  double k_motor = 0.0;
  double k_tp = 0.0;
  double k_omega = 0.0;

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
// were Zagi-class flying wings; this is the nearest complete published parameter set. Its
// C_n_beta (+0.00040) is too weak to turn the nose with the flight path in a banked turn
// without a rudder (docs/flight-simulation.md), so it is not the default 6-DOF airframe.
Airframe zagi_airframe();
// The Aerosonde of Beard and McLain appendix E: 2.9 m span, 13.5 kg, with a rudder. The
// default 6-DOF airframe (sim::SimParams, aircraft.airframe in scenario files).
Airframe aerosonde_airframe();

// Empty when every field is finite and in range; otherwise a message naming the first bad
// field and its allowed range.
std::string validate(const Airframe& a);

}  // namespace mavoid::vehicle
