// Tests of the 6-DOF rigid-body model, its trim and its airframe (Beard and McLain 2012).
#include "mavoid/aircraft/rigid_body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace mavoid::aircraft {
namespace {

constexpr double kG = 9.81;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDt = 0.01;

// Indices into RigidBodyState.
constexpr std::size_t kU = 3, kV = 4, kW = 5, kE0 = 6, kE1 = 7, kP = 10, kQ = 11, kR = 12;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

RigidBodyState at_rest_level() {
  RigidBodyState x{};
  x[kE0] = 1.0;
  return x;
}

// A copy of the airframe with no aerodynamic or propeller moments: torque-free rotation.
Airframe torque_free(Airframe a) {
  a.c_ell0 = a.c_ell_beta = a.c_ell_p = a.c_ell_r = a.c_ell_delta_a = a.c_ell_delta_r = 0.0;
  a.c_m0 = a.c_m_alpha = a.c_m_q = a.c_m_delta_e = 0.0;
  a.c_n0 = a.c_n_beta = a.c_n_p = a.c_n_r = a.c_n_delta_a = a.c_n_delta_r = 0.0;
  a.k_tp = 0.0;
  return a;
}

Eigen::Matrix3d inertia(const Airframe& a) {
  Eigen::Matrix3d j;
  j << a.jx_kgm2, 0.0, -a.jxz_kgm2, 0.0, a.jy_kgm2, 0.0, -a.jxz_kgm2, 0.0, a.jz_kgm2;
  return j;
}

Eigen::Matrix3d body_to_ned(const RigidBodyState& x) {
  const Eigen::Quaterniond q(x[kE0], x[kE1], x[kE1 + 1], x[kE1 + 2]);
  return q.normalized().toRotationMatrix();
}

ActuatorCommands hold(const ControlSurfaces& s) {
  ActuatorCommands c;
  c.surfaces = s;
  return c;
}

InitialCondition ic_at(double va, double gamma = 0.0, double course = 0.0) {
  InitialCondition ic;
  ic.position_ned_m = Vec3(0.0, 0.0, -100.0);
  ic.airspeed_mps = va;
  ic.flight_path_rad = gamma;
  ic.course_rad = course;
  return ic;
}

// Holds trim surfaces for 10 s from a reset into level flight at va, and checks that
// airspeed, altitude and attitude stay put and the aircraft covers 10 va metres.
void expect_level_trim_holds(const Airframe& a, double va) {
  const TrimResult t = compute_trim(a, {va, 0.0, kInf});
  ASSERT_TRUE(t.ok) << t.message;
  RigidBodyModel model(a);
  ASSERT_EQ(model.reset(ic_at(va), Vec3::Zero()), "");
  const AircraftState s0 = model.state();
  EXPECT_NEAR(s0.airspeed_mps, va, 1e-9);
  EXPECT_NEAR(s0.throttle, t.surfaces.throttle, 1e-12);
  for (int i = 0; i < 1000; ++i) {
    model.step(hold(model.trim_surfaces()), Vec3::Zero(), kDt);
    const AircraftState& s = model.state();
    ASSERT_NEAR(s.airspeed_mps, va, 0.05);
    ASSERT_NEAR(s.altitude_m(), 100.0, 0.5);
    ASSERT_NEAR(s.roll_rad, 0.0, 1e-4);
    ASSERT_NEAR(s.pitch_rad, s0.pitch_rad, 1e-4);
    ASSERT_NEAR(s.yaw_rad, 0.0, 1e-4);
  }
  EXPECT_NEAR(model.state().time_s, 10.0, 1e-9);
  EXPECT_NEAR(model.state().position_ned_m.x(), 10.0 * va, 0.1);
}

// Flies one period of the turn trim t (airspeed va, radius radius) from its own state with its
// surfaces held, and checks that the aircraft stays on the circle, at the trim's bank, yawing
// the right way, and comes back to where it started at the same altitude, all within 2 % of
// the radius.
void expect_turn_trim_flies_the_circle(const Airframe& a, const TrimResult& t, double va,
                                       double radius) {
  constexpr double tolerance = 0.02;
  RigidBodyModel model(a);
  model.set_raw_state(t.state, Vec3::Zero());
  const AircraftState s0 = model.state();
  EXPECT_NEAR(s0.groundspeed_mps(), va, 1e-9);  // level: still air, all of it horizontal
  const Vec2 p0 = geometry::horizontal(s0.position_ned_m);
  const Vec2 v0 = geometry::horizontal(s0.velocity_ned_mps).normalized();
  const Vec2 centre = p0 + radius * geometry::right_normal(v0);
  const double period = 2.0 * kPi * std::abs(radius) / va;
  const int steps = static_cast<int>(std::lround(period / kDt));
  double max_err = 0.0, max_roll_err = 0.0;
  for (int i = 0; i < steps; ++i) {
    model.step(hold(t.surfaces), Vec3::Zero(), kDt);
    const AircraftState& s = model.state();
    const double r = (geometry::horizontal(s.position_ned_m) - centre).norm();
    max_err = std::max(max_err, std::abs(r - std::abs(radius)));
    max_roll_err = std::max(max_roll_err, std::abs(s.roll_rad - t.roll_rad));
    ASSERT_EQ(s.body_rates_radps.z() > 0.0, radius > 0.0);  // yawing the right way
  }
  EXPECT_LT(max_err, tolerance * std::abs(radius));
  EXPECT_LT(max_roll_err, 0.5 * kDeg);
  // Back where it started after one period, at the same altitude.
  EXPECT_LT((geometry::horizontal(model.state().position_ned_m) - p0).norm(),
            tolerance * std::abs(radius));
  EXPECT_NEAR(model.state().altitude_m(), s0.altitude_m(), 0.5);
}

// ---- Airframe ------------------------------------------------------------------------------

TEST(Airframe, ZagiIsValidAndCitesItsSource) {
  const Airframe a = zagi_airframe();
  EXPECT_EQ(validate(a), "");
  EXPECT_EQ(a.name, "zagi");
  EXPECT_TRUE(contains(a.source, "Beard"));
  EXPECT_FALSE(a.has_rudder);
  EXPECT_NEAR(a.aspect_ratio(), 1.4224 * 1.4224 / 0.2589, 1e-12);
}

TEST(Airframe, AerosondeIsValidAndCitesItsSource) {
  const Airframe a = aerosonde_airframe();
  EXPECT_EQ(validate(a), "");
  EXPECT_EQ(a.name, "aerosonde");
  EXPECT_TRUE(contains(a.source, "Beard"));
  EXPECT_TRUE(a.has_rudder);
  EXPECT_GT(a.rudder_limit_rad, 0.0);
  EXPECT_NEAR(a.aspect_ratio(), 2.8956 * 2.8956 / 0.55, 1e-12);
  // Weathercock stability: both positive, the Zagi's about 600 times weaker.
  EXPECT_GT(zagi_airframe().c_n_beta, 0.0);
  EXPECT_GT(a.c_n_beta, 500.0 * zagi_airframe().c_n_beta);
}

TEST(Airframe, UltraStickIsValidAndCitesItsSource) {
  const Airframe a = ultrastick25e_airframe();
  EXPECT_EQ(validate(a), "");
  EXPECT_EQ(a.name, "ultrastick25e");
  EXPECT_TRUE(contains(a.source, "Minnesota")) << a.source;
  EXPECT_TRUE(a.has_rudder);
  EXPECT_EQ(a.propulsion, Propulsion::kPropellerPolynomial);
  // The nearest to the paper's "under 48 inches" we have: 49.75 in, against the Zagi's 56.
  EXPECT_NEAR(a.wingspan_m / 0.0254, 49.75, 0.01);
  EXPECT_LT(a.wingspan_m, zagi_airframe().wingspan_m);
  // Weathercock-stable, 150 times the Zagi.
  EXPECT_GT(a.c_n_beta, 150.0 * zagi_airframe().c_n_beta);
}

// The propeller model against src/aircraft/testdata/propeller_reference.py, which bisects the
// propeller's speed itself rather than the advance ratio (an independent solution of the same
// power balance; its printout is pasted here).
TEST(Propeller, MatchesAnIndependentSolution) {
  struct Case {
    double va, throttle, thrust_n, torque_nm, speed_rps;
  };
  const Case cases[] = {
      {0.0, 1.00, 14.272241084554, -0.255620212690, 149.557081981420},
      {0.0, 0.50, 6.527308305131, -0.116906092559, 101.141166819157},
      {8.0, 0.70, 7.827261778992, -0.172945465918, 119.808669257111},
      {17.0, 0.61, 2.941275551860, -0.122621269253, 134.088684182175},
      {17.0, 1.00, 7.854658917907, -0.238592273774, 160.230725415776},
      {22.0, 0.90, 4.212670289949, -0.187217186275, 170.059212964618},
      {17.0, 0.00, -1.481350287191, -0.000000000000, 97.210387302269},
  };
  const Airframe a = ultrastick25e_airframe();
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << "Va " << c.va << " throttle " << c.throttle);
    const PropulsionOutput out = propulsion_output(a, c.va, c.throttle);
    EXPECT_NEAR(out.thrust_n, c.thrust_n, 1e-8);
    EXPECT_NEAR(out.torque_nm, c.torque_nm, 1e-9);
    EXPECT_NEAR(out.speed_rps, c.speed_rps, 1e-7);
  }
}

TEST(Propeller, ThrustRisesWithThrottleAndFallsWithAirspeed) {
  const Airframe a = ultrastick25e_airframe();
  for (double va : {0.0, 5.0, 12.0, 17.0, 22.0}) {
    double last = -1e9;
    for (double t = 0.06; t <= 1.0; t += 0.02) {
      const double thrust = propulsion_output(a, va, t).thrust_n;
      EXPECT_GT(thrust, last) << "Va " << va << " throttle " << t;
      last = thrust;
    }
  }
  // Past the first few m/s: near the static point the measured C_T(J) rises with J and, at
  // the motor's constant power, the thrust with it (by 3 % at full throttle, 2-3 m/s).
  for (double t : {0.3, 0.6, 1.0}) {
    double last = 1e9;
    for (double va = 4.0; va <= 25.0; va += 0.5) {
      const double thrust = propulsion_output(a, va, t).thrust_n;
      EXPECT_LT(thrust, last) << "Va " << va << " throttle " << t;
      last = thrust;
    }
  }
  // Below idle (the motor polynomial at or under zero) the propeller windmills: it absorbs no
  // power, so it gives no torque and a little drag.
  const PropulsionOutput idle = propulsion_output(a, 17.0, 0.0);
  EXPECT_LT(idle.thrust_n, 0.0);
  EXPECT_NEAR(idle.torque_nm, 0.0, 1e-12);
  EXPECT_NEAR(PropellerPolynomial::evaluate(a.propeller.c_p, 17.0 / (idle.speed_rps * a.propeller.diameter_m)), 0.0,
              1e-10);
}

TEST(Propeller, SpeedIsCappedAtTheMotorsLimit) {
  Airframe a = ultrastick25e_airframe();
  a.propeller.max_speed_rps = 120.0;
  const PropulsionOutput out = propulsion_output(a, 10.0, 1.0);
  EXPECT_DOUBLE_EQ(out.speed_rps, 120.0);
  const double j = 10.0 / (120.0 * a.propeller.diameter_m);
  EXPECT_NEAR(out.thrust_n,
              a.air_density_kgm3 * 120.0 * 120.0 * std::pow(a.propeller.diameter_m, 4) *
                  PropellerPolynomial::evaluate(a.propeller.c_t, j),
              1e-9);
}

TEST(Propeller, ValidationNamesTheField) {
  Airframe a = ultrastick25e_airframe();
  a.propeller.c_p = {0.0223, 0.01};  // never falls to zero: no windmilling point
  EXPECT_TRUE(contains(validate(a), "propeller.c_p")) << validate(a);
  a = ultrastick25e_airframe();
  a.propeller.diameter_m = 0.0;
  EXPECT_TRUE(contains(validate(a), "propeller.diameter_m")) << validate(a);
  a = ultrastick25e_airframe();
  a.propeller.c_t[2] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(contains(validate(a), "propeller.c_t[2]")) << validate(a);
  a = ultrastick25e_airframe();
  a.propeller.motor_power_w = {-1.0};
  EXPECT_TRUE(contains(validate(a), "motor_power_w")) << validate(a);
  // Negative only on 0.63-0.67, between two samples of the model's 0.1 scan: the model would
  // bracket a later root, so it is refused.
  a = ultrastick25e_airframe();
  a.propeller.c_p = {0.4221, -1.3, 1.0};
  EXPECT_TRUE(contains(validate(a), "dip narrower")) << validate(a);
}

// Below zero throttle the motor is off: the quadratic's rise out there gives no power.
TEST(Propeller, NoPowerBelowZeroThrottle) {
  const Airframe a = ultrastick25e_airframe();
  EXPECT_EQ(motor_power_w(a.propeller, -1.0), 0.0);
  EXPECT_EQ(motor_power_w(a.propeller, 0.0), 0.0);  // -4.39 W: idle
  EXPECT_DOUBLE_EQ(propulsion_output(a, 17.0, -1.0).thrust_n, propulsion_output(a, 17.0, 0.0).thrust_n);
}

// A descent steeper than the windmilling propeller allows is reported as such, not as a stall.
TEST(Trim, PropellerDescentBeyondIdleSaysSo) {
  const TrimResult t = compute_trim(ultrastick25e_airframe(), {17.0, -15.0 * kDeg, kInf});
  EXPECT_FALSE(t.ok);
  EXPECT_TRUE(contains(t.message, "idling propeller")) << t.message;
  EXPECT_FALSE(contains(t.message, "stall")) << t.message;
}

// The airspeed loop's coefficients for the propeller come from differences of its thrust.
TEST(Propeller, TransferFunctionsUseItsThrustSlopes) {
  const Airframe a = ultrastick25e_airframe();
  const TrimResult t = compute_trim(a, {17.0, 0.0, kInf});
  ASSERT_TRUE(t.ok) << t.message;
  const TransferFunctions tf = transfer_functions(a, t);
  const double dt = t.surfaces.throttle;
  const double slope_throttle =
      (propulsion_output(a, 17.0, dt + 0.01).thrust_n - propulsion_output(a, 17.0, dt - 0.01).thrust_n) / 0.02;
  EXPECT_NEAR(tf.a_v2, slope_throttle / a.mass_kg, 1e-3 * std::abs(tf.a_v2));
  const double slope_va = (propulsion_output(a, 17.5, dt).thrust_n - propulsion_output(a, 16.5, dt).thrust_n) / 1.0;
  const double drag_part = a.air_density_kgm3 * 17.0 * a.wing_area_m2 / a.mass_kg *
                           (a.c_d0 + a.c_d_alpha * t.alpha_rad + a.c_d_delta_e * t.surfaces.elevator_rad);
  EXPECT_NEAR(tf.a_v1, drag_part - slope_va / a.mass_kg, 2e-3);
  EXPECT_GT(tf.a_v1, 0.0);  // airspeed is stable to itself
}

TEST(Airframe, RejectsNegativeMassNamingTheField) {
  Airframe a = zagi_airframe();
  a.mass_kg = -1.0;
  const std::string m = validate(a);
  EXPECT_EQ(m, "airframe 'zagi': mass_kg = -1 is out of range (must be > 0)");
}

// Every built-in airframe lies inside the physical ranges; each range refuses a value just
// outside it (both ends, where the end is finite) and takes one just inside.
TEST(Airframe, PhysicalRangesTakeTheBuiltInsAndRefuseJustOutside) {
  for (const char* name : {"aerosonde", "zagi", "ultrastick25e"}) EXPECT_EQ(validate(*builtin_airframe(name)), "") << name;
  struct Case {
    double Airframe::*field;
    const char* name;
    double lo, hi;
    bool lo_open, hi_open;
  };
  const Case cases[] = {
      {&Airframe::mass_kg, "mass_kg", 0.0, 1500.0, true, false},
      {&Airframe::air_density_kgm3, "air_density_kgm3", 0.3, 1.6, false, false},
      {&Airframe::c_d0, "c_d0", 0.0, 0.5, false, false},
      {&Airframe::c_l_alpha, "c_l_alpha", 0.0, 7.2, true, false},
      {&Airframe::c_m_alpha, "c_m_alpha", -20.0, 0.0, false, true},
      {&Airframe::c_m_q, "c_m_q", -200.0, 0.0, false, true},
      {&Airframe::c_ell_p, "c_ell_p", -5.0, 0.0, false, true},
      {&Airframe::c_n_beta, "c_n_beta", 0.0, 5.0, false, false},
      {&Airframe::c_n_r, "c_n_r", -5.0, 0.0, false, true},
  };
  for (const Case& c : cases) {
    for (const double v : {c.lo - 1e-6, c.hi + 1e-6, c.lo_open ? c.lo : c.lo - 1.0, c.hi_open ? c.hi : c.hi + 1.0, 1e300}) {
      Airframe a = aerosonde_airframe();
      a.*c.field = v;
      const std::string m = validate(a);
      EXPECT_TRUE(contains(m, c.name)) << c.name << " = " << v << ": '" << m << "'";
    }
    for (const double v : {c.lo + 1e-3 * (c.hi - c.lo), c.hi - 1e-3 * (c.hi - c.lo)}) {
      Airframe a = aerosonde_airframe();
      a.*c.field = v;
      const std::string m = validate(a);
      EXPECT_FALSE(contains(m, std::string(c.name) + " =")) << c.name << " = " << v << ": " << m;
    }
  }
  Airframe a = aerosonde_airframe();
  a.c_d0 = -1.0;
  EXPECT_EQ(validate(a), "airframe 'aerosonde': c_d0 = -1 is out of the physical range [0, 0.5] (docs/flight-simulation.md, "
                         "\"Physical ranges\")");
}

TEST(Airframe, RejectsProductOfInertiaTooLarge) {
  Airframe a = zagi_airframe();
  a.jxz_kgm2 = std::sqrt(a.jx_kgm2 * a.jz_kgm2);  // Jx Jz - Jxz^2 = 0: singular inertia
  const std::string m = validate(a);
  EXPECT_TRUE(contains(m, "jxz_kgm2")) << m;
  EXPECT_TRUE(contains(m, "jx_kgm2 * jz_kgm2")) << m;
  a.jxz_kgm2 = -2.0 * a.jxz_kgm2;
  EXPECT_TRUE(contains(validate(a), "jxz_kgm2"));
}

TEST(Airframe, RejectsOtherBadFields) {
  Airframe a = zagi_airframe();
  a.chord_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(validate(a), "chord_m")) << validate(a);
  EXPECT_TRUE(contains(validate(a), "finite"));
  a = zagi_airframe();
  a.oswald_efficiency = 1.2;
  EXPECT_TRUE(contains(validate(a), "oswald_efficiency")) << validate(a);
  a = zagi_airframe();
  a.aileron_limit_rad = 2.0;
  EXPECT_TRUE(contains(validate(a), "aileron_limit_rad")) << validate(a);
  a = zagi_airframe();
  a.prop_area_m2 = -0.1;
  EXPECT_TRUE(contains(validate(a), "prop_area_m2")) << validate(a);
  a = zagi_airframe();
  a.max_airspeed_mps = a.min_airspeed_mps;
  EXPECT_TRUE(contains(validate(a), "max_airspeed_mps")) << validate(a);
}

TEST(Airframe, EnvelopeIsTrimmableInLevelFlight) {
  for (const Airframe& a : {zagi_airframe(), aerosonde_airframe(), ultrastick25e_airframe()}) {
    SCOPED_TRACE(a.name);
    for (double va : {a.min_airspeed_mps, a.max_airspeed_mps}) {
      const TrimResult t = compute_trim(a, {va, 0.0, kInf});
      EXPECT_TRUE(t.ok) << t.message;
    }
  }
  // The Aerosonde's envelope is its trimmable range rounded inward (14.49 to 75.62 m/s).
  const Airframe a = aerosonde_airframe();
  EXPECT_FALSE(compute_trim(a, {a.min_airspeed_mps - 1.0, 0.0, kInf}).ok);
  EXPECT_TRUE(compute_trim(a, {14.5, 0.0, kInf}).ok);
  EXPECT_TRUE(compute_trim(a, {75.6, 0.0, kInf}).ok);
  const TrimResult fast = compute_trim(a, {a.max_airspeed_mps + 1.0, 0.0, kInf});
  EXPECT_FALSE(fast.ok);
  EXPECT_TRUE(contains(fast.message, "throttle")) << fast.message;
  // The Ultra Stick's: level trims from 11 to 23 m/s; 50 m turns across its envelope, on the
  // rudder (no sideslip) with under a degree of it.
  const Airframe us = ultrastick25e_airframe();
  EXPECT_TRUE(compute_trim(us, {11.0, 0.0, kInf}).ok);
  EXPECT_TRUE(compute_trim(us, {23.0, 0.0, kInf}).ok);
  EXPECT_FALSE(compute_trim(us, {10.0, 0.0, kInf}).ok);
  const TrimResult us_fast = compute_trim(us, {24.0, 0.0, kInf});
  EXPECT_FALSE(us_fast.ok);
  EXPECT_TRUE(contains(us_fast.message, "throttle")) << us_fast.message;
  for (double va = us.min_airspeed_mps; va <= us.max_airspeed_mps; va += 1.0) {
    const TrimResult turn = compute_trim(us, {va, 0.0, 50.0});
    ASSERT_TRUE(turn.ok) << turn.message;
    EXPECT_EQ(turn.beta_rad, 0.0);
    EXPECT_LT(std::abs(turn.surfaces.rudder_rad), 1.0 * kDeg) << va;
    EXPECT_NEAR(std::tan(turn.roll_rad), va * va / (kG * 50.0), 0.02) << va;
  }
}

// The Zagi's turns trim only with tens of degrees of sideslip: without a rudder, and with a
// C_n_beta this small, nothing turns the nose with the flight path.
TEST(Airframe, ZagiTurnsNeedLargeSideslip) {
  const Airframe a = zagi_airframe();
  const TrimResult t = compute_trim(a, {15.0, 0.0, 50.0});
  ASSERT_TRUE(t.ok) << t.message;
  EXPECT_GT(std::abs(t.beta_rad), 15.0 * kDeg);
  EXPECT_EQ(t.surfaces.rudder_rad, 0.0);
}

// ---- Forces and derivatives, checked against hand-written formulas --------------------------

TEST(Physics, GravityOnABodyAtRest) {
  const Airframe a = zagi_airframe();
  const ControlSurfaces off;
  RigidBodyState x = at_rest_level();
  RigidBodyState d = derivatives(a, x, off, Vec3::Zero());
  EXPECT_NEAR(d[kU], 0.0, 1e-12);
  EXPECT_NEAR(d[kV], 0.0, 1e-12);
  EXPECT_NEAR(d[kW], kG, 1e-12);
  for (std::size_t i = kP; i <= kR; ++i) EXPECT_NEAR(d[i], 0.0, 1e-12);

  // Pitched up 30 deg: gravity pulls back along x and down along z.
  x[kE0] = std::cos(15.0 * kDeg);
  x[kE1 + 1] = std::sin(15.0 * kDeg);
  d = derivatives(a, x, off, Vec3::Zero());
  EXPECT_NEAR(d[kU], -kG * 0.5, 1e-12);
  EXPECT_NEAR(d[kW], kG * std::cos(30.0 * kDeg), 1e-12);

  // Rolled right 30 deg: gravity along +y (the right wing).
  x = at_rest_level();
  x[kE0] = std::cos(15.0 * kDeg);
  x[kE1] = std::sin(15.0 * kDeg);
  d = derivatives(a, x, off, Vec3::Zero());
  EXPECT_NEAR(d[kV], kG * 0.5, 1e-12);
  EXPECT_NEAR(d[kW], kG * std::cos(30.0 * kDeg), 1e-12);
}

TEST(Physics, AerodynamicForcesMatchTheBookFormulas) {
  const Airframe a = zagi_airframe();
  const double va = 15.0, alpha = 5.0 * kDeg, de = -0.1;
  RigidBodyState x = at_rest_level();
  x[kU] = va * std::cos(alpha);
  x[kW] = va * std::sin(alpha);
  ControlSurfaces s;
  s.elevator_rad = de;
  s.throttle = 0.6;
  const ForcesMoments fm = forces_moments(a, x, s, Vec3::Zero());
  EXPECT_NEAR(fm.airspeed_mps, va, 1e-12);
  EXPECT_NEAR(fm.alpha_rad, alpha, 1e-12);
  EXPECT_NEAR(fm.beta_rad, 0.0, 1e-12);

  // Eqs. 4.9-4.11 written out again here.
  const double m = a.m_blend, a0 = a.alpha0_rad;
  const double sigma = (1.0 + std::exp(-m * (alpha - a0)) + std::exp(m * (alpha + a0))) /
                       ((1.0 + std::exp(-m * (alpha - a0))) * (1.0 + std::exp(m * (alpha + a0))));
  const double cl = (1.0 - sigma) * (a.c_l0 + a.c_l_alpha * alpha) +
                    sigma * 2.0 * std::pow(std::sin(alpha), 2) * std::cos(alpha);
  const double cd = a.c_d_p + std::pow(a.c_l0 + a.c_l_alpha * alpha, 2) /
                                  (kPi * a.oswald_efficiency * a.aspect_ratio());
  const double qs = 0.5 * a.air_density_kgm3 * va * va * a.wing_area_m2;
  const double lift = qs * (cl + a.c_l_delta_e * de);
  const double drag = qs * (cd + a.c_d_delta_e * de);
  const double thrust = 0.5 * a.air_density_kgm3 * a.prop_area_m2 * a.c_prop *
                        (std::pow(a.k_motor * 0.6, 2) - va * va);
  EXPECT_NEAR(fm.force_body_n.x(), -drag * std::cos(alpha) + lift * std::sin(alpha) + thrust, 1e-9);
  EXPECT_NEAR(fm.force_body_n.y(), 0.0, 1e-12);
  EXPECT_NEAR(fm.force_body_n.z(),
              -drag * std::sin(alpha) - lift * std::cos(alpha) + a.mass_kg * kG, 1e-9);
  EXPECT_NEAR(fm.moment_body_nm.y(),
              qs * a.chord_m * (a.c_m0 + a.c_m_alpha * alpha + a.c_m_delta_e * de), 1e-9);
  EXPECT_NEAR(fm.moment_body_nm.x(), 0.0, 1e-12);

  // The same air-relative motion in a wind gives the same forces: only airspeed matters.
  const Vec3 wind(3.0, -2.0, 0.5);
  RigidBodyState xw = x;
  xw[kU] += wind.x();
  xw[kV] += wind.y();
  xw[kW] += wind.z();  // level attitude: body axes are NED axes
  const ForcesMoments fw = forces_moments(a, xw, s, wind);
  EXPECT_NEAR((fw.force_body_n - fm.force_body_n).norm(), 0.0, 1e-9);
  EXPECT_NEAR(fw.alpha_rad, alpha, 1e-12);

  // Sideslip from a side velocity; no division by zero at rest.
  x[kV] = 1.0;
  EXPECT_NEAR(forces_moments(a, x, s, Vec3::Zero()).beta_rad,
              std::asin(1.0 / std::sqrt(va * va + 1.0)), 1e-12);
  const ForcesMoments rest = forces_moments(a, at_rest_level(), s, Vec3::Zero());
  EXPECT_TRUE(rest.force_body_n.allFinite());
  EXPECT_TRUE(rest.moment_body_nm.allFinite());
}

// derivatives() against Newton-Euler in vector form: v_dot = f/m - w x v,
// w_dot = J^-1 (M - w x J w), p_dot = R v, q_dot = q (x) (0, w) / 2, with the moments and
// forces from forces_moments() at the same state.
TEST(Physics, DerivativesMatchNewtonEulerInVectorForm) {
  const Airframe a = zagi_airframe();
  const Eigen::Matrix3d j = inertia(a);
  const Vec3 wind(1.0, -2.0, 0.3);
  ControlSurfaces s{-0.1, 0.07, 0.0, 0.6};
  for (int k = 0; k < 5; ++k) {
    SCOPED_TRACE(k);
    RigidBodyState x{};
    const Eigen::Quaterniond q =
        Eigen::AngleAxisd(0.3 * k - 0.5, Vec3::UnitZ()) * Eigen::AngleAxisd(0.1 * k, Vec3::UnitY()) *
        Eigen::AngleAxisd(0.2 - 0.15 * k, Vec3::UnitX());
    x[kE0] = q.w();
    x[kE1] = q.x();
    x[kE1 + 1] = q.y();
    x[kE1 + 2] = q.z();
    x[kU] = 14.0 + k;
    x[kV] = 1.0 - 0.5 * k;
    x[kW] = 1.5;
    x[kP] = 0.3 - 0.2 * k;
    x[kQ] = 0.1 * k;
    x[kR] = -0.4 + 0.15 * k;
    const ForcesMoments fm = forces_moments(a, x, s, wind);
    const RigidBodyState d = derivatives(a, x, s, wind);
    const Vec3 v(x[kU], x[kV], x[kW]), w(x[kP], x[kQ], x[kR]);
    const Vec3 v_dot = fm.force_body_n / a.mass_kg - w.cross(v);
    const Vec3 w_dot = j.inverse() * (fm.moment_body_nm - w.cross(j * w));
    const Vec3 p_dot = q.toRotationMatrix() * v;
    const Eigen::Quaterniond q_dot = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(d[static_cast<std::size_t>(i)], p_dot[i], 1e-12);
      EXPECT_NEAR(d[kU + static_cast<std::size_t>(i)], v_dot[i], 1e-12);
      EXPECT_NEAR(d[kP + static_cast<std::size_t>(i)], w_dot[i], 1e-10);
    }
    EXPECT_NEAR(d[kE0], 0.5 * q_dot.w(), 1e-12);
    EXPECT_NEAR(d[kE1], 0.5 * q_dot.x(), 1e-12);
    EXPECT_NEAR(d[kE1 + 1], 0.5 * q_dot.y(), 1e-12);
    EXPECT_NEAR(d[kE1 + 2], 0.5 * q_dot.z(), 1e-12);
    EXPECT_GT(fm.moment_body_nm.norm(), 0.1);  // the moments are not trivially zero
  }
}

// Signs of the moments: right aileron rolls right, up elevator pitches up, and the damping
// derivatives oppose the rates.
TEST(Physics, MomentSigns) {
  const Airframe a = zagi_airframe();
  RigidBodyState x = at_rest_level();
  x[kU] = 15.0;
  auto moments = [&](const ControlSurfaces& s, const RigidBodyState& y) {
    return forces_moments(a, y, s, Vec3::Zero()).moment_body_nm;
  };
  const Vec3 m0 = moments({}, x);
  EXPECT_GT(moments({0.0, 0.1, 0.0, 0.0}, x).x(), m0.x());
  EXPECT_GT(moments({-0.1, 0.0, 0.0, 0.0}, x).y(), m0.y());
  RigidBodyState y = x;
  y[kP] = 0.5;
  EXPECT_LT(moments({}, y).x(), m0.x());
  y = x;
  y[kQ] = 0.5;
  EXPECT_LT(moments({}, y).y(), m0.y());
  y = x;
  y[kR] = 0.5;
  EXPECT_LT(moments({}, y).z(), m0.z());
}

TEST(Physics, PureRollRateIntegratesToRollAngle) {
  Airframe a = torque_free(zagi_airframe());
  a.jxz_kgm2 = 0.0;  // otherwise a roll rate alone couples into pitch (Gamma_6 term)
  RigidBodyModel model(a);
  RigidBodyState x = at_rest_level();
  x[kP] = 0.5;
  model.set_raw_state(x, Vec3::Zero());
  for (int i = 0; i < 200; ++i) model.step(hold({}), Vec3::Zero(), kDt);
  EXPECT_NEAR(model.state().time_s, 2.0, 1e-9);
  EXPECT_NEAR(model.state().roll_rad, 1.0, 1e-9);
  EXPECT_NEAR(model.state().pitch_rad, 0.0, 1e-9);
  EXPECT_NEAR(model.state().yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(model.state().body_rates_radps.x(), 0.5, 1e-12);
}

TEST(Physics, TorqueFreeRotationConservesAngularMomentum) {
  const Airframe a = torque_free(zagi_airframe());  // Jxz kept
  RigidBodyModel model(a);
  RigidBodyState x = at_rest_level();
  x[kP] = 0.8;
  x[kQ] = -0.5;
  x[kR] = 0.3;
  model.set_raw_state(x, Vec3::Zero());
  const Eigen::Matrix3d j = inertia(a);
  const Vec3 w0(x[kP], x[kQ], x[kR]);
  const Vec3 h_body0 = j * w0;
  const Vec3 h_ned0 = body_to_ned(x) * h_body0;
  const double energy0 = 0.5 * w0.dot(j * w0);
  for (int i = 0; i < 1000; ++i) model.step(hold({}), Vec3::Zero(), kDt);
  const RigidBodyState& y = model.raw_state();
  const Vec3 w(y[kP], y[kQ], y[kR]);
  EXPECT_GT((w - w0).norm(), 0.1);  // the rates do change (the motion is not trivial)
  EXPECT_NEAR((j * w).norm() / h_body0.norm(), 1.0, 1e-6);
  EXPECT_LT((body_to_ned(y) * (j * w) - h_ned0).norm() / h_ned0.norm(), 1e-6);
  EXPECT_NEAR(0.5 * w.dot(j * w) / energy0, 1.0, 1e-6);
}

TEST(Physics, StepKeepsTheQuaternionUnit) {
  RigidBodyModel model(zagi_airframe());
  RigidBodyState x = at_rest_level();
  x[kU] = 15.0;
  x[kE0] = 1.1;  // not unit: one step normalises it
  x[kP] = 0.4;
  model.set_raw_state(x, Vec3::Zero());
  auto norm = [](const RigidBodyState& y) {
    return std::sqrt(y[kE0] * y[kE0] + y[kE1] * y[kE1] + y[kE1 + 1] * y[kE1 + 1] +
                     y[kE1 + 2] * y[kE1 + 2]);
  };
  model.step(hold({}), Vec3::Zero(), kDt);
  EXPECT_NEAR(norm(model.raw_state()), 1.0, 1e-14);
  for (int i = 0; i < 100; ++i) model.step(hold({}), Vec3::Zero(), kDt);
  EXPECT_NEAR(norm(model.raw_state()), 1.0, 1e-14);
}

// ---- Trim ----------------------------------------------------------------------------------

TEST(Trim, StraightLevelHoldsWhenSimulated) {
  const Airframe a = zagi_airframe();
  for (double va : {13.0, 15.0, 18.0}) {
    SCOPED_TRACE(va);
    const TrimResult t = compute_trim(a, {va, 0.0, kInf});
    ASSERT_TRUE(t.ok) << t.message;
    EXPECT_LT(t.residual, 1e-8);
    EXPECT_GT(t.surfaces.throttle, 0.0);
    EXPECT_LT(t.surfaces.throttle, 1.0);
    EXPECT_GT(t.alpha_rad, 0.0);
    EXPECT_LT(t.alpha_rad, 15.0 * kDeg);
    EXPECT_NEAR(t.pitch_rad, t.alpha_rad, 1e-9);  // theta = alpha + gamma, gamma = 0
    EXPECT_NEAR(t.beta_rad, 0.0, 1e-9);
    EXPECT_NEAR(t.roll_rad, 0.0, 1e-9);

    // The trim state is an equilibrium of derivatives() itself.
    const RigidBodyState d = derivatives(a, t.state, t.surfaces, Vec3::Zero());
    for (std::size_t i = kU; i <= kW; ++i) EXPECT_NEAR(d[i], 0.0, 1e-8);
    for (std::size_t i = kP; i <= kR; ++i) EXPECT_NEAR(d[i], 0.0, 1e-8);

    expect_level_trim_holds(a, va);
  }
}

TEST(Trim, AerosondeStraightLevelSolvesTheRudderAndHolds) {
  const Airframe a = aerosonde_airframe();
  const double va = 17.0;
  const TrimResult t = compute_trim(a, {va, 0.0, kInf});
  ASSERT_TRUE(t.ok) << t.message;
  EXPECT_LT(t.residual, 1e-8);
  EXPECT_EQ(t.beta_rad, 0.0);  // with a rudder, beta = 0 and the rudder is solved for
  EXPECT_NEAR(t.surfaces.rudder_rad, 0.0, 1e-9);  // symmetric flight, no propeller torque
  EXPECT_GT(t.alpha_rad, 0.0);
  EXPECT_LT(t.alpha_rad, a.alpha0_rad);
  EXPECT_NEAR(t.pitch_rad, t.alpha_rad, 1e-9);
  EXPECT_NEAR(t.roll_rad, 0.0, 1e-9);
  EXPECT_LT(std::abs(t.surfaces.elevator_rad), a.elevator_limit_rad);
  EXPECT_GT(t.surfaces.throttle, 0.0);
  EXPECT_LT(t.surfaces.throttle, 1.0);
  const RigidBodyState d = derivatives(a, t.state, t.surfaces, Vec3::Zero());
  for (std::size_t i = kU; i <= kW; ++i) EXPECT_NEAR(d[i], 0.0, 1e-8);
  for (std::size_t i = kP; i <= kR; ++i) EXPECT_NEAR(d[i], 0.0, 1e-8);
  expect_level_trim_holds(a, va);
}

TEST(Trim, ClimbingTrimClimbsAtVaSinGamma) {
  const Airframe a = zagi_airframe();
  const double va = 15.0, gamma = 5.0 * kDeg;
  const TrimResult t = compute_trim(a, {va, gamma, kInf});
  ASSERT_TRUE(t.ok) << t.message;
  EXPECT_NEAR(t.pitch_rad, t.alpha_rad + gamma, 1e-9);
  EXPECT_GT(t.surfaces.throttle, compute_trim(a, {va, 0.0, kInf}).surfaces.throttle);
  RigidBodyModel model(a);
  ASSERT_EQ(model.reset(ic_at(va, gamma), Vec3::Zero()), "");
  EXPECT_NEAR(model.state().climb_rate_mps(), va * std::sin(gamma), 1e-9);
  for (int i = 0; i < 1000; ++i) model.step(hold(model.trim_surfaces()), Vec3::Zero(), kDt);
  EXPECT_NEAR(model.state().climb_rate_mps(), va * std::sin(gamma), 1e-3);
  EXPECT_NEAR(model.state().altitude_m() - 100.0, 10.0 * va * std::sin(gamma), 0.02);
  EXPECT_NEAR(model.state().airspeed_mps, va, 0.01);
}

TEST(Trim, TurnsFlyCirclesOfTheRequestedRadius) {
  const Airframe a = zagi_airframe();
  const double va = 15.0;
  for (double radius : {50.0, -50.0}) {
    SCOPED_TRACE(radius);
    const TrimResult t = compute_trim(a, {va, 0.0, radius});
    ASSERT_TRUE(t.ok) << t.message;
    EXPECT_LT(t.residual, 1e-8);
    // Sideslipping (ZagiTurnsNeedLargeSideslip), the side force carries part of the turn and
    // the bank is shallower than a coordinated turn's.
    const double coordinated = std::atan(va * va / (kG * radius));
    EXPECT_LT(std::abs(t.roll_rad), std::abs(coordinated));
    EXPECT_EQ(t.roll_rad > 0.0, radius > 0.0);  // right turn: right wing down
    EXPECT_GT(t.surfaces.throttle, 0.0);
    EXPECT_LT(t.surfaces.throttle, 1.0);
    expect_turn_trim_flies_the_circle(a, t, va, radius);
  }
}

TEST(Trim, AerosondeTurnIsCoordinatedAndFliesTheCircle) {
  const Airframe a = aerosonde_airframe();
  const double va = 17.0;
  double rudder_right = 0.0;
  for (double radius : {50.0, -50.0}) {
    SCOPED_TRACE(radius);
    const TrimResult t = compute_trim(a, {va, 0.0, radius});
    ASSERT_TRUE(t.ok) << t.message;
    EXPECT_LT(t.residual, 1e-8);
    EXPECT_EQ(t.beta_rad, 0.0);
    const double coordinated = std::atan(va * va / (kG * radius));  // 30.5 deg
    EXPECT_NEAR(t.roll_rad, coordinated, 2.0 * kDeg);
    // The rudder holds the yaw balance: a few degrees, opposite in opposite turns.
    EXPECT_GT(std::abs(t.surfaces.rudder_rad), 1.0 * kDeg);
    EXPECT_LT(std::abs(t.surfaces.rudder_rad), a.rudder_limit_rad);
    if (radius > 0.0) rudder_right = t.surfaces.rudder_rad;
    else EXPECT_NEAR(t.surfaces.rudder_rad, -rudder_right, 1e-9);
    EXPECT_GT(t.surfaces.throttle, 0.0);
    EXPECT_LT(t.surfaces.throttle, 1.0);
    expect_turn_trim_flies_the_circle(a, t, va, radius);
  }
}

TEST(Trim, ReportsWhatMakesAFlightConditionUntrimmable) {
  const Airframe a = zagi_airframe();
  const TrimResult fast = compute_trim(a, {30.0, 0.0, kInf});
  EXPECT_FALSE(fast.ok);
  EXPECT_TRUE(contains(fast.message, "throttle")) << fast.message;
  const TrimResult slow = compute_trim(a, {9.5, 0.0, kInf});  // needs about -37 deg
  EXPECT_FALSE(slow.ok);
  EXPECT_TRUE(contains(slow.message, "elevator")) << slow.message;
  EXPECT_TRUE(contains(slow.message, "limit")) << slow.message;
  // Below about 8.6 m/s no alpha gives enough lift (C_L blends to a flat plate past alpha0).
  const TrimResult stalled = compute_trim(a, {8.0, 0.0, kInf});
  EXPECT_FALSE(stalled.ok);
  EXPECT_TRUE(contains(stalled.message, "did not converge")) << stalled.message;
  Airframe bad = a;
  bad.mass_kg = 0.0;
  EXPECT_FALSE(compute_trim(bad, {15.0, 0.0, kInf}).ok);
  EXPECT_FALSE(compute_trim(a, {std::nan(""), 0.0, kInf}).ok);

  RigidBodyModel model(a);
  EXPECT_TRUE(contains(model.reset(ic_at(30.0), Vec3::Zero()), "throttle"));
}

// ---- Wind ----------------------------------------------------------------------------------

TEST(Wind, ResetHoldsTheGroundCourseInACrosswind) {
  const Airframe a = zagi_airframe();
  const double va = 15.0;
  struct Case {
    double course;
    Vec3 wind;
  };
  for (const Case& c : {Case{0.0, Vec3(0.0, -4.0, 0.0)}, Case{0.8, Vec3(2.0, -3.0, 0.0)},
                        Case{-2.5, Vec3(-3.0, 4.0, 0.0)}}) {
    SCOPED_TRACE(c.course);
    RigidBodyModel model(a);
    ASSERT_EQ(model.reset(ic_at(va, 0.0, c.course), c.wind), "");
    for (int i = 0; i < 200; ++i) model.step(hold(model.trim_surfaces()), c.wind, kDt);
    const AircraftState& s = model.state();
    EXPECT_NEAR(geometry::wrap_pi(s.course_rad() - c.course), 0.0, 0.01);
    EXPECT_NEAR(s.airspeed_mps, va, 0.01);
    EXPECT_NEAR(s.altitude_m(), 100.0, 0.05);
    EXPECT_EQ(s.wind_ned_mps, c.wind);
    // Air-relative velocity plus wind is the ground velocity, and it is va long.
    EXPECT_NEAR((s.velocity_ned_mps - s.wind_ned_mps).norm(), va, 0.01);
  }
  // A 4 m/s wind from the east on a northbound course: crab 15.5 deg right into it.
  RigidBodyModel model(a);
  ASSERT_EQ(model.reset(ic_at(va), Vec3(0.0, -4.0, 0.0)), "");
  EXPECT_NEAR(model.state().yaw_rad, std::asin(4.0 / va), 1e-6);
  EXPECT_NEAR(model.state().groundspeed_mps(), std::sqrt(va * va - 16.0), 1e-6);
  EXPECT_NEAR(model.state().alpha_rad, compute_trim(a, {va, 0.0, kInf}).alpha_rad, 1e-9);

  // Too strong to hold the course.
  EXPECT_NE(model.reset(ic_at(va), Vec3(0.0, 16.0, 0.0)), "");
  EXPECT_NE(model.reset(ic_at(va), Vec3(-16.0, 0.0, 0.0)), "");
}

// ---- Transfer functions and control sanity --------------------------------------------------

TEST(TransferFunctions, SignsAtFifteenMetresPerSecond) {
  const Airframe a = zagi_airframe();
  const TrimResult t = compute_trim(a, {15.0, 0.0, kInf});
  ASSERT_TRUE(t.ok) << t.message;
  const TransferFunctions tf = transfer_functions(a, t);
  EXPECT_NEAR(tf.airspeed_mps, 15.0, 1e-9);
  EXPECT_GT(tf.a_phi1, 0.0);
  EXPECT_GT(tf.a_phi2, 0.0);
  EXPECT_GT(tf.a_theta1, 0.0);
  EXPECT_GT(tf.a_theta2, 0.0);
  EXPECT_LT(tf.a_theta3, 0.0);
  EXPECT_GT(tf.a_v1, 0.0);
  EXPECT_GT(tf.a_v2, 0.0);
  EXPECT_NEAR(tf.a_v3, kG, 1e-9);  // level: theta = alpha
  // Against eqs. of §5.4 written out again, with C_p = Gamma_3 C_ell + Gamma_4 C_n.
  const double rho = a.air_density_kgm3, va = 15.0, s = a.wing_area_m2, b = a.wingspan_m,
               c = a.chord_m, jy = a.jy_kgm2;
  const double gam = a.jx_kgm2 * a.jz_kgm2 - a.jxz_kgm2 * a.jxz_kgm2;
  const double g3 = a.jz_kgm2 / gam, g4 = a.jxz_kgm2 / gam;
  EXPECT_NEAR(tf.a_phi1,
              -0.5 * rho * va * va * s * b * (g3 * a.c_ell_p + g4 * a.c_n_p) * b / (2.0 * va), 1e-9);
  EXPECT_NEAR(tf.a_phi2, 0.5 * rho * va * va * s * b * (g3 * a.c_ell_delta_a + g4 * a.c_n_delta_a),
              1e-9);
  EXPECT_NEAR(tf.a_theta1, -rho * va * va * c * s * a.c_m_q * c / (2.0 * jy * 2.0 * va), 1e-9);
  EXPECT_NEAR(tf.a_theta2, -rho * va * va * c * s * a.c_m_alpha / (2.0 * jy), 1e-9);
  EXPECT_NEAR(tf.a_theta3, rho * va * va * c * s * a.c_m_delta_e / (2.0 * jy), 1e-9);
  EXPECT_NEAR(tf.a_v1,
              rho * va * s / a.mass_kg *
                      (a.c_d0 + a.c_d_alpha * t.alpha_rad + a.c_d_delta_e * t.surfaces.elevator_rad) +
                  rho * a.prop_area_m2 * a.c_prop * va / a.mass_kg,
              1e-9);
  EXPECT_NEAR(tf.a_v2,
              rho * a.prop_area_m2 * a.c_prop * a.k_motor * a.k_motor * t.surfaces.throttle / a.mass_kg,
              1e-9);
  // Quadratic growth with airspeed.
  const TransferFunctions tf18 = transfer_functions(a, compute_trim(a, {18.0, 0.0, kInf}));
  EXPECT_NEAR(tf18.a_phi2 / tf.a_phi2, (18.0 * 18.0) / 225.0, 1e-9);
}

TEST(Control, SurfacesMoveTheAircraftTheRightWay) {
  const Airframe a = zagi_airframe();
  RigidBodyModel model(a);
  ASSERT_EQ(model.reset(ic_at(15.0), Vec3::Zero()), "");
  const ControlSurfaces trim = model.trim_surfaces();

  ControlSurfaces right = trim;
  right.aileron_rad += 5.0 * kDeg;
  RigidBodyModel roll = model;
  for (int i = 0; i < 20; ++i) roll.step(hold(right), Vec3::Zero(), kDt);
  EXPECT_GT(roll.state().body_rates_radps.x(), 0.05);
  EXPECT_GT(roll.state().roll_rad, 0.0);

  ControlSurfaces up = trim;
  up.elevator_rad -= 5.0 * kDeg;  // trailing edge up: nose up
  RigidBodyModel pitch = model;
  for (int i = 0; i < 10; ++i) pitch.step(hold(up), Vec3::Zero(), kDt);
  EXPECT_GT(pitch.state().body_rates_radps.y(), 0.05);

  ControlSurfaces more = trim;
  more.throttle = 1.0;
  RigidBodyModel faster = model;
  for (int i = 0; i < 100; ++i) faster.step(hold(more), Vec3::Zero(), kDt);
  EXPECT_GT(faster.state().airspeed_mps, 15.2);
}

TEST(Control, CommandsAreClampedToTheAirframeLimits) {
  const Airframe a = zagi_airframe();
  RigidBodyModel model(a);
  ASSERT_EQ(model.reset(ic_at(15.0), Vec3::Zero()), "");
  ControlSurfaces wild{-1.5, 1.5, 0.7, 3.0};
  ControlSurfaces limited{-a.elevator_limit_rad, a.aileron_limit_rad, 0.0, 1.0};
  RigidBodyModel m1 = model, m2 = model;
  for (int i = 0; i < 50; ++i) {
    m1.step(hold(wild), Vec3::Zero(), kDt);
    m2.step(hold(limited), Vec3::Zero(), kDt);
  }
  EXPECT_EQ(m1.raw_state(), m2.raw_state());
  EXPECT_EQ(m1.state().throttle, 1.0);
  ControlSurfaces reverse{0.0, 0.0, 0.0, -1.0};
  m1.step(hold(reverse), Vec3::Zero(), kDt);
  EXPECT_EQ(m1.state().throttle, 0.0);
}


// The climb envelope is where trims stop existing (or stop being flyable within the pitch
// limit): one just inside each edge, none just beyond it.
TEST(ClimbEnvelope, EdgesAreWhereTrimsStopExisting) {
  const double one_deg = std::numbers::pi / 180.0;
  for (const auto& [a, airspeed] : {std::pair{aerosonde_airframe(), 25.0}, std::pair{ultrastick25e_airframe(), 18.0}}) {
    for (const double pitch_limit : {20.0 * one_deg, std::numeric_limits<double>::infinity()}) {
      const ClimbEnvelope e = climb_envelope(a, airspeed, pitch_limit);
      ASSERT_TRUE(e.why.empty()) << e.why;
      const auto holds = [&](double gamma) {
        const TrimResult t = compute_trim(a, {airspeed, gamma, 0.0});
        return t.ok && std::abs(t.pitch_rad) <= pitch_limit;
      };
      EXPECT_GT(e.max_climb_rad, 2.0 * one_deg) << a.name;
      EXPECT_GT(e.max_descent_rad, 2.0 * one_deg) << a.name;
      EXPECT_TRUE(holds(e.max_climb_rad - 0.1 * one_deg)) << a.name;
      EXPECT_TRUE(holds(-(e.max_descent_rad - 0.1 * one_deg))) << a.name;
      if (e.max_climb_rad < 79.0 * one_deg) {
        EXPECT_FALSE(holds(e.max_climb_rad + 0.5 * one_deg)) << a.name;
      }
      if (e.max_descent_rad < 79.0 * one_deg) {
        EXPECT_FALSE(holds(-(e.max_descent_rad + 0.5 * one_deg))) << a.name;
      }
      if (std::isfinite(pitch_limit)) {
        EXPECT_LT(e.max_climb_rad, pitch_limit) << a.name;
      }
      std::printf("%s at %.0f m/s, pitch within %.0f deg: climbs %.1f deg, descends %.1f deg\n", a.name.c_str(), airspeed,
                  pitch_limit / one_deg, e.max_climb_rad / one_deg, e.max_descent_rad / one_deg);
    }
  }
  // Too slow to fly level at all: no envelope, and why.
  const ClimbEnvelope slow = climb_envelope(aerosonde_airframe(), 5.0);
  EXPECT_EQ(slow.max_climb_rad, 0.0);
  EXPECT_FALSE(slow.why.empty());
}

// The steepest level turn: where a trim stops existing short of the angle-of-attack stop.
TEST(SustainedBank, IsWhereALevelTurnStopsTrimmingShortOfTheStallStop) {
  const double one_deg = std::numbers::pi / 180.0;
  for (const auto& [a, airspeed] : {std::pair{aerosonde_airframe(), 15.0}, std::pair{aerosonde_airframe(), 20.0},
                                    std::pair{ultrastick25e_airframe(), 12.0}, std::pair{ultrastick25e_airframe(), 14.0},
                                    std::pair{zagi_airframe(), 16.0}}) {
    const double alpha_max = a.alpha0_rad - 3.0 * one_deg;
    const double bank = sustained_bank_rad(a, airspeed, alpha_max, 80.0 * one_deg);
    const auto holds = [&](double phi) {
      const TrimResult t = compute_trim(a, {airspeed, 0.0, airspeed * airspeed / (9.81 * std::tan(phi))});
      return t.ok && t.alpha_rad <= alpha_max;
    };
    ASSERT_GT(bank, 5.0 * one_deg) << a.name << " at " << airspeed;
    ASSERT_LT(bank, 79.0 * one_deg) << a.name << " at " << airspeed;
    EXPECT_TRUE(holds(bank - 0.1 * one_deg)) << a.name << " at " << airspeed;
    EXPECT_FALSE(holds(bank + 0.5 * one_deg)) << a.name << " at " << airspeed;
  }
  // Measured: the Aerosonde holds 58.6 deg at 20 m/s (above the autopilot's 55 deg limit) but
  // 21.4 deg at 15 m/s; faster, steeper.
  const auto aerosonde = [&](double v) {
    return sustained_bank_rad(aerosonde_airframe(), v, aerosonde_airframe().alpha0_rad - 3.0 * one_deg, 80.0 * one_deg);
  };
  EXPECT_NEAR(aerosonde(20.0) / one_deg, 58.6, 0.2);
  EXPECT_NEAR(aerosonde(15.0) / one_deg, 21.4, 0.2);
  EXPECT_LT(aerosonde(15.0), aerosonde(20.0));
  EXPECT_LT(aerosonde(20.0), aerosonde(25.0));
  // Capped at the bank asked for, and 0 where not even level flight trims.
  EXPECT_EQ(sustained_bank_rad(aerosonde_airframe(), 25.0, 0.4, 30.0 * one_deg), 30.0 * one_deg);
  EXPECT_EQ(sustained_bank_rad(aerosonde_airframe(), 5.0, 0.4, 30.0 * one_deg), 0.0);
}
}  // namespace
}  // namespace mavoid::aircraft
