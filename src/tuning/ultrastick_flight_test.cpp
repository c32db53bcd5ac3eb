// The autopilot flying the 6-DOF Ultra Stick 25e (ultrastick25e_airframe: 1.26 m span, 1.79 kg,
// with a rudder and a measured propeller) at 17 m/s, with the gains design_gains() computes from
// the trim's transfer functions, as autopilot_6dof_test.cpp does for the Aerosonde. Its inner
// loops are fast (roll 17 rad/s, pitch 28 rad/s against the Aerosonde's 6.5 and 6.6), so the
// course and altitude loops sit at their ceilings (AutopilotParams::course_max_natural_freq_radps
// and altitude_max_natural_freq_radps, 1 rad/s) instead of W below the loop inside. First each
// loop is flown on its own as a step response, closed round the RigidBodyModel with the laws of
// autopilot.cpp acting on the true state, and the trimmed turn is held open loop; then the whole
// Autopilot flies lines, kappa corners and the end-of-mission orbit, with perfect readings and
// with the simulator's noisy sensors (SensorSuite at its default noise), which outer loops W
// below these inner loops chase.
//
// Hard turns at the default 55 deg roll limit lean on the autopilot's stall protection and yaw
// damper (AutopilotParams::stall_margin_rad, dutch_roll_damping_min; either alone is enough
// here). Without both, the 90 deg course step below stalled: rolled to 55 deg in 0.4 s, the
// aircraft sinks a metre, which at kp_altitude = 10 deg of pitch per metre puts the pitch
// command at its 20 deg limit; the pitch error past e_theta^max = 10 deg then held the elevator
// at its -25 deg stop, where this airframe trims at alpha 19.1 deg, beyond alpha0 = 17.2 deg,
// and it spiralled down at 15 m/s (282 m lost in 20 s), though a 55 deg turn trims at alpha
// 9.4 deg.
//
// The numbers in the comments were measured on this airframe with these gains (release build,
// 10 ms steps); the thresholds leave margin above them (about 1.5 times a measured time, a few
// per cent over a measured overshoot) but fail if a loop degrades materially.
#include <gtest/gtest.h>

#include "step_response.hpp"
#include "closed_loops.hpp"
#include "test_readings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mavoid/planning/kappa.hpp"
#include "mavoid/aircraft/airframe.hpp"
#include "mavoid/flight/autopilot.hpp"
#include "mavoid/tuning/gains.hpp"
#include "mavoid/aircraft/rigid_body.hpp"
#include "mavoid/aircraft/sensors.hpp"

namespace mavoid::tuning {
namespace {

// Closed-loop tests: the flight software flying the simulated aircraft's models.
using namespace aircraft;  // NOLINT(google-build-using-namespace)
using namespace flight;    // NOLINT(google-build-using-namespace)

using geometry::deg_to_rad;
using geometry::kPi;
using testing::perfect_readings;

double to_deg(double rad) { return rad * 180.0 / kPi; }

constexpr double kDt = 0.01;         // s, the simulation's fixed step
constexpr double kStartAlt = 100.0;  // m
constexpr double kG = 9.81;          // m/s^2, as design_gains uses
constexpr double kVa = 17.0;         // m/s

// Airframe, trim, transfer functions and gains at one airspeed.
struct Design {
  Airframe airframe;
  AutopilotParams params;
  TrimResult trim;
  TransferFunctions tf;
  AutopilotGains gains;
  Design(Airframe a, double airspeed_mps) : airframe(std::move(a)) {
    params.airspeed_mps = airspeed_mps;
    trim = compute_trim(airframe, {airspeed_mps, 0.0, 0.0});
    tf = transfer_functions(airframe, trim);
    gains = design_gains(params, tf, trim.surfaces, trim.pitch_rad, airframe);
  }
  // The inner loops' natural frequencies as design_gains places them (eqs. 6.7 and 6.22).
  [[nodiscard]] double wn_roll() const {
    return std::sqrt(std::abs(tf.a_phi2) * airframe.aileron_limit_rad / params.roll_error_max_rad);
  }
  [[nodiscard]] double wn_pitch() const {
    return std::sqrt(tf.a_theta2 + airframe.elevator_limit_rad / params.pitch_error_max_rad * std::abs(tf.a_theta3));
  }
};
const Design& stick() {
  static const Design d(ultrastick25e_airframe(), kVa);
  return d;
}

// The course (eqs. 6.12-6.13) and altitude (eqs. 6.26-6.27) gains for natural frequencies
// wn_course and wn_alt, and that a design has them.
void expect_outer_loops_at(const Design& d, double wn_course, double wn_alt, const std::string& which) {
  const AutopilotParams& p = d.params;
  const double va = p.airspeed_mps, dc = d.gains.pitch_dc_gain;
  EXPECT_NEAR(d.gains.kp_course, 2.0 * p.course_damping * wn_course * va / kG, 1e-12) << which;
  EXPECT_NEAR(d.gains.ki_course, wn_course * wn_course * va / kG, 1e-12) << which;
  EXPECT_NEAR(d.gains.kp_altitude, 2.0 * p.altitude_damping * wn_alt / (dc * va), 1e-12) << which;
  EXPECT_NEAR(d.gains.ki_altitude, wn_alt * wn_alt / (dc * va), 1e-12) << which;
}

// The Ultra Stick's loops (closed_loops.hpp) at the simulation's step, holding the start's
// altitude and the airspeed by default.
struct Loops : testing::ClosedLoops {
  Loops() : ClosedLoops(stick().gains, stick().params, kDt) {}
  ControlSurfaces hold(const AircraftState& s, double altitude_cmd = kStartAlt, double airspeed_cmd = kVa) {
    return ClosedLoops::hold(s, altitude_cmd, airspeed_cmd);
  }
};

// The Ultra Stick reset in trimmed level flight northbound at kStartAlt, still air.
struct Plane {
  RigidBodyModel model{stick().airframe};
  Plane() { EXPECT_EQ(model.reset({{0, 0, -kStartAlt}, 0.0, kVa, 0.0}, Vec3::Zero()), ""); }
  void step(const ControlSurfaces& u) {
    ActuatorCommands c;
    c.surfaces = u;
    model.step(c, Vec3::Zero(), kDt);
  }
  [[nodiscard]] const AircraftState& s() const { return model.state(); }
};

using testing::StepResponse;  // sampled every 10 ms, the step here

// The Autopilot closed round the rigid body, with perfect readings or, given a seed, the
// simulator's sensors at their default noise, sampled as sim::Simulation::step does (the true
// state before each step; flat ground at altitude 0 for the rangefinder).
struct AutopilotFlight {
  RigidBodyModel model{stick().airframe};
  Autopilot autopilot;
  std::optional<SensorSuite> sensors;
  ActuatorCommands last_commands;
  double max_alpha = -std::numeric_limits<double>::infinity();
  explicit AutopilotFlight(const AutopilotParams& p = stick().params, std::optional<std::uint64_t> seed = {})
      : autopilot(p, stick().gains) {
    autopilot.arm(true);  // the aircraft starts in the air
    if (seed) sensors.emplace(SensorParams{}, *seed);
  }
  // Loads the mission and puts the aircraft at `start` in trimmed level flight on `course_rad`.
  void start(const std::vector<Vec3>& waypoints, const planning::FlightConstraints& fc, const Vec3& start_ned,
             double course_rad) {
    ASSERT_EQ(autopilot.load_mission(waypoints, fc), "");
    ASSERT_EQ(model.reset({start_ned, course_rad, kVa, 0.0}, Vec3::Zero()), "");
  }
  void run(double seconds, const std::function<void(const AircraftState&)>& each = {}) {
    const int n = static_cast<int>(std::round(seconds / kDt));
    for (int i = 0; i < n; ++i) {
      const SensorReadings r = sensors ? sensors->sample(model.state(), 0.0) : perfect_readings(model.state());
      last_commands = autopilot.update(r, kDt);
      model.step(last_commands, Vec3::Zero(), kDt);
      max_alpha = std::max(max_alpha, model.state().alpha_rad);
      if (each) each(model.state());
    }
  }
};

const std::vector<Vec3> kLongLine{{-500, 0, -kStartAlt}, {50000, 0, -kStartAlt}};  // northbound along east 0
const std::vector<Vec3> kOrbitAtOrigin{{-1, 0, -kStartAlt}, {0, 0, -kStartAlt}};    // finished at once: orbit (0, 0)

// ------------------------------------------------------------------------------ design, trim

// Stall protection: the nose-up stop is where the pitch-moment balance trims at alpha0 - 3 deg,
// never within 2 deg of the trim elevator, and on whichever side nose-up is.
TEST(UltraStickDesign, StallStopLeavesNoseUpAuthorityOnTheElevatorsNoseUpSide) {
  const Design& d = stick();
  const Airframe& a = d.airframe;
  const double alpha_max = a.alpha0_rad - d.params.stall_margin_rad;
  EXPECT_NEAR(a.c_m0 + a.c_m_alpha * alpha_max + a.c_m_delta_e * d.gains.elevator_min_rad, 0.0, 1e-12);
  EXPECT_NEAR(to_deg(d.gains.elevator_min_rad), -18.47, 0.01);
  EXPECT_EQ(d.gains.elevator_max_rad, a.elevator_limit_rad);
  // At 12 m/s (trim elevator -14.4 deg) a 6 deg margin would put the stop at -14.5 deg: it is
  // held 2 deg nose-up of the trim instead.
  {
    AutopilotParams p;
    p.airspeed_mps = 12.0;
    p.stall_margin_rad = deg_to_rad(6.0);
    const TrimResult t = compute_trim(a, {12.0, 0.0, 0.0});
    ASSERT_TRUE(t.ok) << t.message;
    const AutopilotGains g = design_gains(p, transfer_functions(a, t), t.surfaces, t.pitch_rad, a);
    EXPECT_NEAR(g.elevator_min_rad, t.surfaces.elevator_rad - deg_to_rad(2.0), 1e-12);
  }
  // An airframe whose elevator is signed the other way (nose-up positive) gets its stop there.
  {
    Airframe flipped = a;
    flipped.c_m_delta_e = -a.c_m_delta_e;
    flipped.c_l_delta_e = -a.c_l_delta_e;
    flipped.c_d_delta_e = -a.c_d_delta_e;
    const TrimResult t = compute_trim(flipped, {kVa, 0.0, 0.0});
    ASSERT_TRUE(t.ok) << t.message;
    EXPECT_NEAR(t.surfaces.elevator_rad, -d.trim.surfaces.elevator_rad, 1e-9);
    const AutopilotGains g = design_gains(d.params, transfer_functions(flipped, t), t.surfaces, t.pitch_rad, flipped);
    EXPECT_NEAR(g.elevator_max_rad, -d.gains.elevator_min_rad, 1e-12);
    EXPECT_EQ(g.elevator_min_rad, -a.elevator_limit_rad);
  }
}

TEST(UltraStickDesign, TrimAndGainsAtSeventeenMetresPerSecond) {
  const Design& d = stick();
  ASSERT_TRUE(d.trim.ok) << d.trim.message;
  EXPECT_EQ(d.airframe.name, "ultrastick25e");
  EXPECT_NEAR(d.tf.airspeed_mps, kVa, 1e-9);
  // airframe.cpp: "At 17 m/s it trims at alpha 5.5 deg, elevator -7.0 deg, throttle 0.61".
  EXPECT_NEAR(to_deg(d.trim.alpha_rad), 5.5, 0.05);
  EXPECT_NEAR(to_deg(d.trim.surfaces.elevator_rad), -7.0, 0.05);
  EXPECT_NEAR(d.trim.surfaces.throttle, 0.61, 0.005);
  // Measured: the propeller's torque is trimmed with 0.46 deg of aileron, and 0.04 deg of rudder.
  EXPECT_GT(d.trim.surfaces.aileron_rad, 0.0);
  EXPECT_LT(std::abs(d.trim.surfaces.aileron_rad), deg_to_rad(1));
  EXPECT_LT(std::abs(d.trim.surfaces.rudder_rad), deg_to_rad(0.2));
  // The signs the loops rely on: aileron rolls right, trailing-edge-down elevator pitches down,
  // throttle speeds up.
  EXPECT_GT(d.tf.a_phi2, 0.0);
  EXPECT_LT(d.tf.a_theta3, 0.0);
  EXPECT_GT(d.tf.a_v2, 0.0);
  EXPECT_GT(d.gains.kp_roll, 0.0);
  EXPECT_GT(d.gains.kd_roll, 0.0);
  EXPECT_LT(d.gains.kp_pitch, 0.0);
  EXPECT_LT(d.gains.kd_pitch, 0.0);
  EXPECT_GT(d.gains.kp_altitude, 0.0);
  EXPECT_GT(d.gains.kp_throttle, 0.0);
  // Measured: roll loop 16.99 rad/s, pitch loop 30.45 rad/s, K_theta_DC 0.703 (eq. 6.24), with
  // e_theta^max 8 deg (28.23 rad/s and 0.654 with the book's 10).
  EXPECT_NEAR(d.wn_roll(), 17.0, 0.5);
  EXPECT_NEAR(d.wn_pitch(), 30.45, 0.5);
  const double dc = d.gains.kp_pitch * d.tf.a_theta3 / (d.tf.a_theta2 + d.gains.kp_pitch * d.tf.a_theta3);
  EXPECT_NEAR(d.gains.pitch_dc_gain, dc, 1e-12);
  EXPECT_NEAR(d.gains.pitch_dc_gain, 0.703, 0.01);
}

TEST(UltraStickDesign, OuterLoopCeilingsBindOnTheUltraStickButNotOnTheAerosonde) {
  const Design& d = stick();
  const double w_course = d.params.course_bandwidth_separation, w_alt = d.params.altitude_bandwidth_separation;
  ASSERT_EQ(d.params.course_max_natural_freq_radps, 1.0);
  ASSERT_EQ(d.params.altitude_max_natural_freq_radps, 1.0);
  // Measured: W below the inner loops would be 2.12 rad/s (course) and 2.82 rad/s (altitude).
  EXPECT_GT(d.wn_roll() / w_course, 2.0);
  EXPECT_GT(d.wn_pitch() / w_alt, 2.5);
  expect_outer_loops_at(d, 1.0, 1.0, "ultrastick25e at 17 m/s");

  // The Aerosonde at its default 20 m/s: W below its inner loops (0.81 and 0.66 rad/s,
  // measured) is under the ceilings, and its gains are the uncapped formulas.
  const Design a(aerosonde_airframe(), 20.0);
  ASSERT_TRUE(a.trim.ok) << a.trim.message;
  const double wn_course = a.wn_roll() / w_course, wn_alt = a.wn_pitch() / w_alt;
  EXPECT_LT(wn_course, 0.9 * a.params.course_max_natural_freq_radps);
  EXPECT_LT(wn_alt, 0.9 * a.params.altitude_max_natural_freq_radps);
  expect_outer_loops_at(a, wn_course, wn_alt, "aerosonde at 20 m/s");
}

TEST(UltraStickLoops, TrimWithTrimSurfacesHeldFliesLevelForTenSeconds) {
  const Design& d = stick();
  Plane plane;
  const AircraftState s0 = plane.s();
  ASSERT_NEAR(s0.airspeed_mps, kVa, 1e-9);
  double dv = 0, dh = 0, droll = 0, dpitch = 0, dyaw = 0, dbeta = 0;
  for (int i = 0; i < 1000; ++i) {
    plane.step(d.trim.surfaces);
    const AircraftState& s = plane.s();
    dv = std::max(dv, std::abs(s.airspeed_mps - s0.airspeed_mps));
    dh = std::max(dh, std::abs(s.altitude_m() - s0.altitude_m()));
    droll = std::max(droll, std::abs(s.roll_rad - s0.roll_rad));
    dpitch = std::max(dpitch, std::abs(s.pitch_rad - s0.pitch_rad));
    dyaw = std::max(dyaw, std::abs(geometry::wrap_pi(s.yaw_rad - s0.yaw_rad)));
    dbeta = std::max(dbeta, std::abs(s.beta_rad));
  }
  // Measured: every deviation below 6e-12 (the trim is an exact equilibrium of the RK4 model).
  EXPECT_LT(dv, 1e-6) << "airspeed drift in m/s";
  EXPECT_LT(dh, 1e-4) << "altitude drift in m";
  EXPECT_LT(droll, 1e-6) << "roll drift in rad";
  EXPECT_LT(dpitch, 1e-6) << "pitch drift in rad";
  EXPECT_LT(dyaw, 1e-6) << "yaw drift in rad";
  EXPECT_LT(dbeta, 1e-6) << "sideslip in rad";
  EXPECT_NEAR(plane.s().position_ned_m.x(), 10.0 * kVa, 1e-3) << "10 s at 17 m/s northbound";
  EXPECT_NEAR(plane.s().position_ned_m.y(), 0.0, 1e-6);
}

// What the Zagi cannot do (rigid_body_test ZagiTurnsNeedLargeSideslip): hold a banked turn
// coordinated, with the trim's surfaces alone.
TEST(UltraStickLoops, TrimmedFiftyMetreTurnIsHeldOpenLoopWithTheTrimSurfaces) {
  const Design& d = stick();
  for (const double radius : {50.0, -50.0}) {
    const std::string which = radius > 0 ? "right turn" : "left turn";
    const TrimResult t = compute_trim(d.airframe, {kVa, 0.0, radius});
    ASSERT_TRUE(t.ok) << which << ": " << t.message;
    RigidBodyState x = t.state;
    x[2] = -kStartAlt;  // p_d
    RigidBodyModel model(d.airframe);
    model.set_raw_state(x, Vec3::Zero());
    const AircraftState s0 = model.state();
    const Vec2 p0 = s0.position_ned_m.head<2>();
    const Vec2 v0 = s0.velocity_ned_mps.head<2>().normalized();
    const Vec2 centre = p0 + radius * Vec2{-v0.y(), v0.x()};
    const double coordinated = std::atan(kVa * kVa / (kG * radius));
    double droll = 0, max_beta = 0, dr = 0, dh = 0, dv = 0, turned = 0, last_course = s0.course_rad();
    ActuatorCommands c;
    c.surfaces = t.surfaces;
    for (int i = 0; i < 1000; ++i) {  // 10 s, a little over half a circle
      model.step(c, Vec3::Zero(), kDt);
      const AircraftState& s = model.state();
      droll = std::max(droll, std::abs(s.roll_rad - t.roll_rad));
      max_beta = std::max(max_beta, std::abs(s.beta_rad));
      dr = std::max(dr, std::abs((s.position_ned_m.head<2>() - centre).norm() - std::abs(radius)));
      dh = std::max(dh, std::abs(s.altitude_m() - kStartAlt));
      dv = std::max(dv, std::abs(s.airspeed_mps - kVa));
      turned += geometry::wrap_pi(s.course_rad() - last_course);
      last_course = s.course_rad();
    }
    const double rate = turned / 10.0;
    // Measured: trim bank 30.69 deg right, 30.71 deg left (coordinated: 30.51 deg), no sideslip
    // (the rudder trims it: -0.73 deg right, +0.81 deg left, the propeller's torque making the
    // difference); held for 10 s the roll, sideslip, radius and altitude move by under 1e-9.
    EXPECT_NEAR(t.roll_rad, coordinated, deg_to_rad(1)) << which;
    EXPECT_EQ(t.beta_rad, 0.0) << which;
    EXPECT_LT(std::abs(t.surfaces.rudder_rad), deg_to_rad(1)) << which;
    EXPECT_LT(droll, deg_to_rad(1)) << which << ": roll drift " << to_deg(droll) << " deg";
    EXPECT_LT(max_beta, deg_to_rad(0.5)) << which << ": sideslip " << to_deg(max_beta) << " deg";
    EXPECT_NEAR(rate, kVa / radius, 0.01 * std::abs(kVa / radius)) << which << ": turn rate in rad/s";
    EXPECT_LT(dr, 0.5) << which << ": radius error in m";
    EXPECT_LT(dh, 0.5) << which << ": altitude drift in m";
    EXPECT_LT(dv, 0.1) << which << ": airspeed drift in m/s";
  }
}

// ------------------------------------------------------------------------------ inner loops

TEST(UltraStickLoops, RollHoldReachesAThirtyDegreeStepQuickly) {
  const Design& d = stick();
  for (const double sign : {1.0, -1.0}) {
    Plane plane;
    Loops loops;
    const double phi_c = sign * deg_to_rad(30);
    StepResponse r(0.0, phi_c, deg_to_rad(2));
    double max_aileron = 0.0;
    for (int i = 0; i < 500; ++i) {  // 5 s, altitude and airspeed held
      ControlSurfaces u = loops.hold(plane.s());
      u.aileron_rad = loops.aileron(phi_c, plane.s());
      max_aileron = std::max(max_aileron, std::abs(u.aileron_rad));
      plane.step(u);
      r.add(plane.s().time_s, plane.s().roll_rad);
    }
    const std::string which = sign > 0 ? "right" : "left";
    // e_phi^max = 30 deg: the step asks for the full aileron at once. About the trim's 0.46 deg
    // (the propeller's torque) that is the 25 deg stop to the right, 24.5 deg to the left.
    const double first = std::abs(d.gains.trim.aileron_rad + d.gains.kp_roll * (phi_c - d.trim.roll_rad));
    EXPECT_NEAR(max_aileron, std::min(d.gains.aileron_limit_rad, first), 1e-12) << which;
    // Measured: 90 % at 0.21 s, overshoot 1.8 %, within 2 deg from 0.24 s; 30.33 deg right and
    // -30.37 deg left at 5 s.
    EXPECT_LT(r.rise90_s, 0.32) << which << " rise time " << r.rise90_s;
    EXPECT_LT(r.overshoot, 0.05) << which << " overshoot " << r.overshoot;
    EXPECT_LT(r.settle_s, 0.36) << which << " settling time " << r.settle_s;
    EXPECT_NEAR(to_deg(r.last), to_deg(phi_c), 1.0) << which;
  }
}

TEST(UltraStickLoops, CourseHoldTurnsNinetyDegreesWithTheRollLoopInside) {
  const Design& d = stick();
  for (const double sign : {1.0, -1.0}) {
    Plane plane;
    Loops loops;
    const double chi_c = sign * kPi / 2;
    StepResponse r(0.0, chi_c, deg_to_rad(2));
    double max_roll = 0, max_beta = 0, max_dh = 0, v_dev = 0, max_alpha = -kPi, min_elevator = 0;
    for (int i = 0; i < 2000; ++i) {  // 20 s
      const AircraftState& s = plane.s();
      ControlSurfaces u = loops.hold(s);
      u.aileron_rad = loops.aileron(loops.roll_cmd(chi_c, s), s);
      min_elevator = std::min(min_elevator, u.elevator_rad);
      plane.step(u);
      const AircraftState& n = plane.s();
      r.add(n.time_s, n.course_rad());
      max_roll = std::max(max_roll, std::abs(n.roll_rad));
      max_beta = std::max(max_beta, std::abs(n.beta_rad));
      max_alpha = std::max(max_alpha, n.alpha_rad);
      max_dh = std::max(max_dh, std::abs(n.altitude_m() - kStartAlt));
      v_dev = std::max(v_dev, std::abs(n.airspeed_mps - kVa));
    }
    const std::string which = sign > 0 ? "right" : "left";
    // Measured, right and left alike: 90 % at 1.74 s, overshoot 1.1 %, within 2 deg from 1.92 s.
    EXPECT_LT(r.rise90_s, 2.6) << which << " rise time " << r.rise90_s;
    EXPECT_LT(r.overshoot, 0.05) << which << " overshoot " << r.overshoot;
    EXPECT_LT(r.settle_s, 2.9) << which << " settling time " << r.settle_s;
    EXPECT_NEAR(to_deg(r.last), to_deg(chi_c), 0.1) << which;
    // The 90 deg error asks for more bank than allowed: the command rides the 55 deg limit, and
    // the roll peaks at 55.9 deg right, 56.3 deg left.
    EXPECT_NEAR(loops.max_abs_roll_cmd, d.params.roll_limit_rad, 1e-12) << which;
    EXPECT_LT(max_roll, d.params.roll_limit_rad + deg_to_rad(3)) << which << " max roll " << to_deg(max_roll);
    // Measured: the pitch loop asks for more nose-up than the stall protection gives (the
    // elevator sits at its -18.5 deg, not the -25 deg stop), alpha peaks at 11.95 deg; altitude
    // within 0.82 m, airspeed within 0.55 m/s, sideslip up to 9.5 deg in the roll-in.
    EXPECT_NEAR(min_elevator, d.gains.elevator_min_rad, 1e-12) << which;
    EXPECT_GT(d.gains.elevator_min_rad, -d.gains.elevator_limit_rad) << which;
    EXPECT_LT(max_alpha, d.airframe.alpha0_rad - deg_to_rad(3)) << which << " alpha " << to_deg(max_alpha);
    EXPECT_LT(max_dh, 1.25) << which << " altitude lost or gained in the turn";
    EXPECT_LT(v_dev, 0.85) << which << " airspeed deviation in the turn";
    EXPECT_LT(max_beta, deg_to_rad(12)) << which << " sideslip " << to_deg(max_beta) << " deg";
  }
}

TEST(UltraStickLoops, PitchHoldSettlesWithTheDesignedSteadyStateError) {
  const Design& d = stick();
  for (const double step_deg : {5.0, -5.0}) {
    Plane plane;
    Loops loops;
    const double theta0 = d.trim.pitch_rad, step = deg_to_rad(step_deg);
    std::vector<double> dtheta;
    for (int i = 0; i < 500; ++i) {  // 5 s, throttle held at trim
      ControlSurfaces u = d.trim.surfaces;
      u.aileron_rad = loops.aileron(0.0, plane.s());
      u.elevator_rad = loops.elevator(theta0 + step, plane.s());
      plane.step(u);
      dtheta.push_back(plane.s().pitch_rad - theta0);
    }
    const double final_value = dtheta.back();
    StepResponse r(0.0, final_value, 0.1 * std::abs(step));  // settling: within 10 % of the step
    for (std::size_t i = 0; i < dtheta.size(); ++i) r.add(static_cast<double>(i + 1) * kDt, dtheta[i]);
    const double gain = final_value / step;
    const std::string which = step_deg > 0 ? "up" : "down";
    // Measured: up, settles at 4.40 deg (gain 0.880), within 0.5 deg of it from 0.20 s, 9.3 %
    // over it at the peak; down, at -4.52 deg (gain 0.904), from 0.24 s, 6.5 % over.
    EXPECT_LT(r.settle_s, 0.36) << which << " settling time " << r.settle_s;
    EXPECT_LT(r.overshoot, 0.14) << which << " overshoot over the steady state " << r.overshoot;
    // The designed steady-state gain, K_theta_DC = 0.654 (eq. 6.24, theta taken as alpha), is a
    // lower bound: part of the pitch goes into climb, so alpha and the restoring moment rise
    // less than the pitch.
    EXPECT_GT(gain, d.gains.pitch_dc_gain) << which << " steady-state gain " << gain;
    EXPECT_LT(gain, 1.0) << which << " steady-state gain " << gain;
    EXPECT_NEAR(gain, 0.89, 0.05) << which << " steady-state gain " << gain;
  }
}

TEST(UltraStickLoops, AltitudeHoldClimbsAndDescendsTwentyMetres) {
  struct Case {
    double step_m, rise_max_s, overshoot_max, settle_max_s, airspeed_dev_max;
  };
  // Measured, with the climb-rate feedback (2) and e_theta^max 8 deg: +20 m: 90 % at 4.76 s,
  //   overshoot 5.1 %, within 1 m from 7.44 s, airspeed within 0.79 m/s.
  //           -20 m: 90 % at 2.83 s, overshoot 7.5 %, within 1 m from 6.52 s, airspeed up to
  //   2.71 m/s over (the throttle at 0 does not hold it). The book's loop: 4.94 s and 2.82 s
  //   to within 1 m, overshoot 2.9 % and 3.5 %.
  for (const Case c : {Case{20.0, 7.0, 0.07, 8.0, 1.5}, Case{-20.0, 4.0, 0.09, 7.0, 4.0}}) {
    Plane plane;
    Loops loops;
    const double h_c = kStartAlt + c.step_m;
    StepResponse r(kStartAlt, h_c, 1.0);
    double v_dev = 0.0, max_roll = 0.0;
    for (int i = 0; i < 2000; ++i) {  // 20 s
      plane.step(loops.hold(plane.s(), h_c));
      r.add(plane.s().time_s, plane.s().altitude_m());
      v_dev = std::max(v_dev, std::abs(plane.s().airspeed_mps - kVa));
      max_roll = std::max(max_roll, std::abs(plane.s().roll_rad));
    }
    const std::string which = c.step_m > 0 ? "climb" : "descent";
    EXPECT_LT(r.rise90_s, c.rise_max_s) << which << " rise time " << r.rise90_s;
    EXPECT_LT(r.overshoot, c.overshoot_max) << which << " overshoot " << r.overshoot;
    EXPECT_LT(r.settle_s, c.settle_max_s) << which << " settling time (1 m) " << r.settle_s;
    EXPECT_NEAR(r.last, h_c, 0.05) << which;
    EXPECT_LT(v_dev, c.airspeed_dev_max) << which << " airspeed deviation " << v_dev;
    EXPECT_LT(max_roll, deg_to_rad(1)) << which << ": the roll loop holds the wings level";
  }
}

TEST(UltraStickLoops, AirspeedHoldWithThrottleSettlesAfterAThreeMetrePerSecondStep) {
  Plane plane;
  Loops loops;
  const double va_c = kVa + 3.0;
  StepResponse r(kVa, va_c, 0.3);
  double max_dh = 0.0, max_throttle = 0.0;
  for (int i = 0; i < 2000; ++i) {  // 20 s, altitude held by pitch
    const ControlSurfaces u = loops.hold(plane.s(), kStartAlt, va_c);
    max_throttle = std::max(max_throttle, u.throttle);
    plane.step(u);
    r.add(plane.s().time_s, plane.s().airspeed_mps);
    max_dh = std::max(max_dh, std::abs(plane.s().altitude_m() - kStartAlt));
  }
  // Measured: the throttle saturates at 1 at once; 90 % at 1.77 s, no overshoot, so within
  // 0.3 m/s from 1.77 s; altitude within 0.17 m.
  EXPECT_EQ(max_throttle, 1.0);
  EXPECT_LT(r.rise90_s, 2.65) << "rise time " << r.rise90_s;
  EXPECT_LT(r.overshoot, 0.05) << "overshoot " << r.overshoot;
  EXPECT_LT(r.settle_s, 2.65) << "settling time (0.3 m/s) " << r.settle_s;
  EXPECT_NEAR(r.last, va_c, 0.02);
  EXPECT_LT(max_dh, 0.5) << "altitude held while the airspeed changes";
}

// The laws the step tests close are the Autopilot's, with this airframe's gains.
TEST(UltraStickAutopilot, InnerLoopsAreTheAutopilotsLaws) {
  AutopilotFlight f;
  planning::FlightConstraints fc;
  f.start(kLongLine, fc, {0, 50, -kStartAlt + 10}, deg_to_rad(40));
  Loops loops;
  double worst_aileron = 0.0, worst_elevator = 0.0, worst_rudder = 0.0, max_rudder_move = 0.0;
  for (int i = 0; i < 500; ++i) {
    const AircraftState before = f.model.state();
    f.run(kDt);
    const AutopilotStatus& st = f.autopilot.status();
    const ControlSurfaces& u = f.last_commands.surfaces;
    worst_aileron = std::max(worst_aileron, std::abs(u.aileron_rad - loops.aileron(st.roll_cmd_rad, before)));
    worst_elevator = std::max(worst_elevator, std::abs(u.elevator_rad - loops.elevator(st.pitch_cmd_rad, before)));
    worst_rudder = std::max(worst_rudder, std::abs(u.rudder_rad - loops.rudder(before)));
    max_rudder_move = std::max(max_rudder_move, std::abs(u.rudder_rad - loops.g.trim.rudder_rad));
  }
  EXPECT_LT(worst_aileron, 1e-12);
  EXPECT_LT(worst_elevator, 1e-12);
  EXPECT_LT(worst_rudder, 1e-12);
  // Measured: the yaw damper moves the rudder up to 5.5 deg from the trim's in this capture.
  EXPECT_GT(max_rudder_move, deg_to_rad(1)) << "the yaw damper moved the rudder";
}

// The yaw damper's sign and effect, through the Autopilot itself: a sideslip kicked into
// straight flight rings on in the airframe's own Dutch roll (zeta 0.14) and dies out with the
// damper (zeta 0.4 by design).
TEST(UltraStickAutopilot, YawDamperDampsAKickedSideslip) {
  struct Ring {
    double gain = 0.0, late_peak_rad = 0.0;
  };
  auto ring = [](double zeta_min) {
    const Design& d = stick();
    AutopilotParams p = d.params;
    p.dutch_roll_damping_min = zeta_min;
    const AutopilotGains g = design_gains(p, d.tf, d.trim.surfaces, d.trim.pitch_rad, d.airframe);
    RigidBodyModel model{d.airframe};
    Autopilot autopilot(p, g);
    autopilot.arm(true);
    planning::FlightConstraints fc;
    EXPECT_EQ(autopilot.load_mission(kLongLine, fc), "");
    EXPECT_EQ(model.reset({{0, 0, -kStartAlt}, 0.0, kVa, 0.0}, Vec3::Zero()), "");
    auto fly = [&](double seconds, double* peak) {
      for (int i = 0; i < static_cast<int>(std::round(seconds / kDt)); ++i) {
        model.step(autopilot.update(perfect_readings(model.state()), kDt), Vec3::Zero(), kDt);
        if (peak != nullptr) *peak = std::max(*peak, std::abs(model.state().beta_rad));
      }
    };
    fly(2.0, nullptr);
    RigidBodyState x = model.raw_state();
    x[4] += kVa * std::sin(deg_to_rad(5.0));  // body v: 5 deg of sideslip
    model.set_raw_state(x, Vec3::Zero());
    Ring r;
    r.gain = g.k_yaw_damper;
    fly(1.5, nullptr);
    fly(2.0, &r.late_peak_rad);  // 1.5-3.5 s after the kick
    return r;
  };
  const Ring undamped = ring(0.0), damped = ring(0.4);
  EXPECT_EQ(undamped.gain, 0.0);
  EXPECT_GT(damped.gain, 0.0);
  // Measured: 1.54 deg still swinging 1.5-3.5 s after the kick without the damper, 0.30 deg with it.
  EXPECT_LT(damped.late_peak_rad, 0.5 * undamped.late_peak_rad)
      << to_deg(damped.late_peak_rad) << " vs " << to_deg(undamped.late_peak_rad);
}

// ---------------------------------------------------------------------- the whole autopilot

TEST(UltraStickAutopilot, ConvergesOntoALineFromAnOffsetAndFromACourseFarOff) {
  struct Case {
    double offset_m, course_deg, capture_max_s, altitude_dev_max_m;
  };
  // Measured: 50 m either side: within 0.5 m of the line from 18.8 s, altitude within 0.74 m;
  //           on the line, 90 deg off either way: within 0.5 m from 16.4 s, altitude within
  //           0.92 m. All four ride the 55 deg roll limit, alpha up to 12.0 deg.
  const double roll_limit = stick().params.roll_limit_rad;
  for (const Case& c : {Case{50, 0, 28, 1.2}, Case{-50, 0, 28, 1.2}, Case{0, 90, 25, 1.4}, Case{0, -90, 25, 1.4}}) {
    AutopilotFlight f;
    planning::FlightConstraints fc;
    f.start(kLongLine, fc, {0, c.offset_m, -kStartAlt}, deg_to_rad(c.course_deg));
    double last_outside = 0.0, max_dh = 0.0, max_roll_cmd = 0.0;
    f.run(40, [&](const AircraftState& s) {
      if (std::abs(s.position_ned_m.y()) > 0.5) last_outside = s.time_s;
      max_dh = std::max(max_dh, std::abs(s.altitude_m() - kStartAlt));
      max_roll_cmd = std::max(max_roll_cmd, std::abs(f.autopilot.status().roll_cmd_rad));
    });
    const std::string which = "offset " + std::to_string(static_cast<int>(c.offset_m)) + " m, course " +
                              std::to_string(static_cast<int>(c.course_deg)) + " deg";
    EXPECT_LT(last_outside, c.capture_max_s) << which << ": within 0.5 m only from " << last_outside << " s";
    EXPECT_LT(std::abs(f.model.state().position_ned_m.y()), 0.05) << which;
    EXPECT_NEAR(geometry::wrap_pi(f.model.state().course_rad()), 0.0, deg_to_rad(0.2)) << which;
    EXPECT_LT(max_dh, c.altitude_dev_max_m) << which << " altitude deviation";
    EXPECT_NEAR(f.model.state().altitude_m(), kStartAlt, 0.1) << which;
    EXPECT_LE(max_roll_cmd, roll_limit) << which;
    EXPECT_LT(f.max_alpha, stick().airframe.alpha0_rad - deg_to_rad(3)) << which;
    EXPECT_FALSE(f.autopilot.status().finished) << which;
  }
}

// Flown corner vs the kappa-trajectory the planner checked, turn radius 50 m (a 30.5 deg bank
// at 17 m/s). Measured worst horizontal distance: kappa 1: 0.23, 0.19, 0.19 m at 60, 90 and
// 120 deg; kappa 0.5: 0.34, 0.35, 0.38 m. Altitude within 0.21 m.
TEST(UltraStickAutopilot, FlownCornerMatchesTheKappaTrajectory) {
  for (const double kappa : {1.0, 0.5}) {
    for (const double turn_deg : {60.0, 90.0, 120.0}) {
      AutopilotFlight f;
      planning::FlightConstraints fc;
      fc.turn_radius_m = 50;
      fc.kappa = kappa;
      const double t = deg_to_rad(turn_deg);
      const std::vector<Vec3> wps{
          {0, 0, -kStartAlt}, {300, 0, -kStartAlt}, {300 + 300 * std::cos(t), 300 * std::sin(t), -kStartAlt}};
      f.start(wps, fc, {0, 0, -kStartAlt}, 0.0);
      const auto planned = planning::flown_path(wps, 50.0, kappa);
      ASSERT_FALSE(planned.empty());
      double worst = 0.0, worst_dh = 0.0;
      f.run(45, [&](const AircraftState& s) {
        if (f.autopilot.status().finished) return;
        const Vec2 p = s.position_ned_m.head<2>();
        double dist = std::numeric_limits<double>::infinity();
        for (const auto& piece : planned)
          dist = std::min(dist, piece.is_arc ? geometry::distance(piece.arc, p) : geometry::distance(piece.segment, p));
        worst = std::max(worst, dist);
        worst_dh = std::max(worst_dh, std::abs(s.altitude_m() - kStartAlt));
      });
      EXPECT_TRUE(f.autopilot.status().finished) << "kappa " << kappa << " turn " << turn_deg;
      EXPECT_LT(worst, 0.6) << "kappa " << kappa << " turn " << turn_deg;
      EXPECT_LT(worst_dh, 0.35) << "kappa " << kappa << " turn " << turn_deg;
    }
  }
}

// ------------------------------------------------------------ with the simulator's noisy sensors

constexpr std::uint64_t kSeeds = 10;  // seeds 1..kSeeds

// A long straight line. Measured over seeds 1-10 (and over 1-40): altitude within 0.53 m
// (0.60), the estimated cross-track within 1.03 m (1.23), the true one always less than the
// navigation error (the GPS drift: up to 3.1 m; 5.9 m), pitch within 7.3 deg of the trim's
// (8.6), roll within 3.8 deg, airspeed within 0.27 m/s (0.35), alpha up to 9.3 deg (10.0).
// With the ceilings lifted (W below the inner loops) the same flights hold the altitude only
// to 1.5-2.4 m with the pitch swinging 20-22 deg about the trim's and the roll out to the
// 55 deg limit; with only the course ceiling lifted the roll reaches 5.5-7.6 deg.
TEST(UltraStickAutopilot, NoisySensorsHoldALongLineOverSeeds) {
  const Design& d = stick();
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    AutopilotFlight f(d.params, seed);
    planning::FlightConstraints fc;
    f.start(kLongLine, fc, {0, 0, -kStartAlt}, 0.0);
    double max_dh = 0, max_y = 0, max_xt = 0, max_dpitch = 0, max_roll = 0, max_nav = 0, max_dv = 0;
    f.run(60, [&](const AircraftState& s) {
      max_dh = std::max(max_dh, std::abs(s.altitude_m() - kStartAlt));
      max_y = std::max(max_y, std::abs(s.position_ned_m.y()));
      max_xt = std::max(max_xt, std::abs(f.autopilot.status().cross_track_m));
      max_dpitch = std::max(max_dpitch, std::abs(s.pitch_rad - d.trim.pitch_rad));
      max_roll = std::max(max_roll, std::abs(s.roll_rad));
      max_dv = std::max(max_dv, std::abs(s.airspeed_mps - kVa));
      max_nav =
          std::max(max_nav, (f.autopilot.estimate().position_ned_m.head<2>() - s.position_ned_m.head<2>()).norm());
    });
    const std::string which = "seed " + std::to_string(seed);
    EXPECT_LT(max_dh, 1.0) << which << " altitude deviation";
    EXPECT_NEAR(f.model.state().altitude_m(), kStartAlt, 1.0) << which;
    EXPECT_LT(max_xt, 1.6) << which << " estimated cross-track";
    EXPECT_LT(max_y, max_nav + 0.5) << which << " true cross-track " << max_y << " m, navigation error " << max_nav;
    EXPECT_LT(max_dpitch, deg_to_rad(12)) << which << " pitch off the trim's by " << to_deg(max_dpitch) << " deg";
    EXPECT_LT(max_roll, deg_to_rad(5.5)) << which << " roll " << to_deg(max_roll) << " deg";
    EXPECT_LT(max_dv, 0.5) << which << " airspeed deviation";
    EXPECT_LT(f.max_alpha, d.airframe.alpha0_rad - deg_to_rad(5)) << which;
    EXPECT_FALSE(f.autopilot.status().finished) << which;
  }
}

// The end-of-mission orbit entered from 300 m out, as SixDofAutopilot.OrbitsTheLastWaypoint-
// AtTheTurnRadius does with perfect readings. Measured over seeds 1-10 (and 1-40): altitude
// within 1.08 m (1.47), pitch within 16.5 deg, alpha up to 12.3 deg (12.5); the estimate within
// 2 m of the circle from 19.9 s (20.1) and within 1.79 m (1.84) over the last 30 s, the truth
// off the circle by at most the navigation error plus 0.89 m (0.89).
TEST(UltraStickAutopilot, NoisySensorsEnterAndHoldTheOrbitOverSeeds) {
  const Design& d = stick();
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    AutopilotFlight f(d.params, seed);
    planning::FlightConstraints fc;
    f.start(kOrbitAtOrigin, fc, {300, 0, -kStartAlt}, 1.0);
    double max_dh = 0, max_pitch = 0, last_outside = 0, max_dr = 0, max_xt = 0, max_nav = 0;
    f.run(60, [&](const AircraftState& s) {
      max_dh = std::max(max_dh, std::abs(s.altitude_m() - kStartAlt));
      max_pitch = std::max(max_pitch, std::abs(s.pitch_rad));
      const double xt = std::abs(f.autopilot.status().cross_track_m);
      if (xt > 2.0) last_outside = s.time_s;
      if (s.time_s > 30) {
        max_dr = std::max(max_dr, std::abs(s.position_ned_m.head<2>().norm() - fc.turn_radius_m));
        max_xt = std::max(max_xt, xt);
        max_nav =
            std::max(max_nav, (f.autopilot.estimate().position_ned_m.head<2>() - s.position_ned_m.head<2>()).norm());
      }
    });
    const std::string which = "seed " + std::to_string(seed);
    ASSERT_TRUE(f.autopilot.status().finished) << which;
    EXPECT_EQ(f.autopilot.status().path_kind, PathKind::kOrbit) << which;
    EXPECT_LT(max_dh, 1.6) << which << " altitude deviation";
    EXPECT_LT(max_pitch, d.params.pitch_limit_rad) << which << " pitch " << to_deg(max_pitch) << " deg";
    EXPECT_LT(f.max_alpha, d.airframe.alpha0_rad - deg_to_rad(3)) << which;
    EXPECT_LT(last_outside, 28.0) << which << ": estimate within 2 m of the circle only from " << last_outside << " s";
    EXPECT_LT(max_xt, 2.5) << which << " estimated radius error over the last 30 s";
    EXPECT_LT(max_dr, max_nav + 1.5) << which << " true radius error " << max_dr << " m, navigation error " << max_nav;
  }
}

}  // namespace
}  // namespace mavoid::tuning
