#include "mavoid/aircraft/airframe.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <utility>

namespace mavoid::aircraft {

Airframe zagi_airframe() {
  // Source: R. W. Beard and T. W. McLain, "Small Unmanned Aircraft: Theory and Practice",
  // Princeton University Press, 2012, appendix E, table E.1 (physical parameters) and table
  // E.2 (aerodynamic coefficients) for the Zagi flying wing.
  Airframe a;
  a.name = "zagi";
  a.source = "Beard & McLain, Small Unmanned Aircraft (2012), appendix E, tables E.1 and E.2";

  a.mass_kg = 1.56;
  a.jx_kgm2 = 0.1147;
  a.jy_kgm2 = 0.0576;
  a.jz_kgm2 = 0.1712;
  a.jxz_kgm2 = 0.0015;

  a.wing_area_m2 = 0.2589;
  a.wingspan_m = 1.4224;
  a.chord_m = 0.3302;
  a.air_density_kgm3 = 1.2682;
  a.oswald_efficiency = 0.9;

  a.prop_area_m2 = 0.0314;
  a.c_prop = 1.0;
  a.k_motor = 20.0;
  a.k_tp = 0.0;
  a.k_omega = 0.0;

  a.c_l0 = 0.09167;
  a.c_l_alpha = 3.5016;
  a.c_l_q = 2.8932;
  a.c_l_delta_e = 0.2724;
  a.c_d0 = 0.01631;
  a.c_d_alpha = 0.2108;
  a.c_d_q = 0.0;
  a.c_d_delta_e = 0.3045;
  a.c_d_p = 0.0254;
  a.c_m0 = -0.02338;
  a.c_m_alpha = -0.5675;
  a.c_m_q = -1.3990;
  a.c_m_delta_e = -0.3254;
  a.m_blend = 50.0;
  a.alpha0_rad = 0.4712;
  a.epsilon = 0.1592;

  a.c_y0 = 0.0;
  a.c_y_beta = -0.07359;
  a.c_y_p = 0.0;
  a.c_y_r = 0.0;
  a.c_y_delta_a = 0.0;
  a.c_y_delta_r = 0.0;
  a.c_ell0 = 0.0;
  a.c_ell_beta = -0.02854;
  a.c_ell_p = -0.3209;
  a.c_ell_r = 0.03066;
  a.c_ell_delta_a = 0.1682;
  a.c_ell_delta_r = 0.0;
  a.c_n0 = 0.0;
  // Two independent transcriptions of table E.2 give +0.00040 (the positive, weathercock-
  // stable sign). Either way it is about 600 times smaller than the Aerosonde's 0.25: too weak
  // to turn the nose with the flight path in a banked turn without a rudder
  // (docs/flight-simulation.md).
  a.c_n_beta = 0.00040;
  a.c_n_p = -0.01297;
  a.c_n_r = -0.00434;
  a.c_n_delta_a = -0.00328;
  a.c_n_delta_r = 0.0;

  // The tables give no deflection limits: +-30 deg on the elevons' elevator and aileron
  // channels is our choice (typical of hobby servos on a Zagi). A flying wing has no rudder.
  a.elevator_limit_rad = 30.0 * std::numbers::pi / 180.0;
  a.aileron_limit_rad = 30.0 * std::numbers::pi / 180.0;
  a.rudder_limit_rad = 0.0;
  a.has_rudder = false;

  // Envelope. The 9..25 m/s first asked for cannot be trimmed with these numbers (level
  // flight, our trim): below 10.6 m/s it needs more than 30 deg of up-elevator (C_m_alpha and
  // C_m_delta_e are both small), and above 21.5 m/s more than full throttle, since eq. 4.18's
  // thrust 0.5 rho S_prop C_prop ((k_motor delta_t)^2 - Va^2) vanishes near k_motor = 20 m/s.
  // 12..20 m/s leaves 6 deg of elevator at the low end (trim -23.6 deg) and 9 % throttle at
  // the high end (0.91). Turns of 30 m radius trim across it, but only with 30..45 deg of
  // sideslip (see c_n_beta above), and 50 m ones need more than full throttle at 20 m/s.
  a.min_airspeed_mps = 12.0;
  a.max_airspeed_mps = 20.0;
  return a;
}

Airframe aerosonde_airframe() {
  // Source: Beard and McLain, "Small Unmanned Aircraft" (2012), appendix E, the Aerosonde
  // UAV's physical parameters and aerodynamic coefficients (the airframe of the book's own
  // simulation project).
  Airframe a;
  a.name = "aerosonde";
  a.source = "Beard & McLain, Small Unmanned Aircraft (2012), appendix E (Aerosonde UAV)";
  a.mass_kg = 13.5;
  a.jx_kgm2 = 0.8244;
  a.jy_kgm2 = 1.135;
  a.jz_kgm2 = 1.759;
  a.jxz_kgm2 = 0.1204;
  a.wing_area_m2 = 0.55;
  a.wingspan_m = 2.8956;
  a.chord_m = 0.18994;
  a.air_density_kgm3 = 1.2682;
  a.oswald_efficiency = 0.9;
  a.prop_area_m2 = 0.2027;
  a.c_prop = 1.0;
  a.k_motor = 80.0;
  a.k_tp = 0.0;
  a.k_omega = 0.0;
  a.c_l0 = 0.28;
  a.c_l_alpha = 3.45;
  a.c_l_q = 0.0;
  a.c_l_delta_e = -0.36;
  a.c_d0 = 0.03;
  a.c_d_alpha = 0.30;
  a.c_d_q = 0.0;
  a.c_d_delta_e = 0.0;
  a.c_d_p = 0.0437;
  a.c_m0 = -0.02338;
  a.c_m_alpha = -0.38;
  a.c_m_q = -3.6;
  a.c_m_delta_e = -0.5;
  a.m_blend = 50.0;
  a.alpha0_rad = 0.4712;
  a.epsilon = 0.1592;
  a.c_y0 = 0.0;
  a.c_y_beta = -0.98;
  a.c_y_p = 0.0;
  a.c_y_r = 0.0;
  a.c_y_delta_a = 0.0;
  a.c_y_delta_r = -0.17;
  a.c_ell0 = 0.0;
  a.c_ell_beta = -0.12;
  a.c_ell_p = -0.26;
  a.c_ell_r = 0.14;
  a.c_ell_delta_a = 0.08;
  a.c_ell_delta_r = 0.105;
  a.c_n0 = 0.0;
  a.c_n_beta = 0.25;
  a.c_n_p = 0.022;
  a.c_n_r = -0.35;
  a.c_n_delta_a = 0.06;
  a.c_n_delta_r = -0.032;
  // No limits in the table: +-30 deg on every surface is our choice.
  a.elevator_limit_rad = 30.0 * std::numbers::pi / 180.0;
  a.aileron_limit_rad = 30.0 * std::numbers::pi / 180.0;
  a.rudder_limit_rad = 30.0 * std::numbers::pi / 180.0;
  a.has_rudder = true;
  // Envelope: what our trim can hold in level flight, rounded inward to whole m/s. Below
  // 14.5 m/s no angle of attack short of stall gives the lift (the last trim, at 14.49 m/s,
  // needs alpha = 23.5 deg, where the blending of eq. 4.10 towards the flat plate flattens
  // C_L, with -20.5 deg of elevator); the only equilibria left are post-stall, at alpha above
  // 60 deg and far beyond the elevator limit. Above 75.6 m/s it needs more than full throttle
  // (eq. 4.18's thrust vanishes near k_motor = 80 m/s). 15..75 m/s leaves alpha 20.9 deg and
  // elevator -18.6 deg at the low end and throttle 0.99 at the high end. At 17 m/s it trims at
  // alpha 15.3 deg, elevator -14.3 deg, throttle 0.23; 50 m radius turns trim from 15.5 m/s.
  a.min_airspeed_mps = 15.0;
  a.max_airspeed_mps = 75.0;
  return a;
}

Airframe ultrastick25e_airframe() {
  // Source: University of Minnesota UAV Laboratory, OpenFlight simulation,
  // Simulation/Config/UltraStick25e/ParamDef_UltraStick25e.m (2017): mass, inertia and geometry
  // of their AVL model; stability and control derivatives of the AVL runs (per rad; forces in
  // the stability frame, moments in the body frame, rates as p b / 2Va, q c / 2Va, r b / 2Va,
  // which is the book's form); APC 12x6E propeller and E-flite Power 25 motor polynomials from
  // their wind-tunnel tests of January 2011. The tables are given at 10-40 m/s; this is the
  // 16 m/s row at zero sideslip (trim alpha 6.3 deg, elevator -8.1 deg), the middle of the
  // angles of attack flown here. airframes/ultrastick25e.yaml shows how each number follows.
  Airframe a;
  a.name = "ultrastick25e";
  a.source = "University of Minnesota UAV Laboratory, OpenFlight, ParamDef_UltraStick25e.m (AVL "
             "model at 16 m/s; APC 12x6E / E-flite Power 25 wind-tunnel polynomials, 2011)";
  a.mass_kg = 1.793;
  a.jx_kgm2 = 0.0437912;
  a.jy_kgm2 = 0.08381;
  a.jz_kgm2 = 0.119344;
  a.jxz_kgm2 = -0.000241577;
  a.wing_area_m2 = 0.3093671232;
  a.wingspan_m = 1.26365;
  a.chord_m = 0.2530602;
  // The source gives none; its propeller data were taken at 102.3 kPa and 291.15 K, 1.224 kg/m^3.
  a.air_density_kgm3 = 1.224;
  a.oswald_efficiency = 0.7986;  // AVL's span efficiency at 16 m/s

  a.propulsion = Propulsion::kPropellerPolynomial;
  a.propeller.diameter_m = 0.3048;  // 2 x the 0.1524 m radius
  // C_T(J), C_P(J) and P(delta_t), ascending powers (the source lists them highest first).
  a.propeller.c_t = {0.0604, 0.1089, -0.896, 1.08, -0.4314, 0.0, 0.0};
  a.propeller.c_p = {0.0223, 0.01664, 0.0412, -0.5304, 0.5054, 0.0, 0.0};
  a.propeller.motor_power_w = {-4.39, 70.135, 174.46, 0.0, 0.0, 0.0, 0.0};
  a.propeller.max_speed_rps = 1256.0 / (2.0 * std::numbers::pi);  // 12 000 rpm

  // Longitudinal. C_L0 and C_m0 are the totals at the trim less the derivatives times the trim
  // values (C_m is zero at the trim): C_L0 = 0.3626 - 3.918981 alpha - 0.526720 delta_e.
  a.c_l0 = 0.0032641;
  a.c_l_alpha = 3.918981;
  a.c_l_q = 7.982938;
  a.c_l_delta_e = 0.526720;
  // Drag: C_D = C_Dp + C_L^2 / (pi e AR) with AVL's e and the source's viscous 0.0434. c_d0 and
  // c_d_alpha (used only by the airspeed loop's design, eq. 5.x's a_V1) are the tangent of that
  // polar at the trim alpha.
  a.c_d_p = 0.0434;
  a.c_d0 = 0.028876;
  a.c_d_alpha = 0.264477;
  a.c_d_q = 0.0;
  a.c_d_delta_e = 0.0084798;
  a.c_m0 = 0.0065099;
  a.c_m_alpha = -1.668415;
  a.c_m_q = -10.86837;
  a.c_m_delta_e = -1.261710;
  // Stall: AVL is linear and the source has none. Ours: the book's blending rate, with
  // alpha0 = 0.30 rad (17.2 deg) at the edge of the source's data (its lowest speed, 10 m/s,
  // trims at 0.308 rad), so that the linear model holds wherever the source tabulates it.
  a.m_blend = 50.0;
  a.alpha0_rad = 0.30;
  a.epsilon = 0.0;

  // Lateral. The ailerons are tabulated one at a time (each positive trailing edge down); the
  // book's delta_a is the left aileron down and the right up by as much, so each delta_a
  // derivative is the left one minus the right one.
  a.c_y0 = 0.0;
  a.c_y_beta = -0.114736;
  a.c_y_p = 0.148078;
  a.c_y_r = 0.115283;
  a.c_y_delta_a = 0.00057296;
  a.c_y_delta_r = 0.0998665;
  a.c_ell0 = 0.0;
  a.c_ell_beta = -0.04947;
  a.c_ell_p = -0.392379;
  a.c_ell_r = 0.098639;
  a.c_ell_delta_a = 0.219328;
  a.c_ell_delta_r = 0.00085944;
  a.c_n0 = 0.0;
  a.c_n_beta = 0.060357;
  a.c_n_p = -0.034644;
  a.c_n_r = -0.066558;
  a.c_n_delta_a = 0.0043545;
  a.c_n_delta_r = -0.0525975;

  // The source's actuator limits: +-25 deg on every surface.
  a.elevator_limit_rad = 25.0 * std::numbers::pi / 180.0;
  a.aileron_limit_rad = 25.0 * std::numbers::pi / 180.0;
  a.rudder_limit_rad = 25.0 * std::numbers::pi / 180.0;
  a.has_rudder = true;

  // Envelope: what our trim holds in level flight, with a margin. Level trims exist from 11
  // m/s (alpha 13.8 deg, where the stall blending begins) to 23 m/s (throttle 0.97; 24 m/s
  // needs more than full). 12..22 m/s leaves alpha 11.1 deg and elevator -14.4 deg at the low
  // end and throttle 0.91 at the high end. At 17 m/s it trims at alpha 5.5 deg, elevator
  // -7.0 deg, throttle 0.61; 50 m radius turns (31 deg of bank) trim from 12 to 22 m/s with
  // under 1 deg of rudder.
  a.min_airspeed_mps = 12.0;
  a.max_airspeed_mps = 22.0;
  return a;
}

std::optional<Airframe> builtin_airframe(std::string_view name) {
  if (name == "aerosonde") return aerosonde_airframe();
  if (name == "zagi") return zagi_airframe();
  if (name == "ultrastick25e") return ultrastick25e_airframe();
  return std::nullopt;
}

const char* builtin_airframe_names() { return "aerosonde, zagi, ultrastick25e"; }

namespace {

struct Field {
  const char* name;
  double value;
};

std::string out_of_range(const Airframe& a, const char* field, double value, const char* range) {
  return fmt::format("airframe '{}': {} = {} is out of range (must be {})", a.name, field, value,
                     range);
}

// The propeller polynomial's conditions: what propeller_polynomial in rigid_body.cpp relies on
// to find the propeller's speed (a static thrust and power, and a windmilling point, the
// first zero of C_P, within the advance ratios it searches).
std::string validate_propeller(const Airframe& a) {
  const PropellerPolynomial& p = a.propeller;
  const std::pair<const char*, const PropellerPolynomial::Coefficients*> lists[] = {
      {"propeller.c_t", &p.c_t}, {"propeller.c_p", &p.c_p}, {"propeller.motor_power_w", &p.motor_power_w}};
  for (const auto& [name, c] : lists) {
    for (std::size_t i = 0; i < c->size(); ++i) {
      if (!std::isfinite((*c)[i])) {
        return out_of_range(a, fmt::format("{}[{}]", name, i).c_str(), (*c)[i], "finite");
      }
    }
  }
  if (!(p.diameter_m > 0.0 && std::isfinite(p.diameter_m))) {
    return out_of_range(a, "propeller.diameter_m", p.diameter_m, "> 0");
  }
  if (!(p.max_speed_rps > 0.0 && std::isfinite(p.max_speed_rps))) {
    return out_of_range(a, "propeller.max_speed_rps", p.max_speed_rps, "> 0");
  }
  if (!(p.c_t[0] > 0.0)) {
    return out_of_range(a, "propeller.c_t[0] (static thrust coefficient)", p.c_t[0], "> 0");
  }
  if (!(p.c_p[0] > 0.0)) {
    return out_of_range(a, "propeller.c_p[0] (static power coefficient)", p.c_p[0], "> 0");
  }
  const double full_power = PropellerPolynomial::evaluate(p.motor_power_w, 1.0);
  if (!(full_power > 0.0)) {
    return out_of_range(a, "propeller.motor_power_w (power at full throttle)", full_power, "> 0 W");
  }
  // The first zero of C_P on a fine grid, and the first sample of the model's coarse scan at
  // which C_P is not positive: a dip below zero that the coarse scan steps over would make the
  // model bracket a later root, so the two must fall in the same coarse step.
  constexpr double kMaxJ = PropellerPolynomial::kMaxAdvanceRatio;
  constexpr double kStep = PropellerPolynomial::kAdvanceRatioScanStep;
  double fine_zero = -1.0;
  for (int i = 0; i * 0.001 <= kMaxJ && fine_zero < 0.0; ++i) {
    if (PropellerPolynomial::evaluate(p.c_p, i * 0.001) <= 0.0) fine_zero = i * 0.001;
  }
  if (fine_zero < 0.0) {
    return fmt::format("airframe '{}': propeller.c_p has no zero for advance ratios in (0, {}]: the "
                       "model needs the windmilling point, where the propeller absorbs no power",
                       a.name, kMaxJ);
  }
  double coarse_zero = -1.0;
  for (int i = 1; i * kStep <= kMaxJ + 1e-12 && coarse_zero < 0.0; ++i) {
    if (PropellerPolynomial::evaluate(p.c_p, i * kStep) <= 0.0) coarse_zero = i * kStep;
  }
  if (!(coarse_zero > 0.0 && coarse_zero - fine_zero < kStep + 1e-9)) {
    return fmt::format("airframe '{}': propeller.c_p falls below zero at J = {:.3f} and rises again before "
                       "J = {:.1f}: a dip narrower than the model's advance-ratio scan ({} steps)",
                       a.name, fine_zero, std::ceil(fine_zero / kStep) * kStep, kStep);
  }
  return {};
}

// Ranges a real aircraft of this class has; docs/flight-simulation.md ("Physical ranges")
// gives the source of each. A value outside is a typo or a unit error (c_d0 = 1e300 flew at
// 75 m/s and "finished"), not an aircraft. Signs: the aircraft must be statically stable in
// pitch and yaw and damped in pitch, roll and yaw, which is what the autopilot's loop design
// assumes (Beard and McLain 2012, ch. 5-6; Nelson 1998, ch. 2-3).
struct PhysicalRange {
  const char* name;
  double value;
  double lo, hi;
  bool lo_open, hi_open;
};

std::string validate_physical_ranges(const Airframe& a) {
  const PhysicalRange ranges[] = {
      {"mass_kg", a.mass_kg, 0.0, 1500.0, true, false},
      {"wingspan_m", a.wingspan_m, 0.0, 40.0, true, false},
      {"wing_area_m2", a.wing_area_m2, 0.0, 200.0, true, false},
      {"chord_m", a.chord_m, 0.0, 10.0, true, false},
      {"air_density_kgm3", a.air_density_kgm3, 0.3, 1.6, false, false},
      {"c_l0", a.c_l0, -1.0, 1.5, false, false},
      {"c_l_alpha", a.c_l_alpha, 0.0, 7.2, true, false},
      {"c_d0", a.c_d0, 0.0, 0.5, false, false},
      {"c_d_p", a.c_d_p, 0.0, 0.5, false, false},
      {"c_d_alpha", a.c_d_alpha, 0.0, 5.0, false, false},
      {"c_m_alpha", a.c_m_alpha, -20.0, 0.0, false, true},
      {"c_m_q", a.c_m_q, -200.0, 0.0, false, true},
      {"c_ell_p", a.c_ell_p, -5.0, 0.0, false, true},
      {"c_ell_beta", a.c_ell_beta, -5.0, 0.0, false, false},
      {"c_n_beta", a.c_n_beta, 0.0, 5.0, false, false},
      {"c_n_r", a.c_n_r, -5.0, 0.0, false, true},
      {"max_airspeed_mps", a.max_airspeed_mps, 0.0, 100.0, true, false},
  };
  for (const PhysicalRange& r : ranges) {
    const bool above_lo = r.lo_open ? r.value > r.lo : r.value >= r.lo;
    const bool below_hi = r.hi_open ? r.value < r.hi : r.value <= r.hi;
    if (!(above_lo && below_hi)) {
      return fmt::format("airframe '{}': {} = {} is out of the physical range {}{:g}, {:g}{} (docs/flight-simulation.md, "
                         "\"Physical ranges\")",
                         a.name, r.name, r.value, r.lo_open ? "(" : "[", r.lo, r.hi, r.hi_open ? ")" : "]");
    }
  }
  return {};
}

}  // namespace

std::string validate(const Airframe& a) {
  const Field fields[] = {
      {"mass_kg", a.mass_kg},
      {"jx_kgm2", a.jx_kgm2},
      {"jy_kgm2", a.jy_kgm2},
      {"jz_kgm2", a.jz_kgm2},
      {"jxz_kgm2", a.jxz_kgm2},
      {"wing_area_m2", a.wing_area_m2},
      {"wingspan_m", a.wingspan_m},
      {"chord_m", a.chord_m},
      {"air_density_kgm3", a.air_density_kgm3},
      {"oswald_efficiency", a.oswald_efficiency},
      {"prop_area_m2", a.prop_area_m2},
      {"c_prop", a.c_prop},
      {"k_motor", a.k_motor},
      {"k_tp", a.k_tp},
      {"k_omega", a.k_omega},
      {"c_l0", a.c_l0},
      {"c_l_alpha", a.c_l_alpha},
      {"c_l_q", a.c_l_q},
      {"c_l_delta_e", a.c_l_delta_e},
      {"c_d0", a.c_d0},
      {"c_d_alpha", a.c_d_alpha},
      {"c_d_q", a.c_d_q},
      {"c_d_delta_e", a.c_d_delta_e},
      {"c_d_p", a.c_d_p},
      {"c_m0", a.c_m0},
      {"c_m_alpha", a.c_m_alpha},
      {"c_m_q", a.c_m_q},
      {"c_m_delta_e", a.c_m_delta_e},
      {"m_blend", a.m_blend},
      {"alpha0_rad", a.alpha0_rad},
      {"epsilon", a.epsilon},
      {"c_y0", a.c_y0},
      {"c_y_beta", a.c_y_beta},
      {"c_y_p", a.c_y_p},
      {"c_y_r", a.c_y_r},
      {"c_y_delta_a", a.c_y_delta_a},
      {"c_y_delta_r", a.c_y_delta_r},
      {"c_ell0", a.c_ell0},
      {"c_ell_beta", a.c_ell_beta},
      {"c_ell_p", a.c_ell_p},
      {"c_ell_r", a.c_ell_r},
      {"c_ell_delta_a", a.c_ell_delta_a},
      {"c_ell_delta_r", a.c_ell_delta_r},
      {"c_n0", a.c_n0},
      {"c_n_beta", a.c_n_beta},
      {"c_n_p", a.c_n_p},
      {"c_n_r", a.c_n_r},
      {"c_n_delta_a", a.c_n_delta_a},
      {"c_n_delta_r", a.c_n_delta_r},
      {"elevator_limit_rad", a.elevator_limit_rad},
      {"aileron_limit_rad", a.aileron_limit_rad},
      {"rudder_limit_rad", a.rudder_limit_rad},
      {"min_airspeed_mps", a.min_airspeed_mps},
      {"max_airspeed_mps", a.max_airspeed_mps},
  };
  for (const Field& f : fields) {
    if (!std::isfinite(f.value)) return out_of_range(a, f.name, f.value, "finite");
  }

  const Field positive[] = {
      {"mass_kg", a.mass_kg},           {"jx_kgm2", a.jx_kgm2},
      {"jy_kgm2", a.jy_kgm2},           {"jz_kgm2", a.jz_kgm2},
      {"wing_area_m2", a.wing_area_m2}, {"wingspan_m", a.wingspan_m},
      {"chord_m", a.chord_m},           {"air_density_kgm3", a.air_density_kgm3},
  };
  for (const Field& f : positive) {
    if (!(f.value > 0.0)) return out_of_range(a, f.name, f.value, "> 0");
  }
  if (!(a.oswald_efficiency > 0.0 && a.oswald_efficiency <= 1.0)) {
    return out_of_range(a, "oswald_efficiency", a.oswald_efficiency, "> 0 and <= 1");
  }
  const Field non_negative[] = {
      {"prop_area_m2", a.prop_area_m2},
      {"c_prop", a.c_prop},
      {"k_motor", a.k_motor},
      {"m_blend", a.m_blend},
  };
  for (const Field& f : non_negative) {
    if (!(f.value >= 0.0)) return out_of_range(a, f.name, f.value, ">= 0");
  }
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  if (!(a.alpha0_rad > 0.0 && a.alpha0_rad < kHalfPi)) {
    return out_of_range(a, "alpha0_rad", a.alpha0_rad, "> 0 and < pi/2");
  }
  const Field limits[] = {
      {"elevator_limit_rad", a.elevator_limit_rad},
      {"aileron_limit_rad", a.aileron_limit_rad},
      {"rudder_limit_rad", a.rudder_limit_rad},
  };
  for (const Field& f : limits) {
    if (!(f.value >= 0.0 && f.value <= kHalfPi)) {
      return out_of_range(a, f.name, f.value, "in [0, pi/2]");
    }
  }
  if (!(a.min_airspeed_mps > 0.0)) {
    return out_of_range(a, "min_airspeed_mps", a.min_airspeed_mps, "> 0");
  }
  if (!(a.max_airspeed_mps > a.min_airspeed_mps)) {
    return fmt::format("airframe '{}': max_airspeed_mps = {} is out of range (must be > "
                       "min_airspeed_mps = {})",
                       a.name, a.max_airspeed_mps, a.min_airspeed_mps);
  }
  if (a.propulsion == Propulsion::kPropellerPolynomial) {
    if (std::string bad = validate_propeller(a); !bad.empty()) return bad;
  }
  if (std::string bad = validate_physical_ranges(a); !bad.empty()) return bad;
  const double jxz_sq = a.jxz_kgm2 * a.jxz_kgm2;
  if (!(a.jx_kgm2 * a.jz_kgm2 > jxz_sq)) {
    return fmt::format("airframe '{}': jxz_kgm2 = {} is out of range (must have jxz_kgm2^2 = {} "
                       "< jx_kgm2 * jz_kgm2 = {})",
                       a.name, a.jxz_kgm2, jxz_sq, a.jx_kgm2 * a.jz_kgm2);
  }
  return {};
}

}  // namespace mavoid::aircraft
