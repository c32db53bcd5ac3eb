// The autopilot flying the 6-DOF Aerosonde (Beard and McLain appendix E, the default 6-DOF
// airframe) at the default 20 m/s, with the gains design_gains() computes from the trim's
// transfer functions. First each loop of the successive loop closure (Beard and McLain ch. 6) is
// flown on its own as a step response, closed round the RigidBodyModel with the laws of
// autopilot.cpp acting on the true state; then the whole Autopilot (navigation filter, path
// manager, vector-field follower, loops) flies lines, the end-of-mission orbit, kappa corners
// and constant-height legs with perfect sensor readings.
//
// The numbers in the comments were measured on this airframe with these gains (release build,
// 10 ms steps); the thresholds leave margin above them but fail if a loop degrades materially.
#include <gtest/gtest.h>

#include "step_response.hpp"
#include "closed_loops.hpp"
#include "test_readings.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "mavoid/planning/kappa.hpp"
#include "mavoid/aircraft/airframe.hpp"
#include "mavoid/flight/autopilot.hpp"
#include "mavoid/tuning/gains.hpp"
#include "mavoid/aircraft/rigid_body.hpp"

namespace mavoid::tuning {
namespace {

// Closed-loop tests: the flight software flying the simulated aircraft's models.
using namespace aircraft;  // NOLINT(google-build-using-namespace)
using namespace flight;    // NOLINT(google-build-using-namespace)

using geometry::deg_to_rad;
using geometry::kPi;

double to_deg(double rad) { return rad * 180.0 / kPi; }

constexpr double kDt6 = 0.01;       // s, the simulation's fixed step
constexpr double kStartAlt = 100.0;  // m

// Airframe, trim, transfer functions and gains, computed once for the whole file.
struct Design {
  Airframe airframe = aerosonde_airframe();
  AutopilotParams params{};
  TrimResult trim;
  TransferFunctions tf;
  AutopilotGains gains;
  Design() {
    trim = compute_trim(airframe, {params.airspeed_mps, 0.0, 0.0});
    tf = transfer_functions(airframe, trim);
    gains = design_gains(params, tf, trim.surfaces, trim.pitch_rad, airframe);
  }
};
const Design& design() {
  static const Design d;
  return d;
}

using testing::perfect_readings;

// The Aerosonde's loops (closed_loops.hpp) at the simulation's step.
struct Loops : testing::ClosedLoops {
  Loops() : ClosedLoops(design().gains, design().params, kDt6) {}
};

// The Aerosonde reset in trimmed level flight northbound at kStartAlt, still air.
struct Plane {
  RigidBodyModel model{design().airframe};
  Plane() {
    EXPECT_EQ(model.reset({{0, 0, -kStartAlt}, 0.0, design().params.airspeed_mps, 0.0}, Vec3::Zero()), "");
  }
  void step(const ControlSurfaces& u) {
    ActuatorCommands c;
    c.surfaces = u;
    model.step(c, Vec3::Zero(), kDt6);
  }
  [[nodiscard]] const AircraftState& s() const { return model.state(); }
};

using testing::StepResponse;  // sampled every 10 ms, the step here

// The Autopilot closed round the rigid body with perfect readings.
struct AutopilotFlight {
  RigidBodyModel model{design().airframe};
  Autopilot autopilot{design().params, design().gains};
  AutopilotFlight() { autopilot.arm(true); }  // the aircraft starts in the air
  ActuatorCommands last_commands;
  void run(double seconds, const std::function<void(const AircraftState&)>& each = {}) {
    const int n = static_cast<int>(std::round(seconds / kDt6));
    for (int i = 0; i < n; ++i) {
      last_commands = autopilot.update(perfect_readings(model.state()), kDt6);
      model.step(last_commands, Vec3::Zero(), kDt6);
      if (each) each(model.state());
    }
  }
};

// ------------------------------------------------------------------------------ design, trim

TEST(SixDofAutopilot, DesignIsForTheAerosondeAtTheDefaultAirspeed) {
  const Design& d = design();
  ASSERT_TRUE(d.trim.ok) << d.trim.message;
  EXPECT_EQ(d.params.airspeed_mps, 20.0);
  EXPECT_NEAR(d.tf.airspeed_mps, 20.0, 1e-9);
  // The signs the loops rely on: aileron rolls right, trailing-edge-down elevator pitches down.
  EXPECT_GT(d.tf.a_phi2, 0.0);
  EXPECT_LT(d.tf.a_theta3, 0.0);
  EXPECT_GT(d.gains.kp_roll, 0.0);
  EXPECT_GT(d.gains.kd_roll, 0.0);
  EXPECT_LT(d.gains.kp_pitch, 0.0);
  EXPECT_LT(d.gains.kd_pitch, 0.0);
  EXPECT_GT(d.gains.kp_altitude, 0.0);
  EXPECT_GT(d.gains.kp_throttle, 0.0);
  // K_theta_DC of eq. 6.24 from the transfer function (0.798 for the Aerosonde at 20 m/s).
  const double dc = d.gains.kp_pitch * d.tf.a_theta3 / (d.tf.a_theta2 + d.gains.kp_pitch * d.tf.a_theta3);
  EXPECT_NEAR(d.gains.pitch_dc_gain, dc, 1e-12);
  EXPECT_GT(d.gains.pitch_dc_gain, 0.7);
  EXPECT_LT(d.gains.pitch_dc_gain, 0.9);
}

// Stall protection: the nose-up elevator stops where the pitch-moment balance trims at
// alpha0 - 3 deg (Aerosonde: -20.9 deg of its -30), the nose-down side at the airframe's limit.
TEST(SixDofAutopilot, NoseUpElevatorStopsShortOfTheStall) {
  const Design& d = design();
  const Airframe& a = d.airframe;
  const double alpha_max = a.alpha0_rad - d.params.stall_margin_rad;
  EXPECT_NEAR(a.c_m0 + a.c_m_alpha * alpha_max + a.c_m_delta_e * d.gains.elevator_min_rad, 0.0, 1e-12);
  EXPECT_NEAR(to_deg(d.gains.elevator_min_rad), -20.9, 0.05);
  EXPECT_EQ(d.gains.elevator_max_rad, a.elevator_limit_rad);
  // No yaw damper: the Aerosonde's Dutch roll is damped enough (zeta 0.41).
  EXPECT_EQ(d.gains.k_yaw_damper, 0.0);
}

TEST(SixDofLoops, TrimWithTrimSurfacesHeldFliesLevelForTenSeconds) {
  const Design& d = design();
  Plane plane;
  const AircraftState s0 = plane.s();
  ASSERT_NEAR(s0.airspeed_mps, 20.0, 1e-9);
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
  // Measured: every deviation below 1e-15 (the trim is an exact equilibrium of the RK4 model).
  EXPECT_LT(dv, 1e-6) << "airspeed drift in m/s";
  EXPECT_LT(dh, 1e-4) << "altitude drift in m";
  EXPECT_LT(droll, 1e-6) << "roll drift in rad";
  EXPECT_LT(dpitch, 1e-6) << "pitch drift in rad";
  EXPECT_LT(dyaw, 1e-6) << "yaw drift in rad";
  EXPECT_LT(dbeta, 1e-6) << "sideslip in rad";
  EXPECT_NEAR(plane.s().position_ned_m.x(), 200.0, 1e-3) << "10 s at 20 m/s northbound";
  EXPECT_NEAR(plane.s().position_ned_m.y(), 0.0, 1e-6);
}

// ------------------------------------------------------------------------------ inner loops

TEST(SixDofLoops, RollHoldReachesAThirtyDegreeStepQuickly) {
  const Design& d = design();
  for (const double sign : {1.0, -1.0}) {
    Plane plane;
    Loops loops;
    const double phi_c = sign * deg_to_rad(30);
    StepResponse r(0.0, phi_c, deg_to_rad(2));
    double max_aileron = 0.0;
    for (int i = 0; i < 500; ++i) {  // 5 s
      ControlSurfaces u = d.trim.surfaces;
      u.aileron_rad = loops.aileron(phi_c, plane.s());
      // Altitude and airspeed held, so that the roll response is not read during a spiral dive.
      u.elevator_rad = loops.elevator(loops.pitch_cmd(kStartAlt, plane.s()), plane.s());
      u.throttle = loops.throttle(d.params.airspeed_mps, plane.s());
      max_aileron = std::max(max_aileron, std::abs(u.aileron_rad));
      plane.step(u);
      r.add(plane.s().time_s, plane.s().roll_rad);
    }
    const std::string which = sign > 0 ? "right" : "left";
    // e_phi^max = 30 deg: the step saturates the aileron at once, as designed.
    EXPECT_NEAR(max_aileron, d.gains.aileron_limit_rad, 1e-12) << which;
    // Measured: 90 % at 0.39 s, overshoot 2.6-2.9 %, within 2 deg from 0.42 s, 30.4 deg at 5 s.
    EXPECT_LT(r.rise90_s, 0.6) << which << " rise time " << r.rise90_s;
    EXPECT_LT(r.overshoot, 0.08) << which << " overshoot " << r.overshoot;
    EXPECT_LT(r.settle_s, 1.0) << which << " settling time " << r.settle_s;
    EXPECT_NEAR(to_deg(r.last), to_deg(phi_c), 1.0) << which;
  }
}

TEST(SixDofLoops, CourseHoldTurnsNinetyDegreesWithTheRollLoopInside) {
  const Design& d = design();
  Plane plane;
  Loops loops;
  const double chi_c = kPi / 2;
  StepResponse r(0.0, chi_c, deg_to_rad(2));
  double max_roll = 0, max_beta = 0, max_dh = 0, v_dev = 0;
  for (int i = 0; i < 2000; ++i) {  // 20 s
    const AircraftState& s = plane.s();
    ControlSurfaces u = d.trim.surfaces;
    u.aileron_rad = loops.aileron(loops.roll_cmd(chi_c, s), s);
    u.elevator_rad = loops.elevator(loops.pitch_cmd(kStartAlt, s), s);
    u.throttle = loops.throttle(d.params.airspeed_mps, s);
    plane.step(u);
    const AircraftState& n = plane.s();
    r.add(n.time_s, n.course_rad());
    max_roll = std::max(max_roll, std::abs(n.roll_rad));
    max_beta = std::max(max_beta, std::abs(n.beta_rad));
    max_dh = std::max(max_dh, std::abs(n.altitude_m() - kStartAlt));
    v_dev = std::max(v_dev, std::abs(n.airspeed_mps - d.params.airspeed_mps));
  }
  // Measured: 90 % at 2.57 s, overshoot 2.6 %, within 2 deg from 3.51 s.
  EXPECT_LT(r.rise90_s, 3.5) << "rise time " << r.rise90_s;
  EXPECT_LT(r.overshoot, 0.10) << "overshoot " << r.overshoot;
  EXPECT_LT(r.settle_s, 5.0) << "settling time " << r.settle_s;
  EXPECT_NEAR(to_deg(r.last), 90.0, 0.1);
  // The 90 deg error asks for more bank than allowed: the command rides the 55 deg limit.
  EXPECT_NEAR(loops.max_abs_roll_cmd, d.params.roll_limit_rad, 1e-12);
  // Measured: the roll peaks at 56.6 deg (1.6 deg past the limit, the roll loop's overshoot);
  // altitude within 2.3 m, airspeed within 0.45 m/s, sideslip up to 3.4 deg (no rudder used).
  EXPECT_LT(max_roll, d.params.roll_limit_rad + deg_to_rad(3)) << "max roll " << to_deg(max_roll) << " deg";
  EXPECT_LT(max_dh, 3.5) << "altitude lost or gained in the turn";
  EXPECT_LT(v_dev, 1.0) << "airspeed deviation in the turn";
  EXPECT_LT(max_beta, deg_to_rad(5)) << "sideslip " << to_deg(max_beta) << " deg";
}

TEST(SixDofLoops, PitchHoldSettlesWithTheDesignedSteadyStateError) {
  const Design& d = design();
  Plane plane;
  Loops loops;
  const double theta0 = d.trim.pitch_rad, step = deg_to_rad(5);
  double peak = 0.0, at_3s = 0.0;
  std::vector<double> dtheta;
  for (int i = 0; i < 1000; ++i) {  // 10 s, throttle held at trim
    ControlSurfaces u = d.trim.surfaces;
    u.aileron_rad = loops.aileron(0.0, plane.s());
    u.elevator_rad = loops.elevator(theta0 + step, plane.s());
    plane.step(u);
    dtheta.push_back(plane.s().pitch_rad - theta0);
    peak = std::max(peak, dtheta.back());
    if (i == 299) at_3s = dtheta.back();
  }
  const double final_value = dtheta.back();
  double settle_s = 0.0;  // within 10 % of the step (0.5 deg) of the final value
  for (std::size_t i = 0; i < dtheta.size(); ++i)
    if (std::abs(dtheta[i] - final_value) > 0.1 * step) settle_s = static_cast<double>(i + 1) * kDt6;
  // Measured: the pitch settles at 4.554 deg of the 5 deg step (gain 0.911), within 0.5 deg of
  // it from 0.46 s, peak 4.77 deg at 2 s (4.8 % over the final value), 4.72 deg at 3 s.
  EXPECT_LT(settle_s, 1.0) << "settling time " << settle_s;
  EXPECT_LT(peak / final_value - 1.0, 0.10) << "overshoot over the steady state";
  EXPECT_NEAR(at_3s, final_value, deg_to_rad(0.4));
  // The designed steady-state error is (1 - pitch_dc_gain) = 20 % of the step (eq. 6.24 treats
  // theta as alpha). The 6-DOF does better, 9 %: part of the pitch goes into climb, so alpha
  // and the restoring moment rise less than the pitch. The designed gain is a lower bound.
  const double gain = final_value / step;
  EXPECT_GT(gain, d.gains.pitch_dc_gain) << "steady-state gain " << gain;
  EXPECT_LT(gain, 1.0) << "steady-state gain " << gain;
  EXPECT_NEAR(gain, d.gains.pitch_dc_gain, 0.15) << "steady-state gain " << gain;
  // Where the designed DC gain holds exactly is the static part of the pitch transfer function
  // with alpha in place of theta: a_theta2 (alpha - alpha*) = a_theta3 (delta_e - delta_e*).
  const double d_alpha = plane.s().alpha_rad - d.trim.alpha_rad;
  const double d_elevator = d.gains.kp_pitch * (step - final_value);
  EXPECT_NEAR(d.tf.a_theta2 * d_alpha, d.tf.a_theta3 * d_elevator, 0.03 * std::abs(d.tf.a_theta3 * d_elevator));
}

TEST(SixDofLoops, AltitudeHoldClimbsAndDescendsTwentyMetres) {
  const Design& d = design();
  struct Case {
    double step_m, rise_max_s, overshoot_max, settle_max_s, airspeed_dev_max;
  };
  // Measured, with the climb-rate feedback (2) and e_theta^max 8 deg: +20 m: 90 % at 6.16 s,
  //   overshoot 7.9 %, within 1 m from 11.4 s, airspeed 0.50 m/s off.
  //           -20 m: 90 % at 3.05 s, overshoot 18.7 %, within 1 m from 9.4 s, airspeed 1.61 m/s
  //   off (the pitch command saturates at -20 deg, 30 deg below the 9.9 deg trim pitch).
  // The book's loop settled sooner (9.95 s and 6.06 s): the feedback damps the climb it asks
  // for, the price of rejecting the gusts' vertical air (docs/flight-simulation.md).
  for (const Case c : {Case{20.0, 7.5, 0.15, 12.5, 1.5}, Case{-20.0, 4.0, 0.25, 10.5, 2.0}}) {
    Plane plane;
    Loops loops;
    const double h_c = kStartAlt + c.step_m;
    StepResponse r(kStartAlt, h_c, 1.0);
    double v_dev = 0.0, max_roll = 0.0;
    for (int i = 0; i < 3000; ++i) {  // 30 s
      const AircraftState& s = plane.s();
      ControlSurfaces u = d.trim.surfaces;
      u.aileron_rad = loops.aileron(0.0, s);
      u.elevator_rad = loops.elevator(loops.pitch_cmd(h_c, s), s);
      u.throttle = loops.throttle(d.params.airspeed_mps, s);
      plane.step(u);
      r.add(plane.s().time_s, plane.s().altitude_m());
      v_dev = std::max(v_dev, std::abs(plane.s().airspeed_mps - d.params.airspeed_mps));
      max_roll = std::max(max_roll, std::abs(plane.s().roll_rad));
    }
    const std::string which = c.step_m > 0 ? "climb" : "descent";
    EXPECT_LT(r.rise90_s, c.rise_max_s) << which << " rise time " << r.rise90_s;
    EXPECT_LT(r.overshoot, c.overshoot_max) << which << " overshoot " << r.overshoot;
    EXPECT_LT(r.settle_s, c.settle_max_s) << which << " settling time (1 m) " << r.settle_s;
    EXPECT_NEAR(r.last, h_c, 0.05) << which;
    EXPECT_LT(v_dev, c.airspeed_dev_max) << which << " airspeed deviation " << v_dev;
    EXPECT_LT(max_roll, deg_to_rad(0.5)) << which << ": the roll loop holds the wings level";
  }
}

TEST(SixDofLoops, AirspeedHoldWithThrottleSettlesAfterAThreeMetrePerSecondStep) {
  const Design& d = design();
  Plane plane;
  Loops loops;
  const double va_c = d.params.airspeed_mps + 3.0;
  StepResponse r(d.params.airspeed_mps, va_c, 0.3);
  double max_dh = 0.0;
  for (int i = 0; i < 2000; ++i) {  // 20 s, altitude held by pitch
    const AircraftState& s = plane.s();
    ControlSurfaces u = d.trim.surfaces;
    u.aileron_rad = loops.aileron(0.0, s);
    u.elevator_rad = loops.elevator(loops.pitch_cmd(kStartAlt, s), s);
    u.throttle = loops.throttle(va_c, s);
    plane.step(u);
    r.add(plane.s().time_s, plane.s().airspeed_mps);
    max_dh = std::max(max_dh, std::abs(plane.s().altitude_m() - kStartAlt));
  }
  // Measured: 90 % at 1.24 s, overshoot 7.1 % (0.21 m/s, inside the 0.3 m/s band), so within
  // 0.3 m/s from 1.24 s; altitude within 1.07 m.
  EXPECT_LT(r.rise90_s, 2.0) << "rise time " << r.rise90_s;
  EXPECT_LT(r.overshoot, 0.1) << "overshoot " << r.overshoot;
  EXPECT_LT(r.settle_s, 3.0) << "settling time (0.3 m/s) " << r.settle_s;
  EXPECT_NEAR(r.last, va_c, 0.02);
  EXPECT_LT(max_dh, 1.5) << "altitude held while the airspeed changes";
}

// The laws the step tests close are the Autopilot's: on a flight through the full Autopilot
// (perfect readings: roll, pitch and rates pass the navigation filter unchanged) its aileron
// and elevator are the laws above applied to its own roll and pitch commands.
TEST(SixDofAutopilot, InnerLoopsAreTheAutopilotsLaws) {
  AutopilotFlight f;
  planning::FlightConstraints fc;
  ASSERT_EQ(f.autopilot.load_mission({{-500, 0, -kStartAlt}, {50000, 0, -kStartAlt}}, fc), "");
  ASSERT_EQ(f.model.reset({{0, 80, -kStartAlt + 10}, deg_to_rad(40), 20.0, 0.0}, Vec3::Zero()), "");
  const Loops loops;
  double worst_aileron = 0.0, worst_elevator = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const AircraftState before = f.model.state();
    f.run(kDt6);
    const AutopilotStatus& st = f.autopilot.status();
    worst_aileron = std::max(worst_aileron, std::abs(f.last_commands.surfaces.aileron_rad -
                                                     loops.aileron(st.roll_cmd_rad, before)));
    worst_elevator = std::max(worst_elevator, std::abs(f.last_commands.surfaces.elevator_rad -
                                                       loops.elevator(st.pitch_cmd_rad, before)));
  }
  EXPECT_LT(worst_aileron, 1e-12);
  EXPECT_LT(worst_elevator, 1e-12);
}

// ---------------------------------------------------------------------- the whole autopilot

TEST(SixDofAutopilot, ConvergesOntoALongLineFromOffsetAndFromACourseFarOff) {
  struct Case {
    double offset_m, course_deg, capture_max_s, altitude_dev_max_m;
  };
  // Measured: 200 m either side: within 0.5 m of the line from 28.3 s, altitude within 1.1 m.
  //           on the line, 150 deg off either way: within 0.5 m from 22.7 s; the 55 deg bank
  //           of the turn-back costs 5.5 m of altitude (roll-pitch coupling).
  for (const Case c : {Case{200, 0, 35, 1.5}, Case{-200, 0, 35, 1.5}, Case{0, 150, 30, 7.0}, Case{0, -150, 30, 7.0}}) {
    AutopilotFlight f;
    planning::FlightConstraints fc;
    ASSERT_EQ(f.autopilot.load_mission({{-500, 0, -kStartAlt}, {50000, 0, -kStartAlt}}, fc), "");
    ASSERT_EQ(f.model.reset({{0, c.offset_m, -kStartAlt}, deg_to_rad(c.course_deg), 20.0, 0.0}, Vec3::Zero()), "");
    double last_outside = 0.0, max_dh = 0.0, max_roll_cmd = 0.0;
    f.run(80, [&](const AircraftState& s) {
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
    EXPECT_LE(max_roll_cmd, design().params.roll_limit_rad) << which;
    EXPECT_FALSE(f.autopilot.status().finished) << which;
  }
}

TEST(SixDofAutopilot, OrbitsTheLastWaypointAtTheTurnRadius) {
  AutopilotFlight f;
  planning::FlightConstraints fc;  // turn radius 50 m: a 39 deg bank at 20 m/s
  ASSERT_EQ(f.autopilot.load_mission({{-1, 0, -kStartAlt}, {0, 0, -kStartAlt}}, fc), "");
  ASSERT_EQ(f.model.reset({{300, 0, -kStartAlt}, 1.0, 20.0, 0.0}, Vec3::Zero()), "");
  double last_outside = 0.0;
  f.run(60, [&](const AircraftState& s) {
    if (std::abs(s.position_ned_m.head<2>().norm() - fc.turn_radius_m) > 2.0) last_outside = s.time_s;
  });
  ASSERT_TRUE(f.autopilot.status().finished);
  EXPECT_EQ(f.autopilot.status().path_kind, PathKind::kOrbit);
  // Measured: within 2 m of the 50 m circle from 18.8 s; over the last 30 s within 1e-4 m.
  EXPECT_LT(last_outside, 25.0) << "within 2 m of the radius only from " << last_outside << " s";
  double worst = 0.0, worst_dh = 0.0, min_cross = std::numeric_limits<double>::infinity();
  f.run(30, [&](const AircraftState& s) {
    const Vec2 r = s.position_ned_m.head<2>();
    worst = std::max(worst, std::abs(r.norm() - fc.turn_radius_m));
    worst_dh = std::max(worst_dh, std::abs(s.altitude_m() - kStartAlt));
    min_cross = std::min(min_cross, geometry::cross2(r, s.velocity_ned_mps.head<2>()));
  });
  EXPECT_LT(worst, 2.0) << "worst radius error over 30 s of orbit";
  EXPECT_LT(worst, 0.1) << "worst radius error over 30 s of orbit";
  EXPECT_LT(worst_dh, 0.5);
  EXPECT_GT(min_cross, 0.0) << "the orbit is clockwise seen from above";
}

// Flown corner vs the kappa-trajectory the planner checked. Measured worst horizontal distance:
// kappa 1: 0.43 m at 60, 90 and 120 deg; kappa 0.5: 0.86, 1.04, 1.05 m. Altitude within 0.67 m.
// The tolerance, 1.5 m, is well inside the planner's 5 m clearance.
TEST(SixDofAutopilot, FlownCornerMatchesTheKappaTrajectory) {
  for (const double kappa : {1.0, 0.5}) {
    for (const double turn_deg : {60.0, 90.0, 120.0}) {
      AutopilotFlight f;
      planning::FlightConstraints fc;
      fc.turn_radius_m = 50;
      fc.kappa = kappa;
      ASSERT_LT(1.5, fc.clearance_m);
      const double t = deg_to_rad(turn_deg);
      const std::vector<Vec3> wps{
          {0, 0, -kStartAlt}, {500, 0, -kStartAlt}, {500 + 500 * std::cos(t), 500 * std::sin(t), -kStartAlt}};
      ASSERT_EQ(f.autopilot.load_mission(wps, fc), "");
      ASSERT_EQ(f.model.reset({{0, 0, -kStartAlt}, 0.0, 20.0, 0.0}, Vec3::Zero()), "");
      const auto planned = planning::flown_path(wps, 50.0, kappa);
      ASSERT_FALSE(planned.empty());
      double worst = 0.0, worst_dh = 0.0;
      f.run(60, [&](const AircraftState& s) {
        if (f.autopilot.status().finished) return;
        const Vec2 p = s.position_ned_m.head<2>();
        double dist = std::numeric_limits<double>::infinity();
        for (const auto& piece : planned)
          dist = std::min(dist, piece.is_arc ? geometry::distance(piece.arc, p) : geometry::distance(piece.segment, p));
        worst = std::max(worst, dist);
        worst_dh = std::max(worst_dh, std::abs(s.altitude_m() - kStartAlt));
      });
      EXPECT_TRUE(f.autopilot.status().finished) << "kappa " << kappa << " turn " << turn_deg;
      EXPECT_LT(worst, 1.5) << "kappa " << kappa << " turn " << turn_deg;
      EXPECT_LT(worst_dh, 3.0) << "kappa " << kappa << " turn " << turn_deg;
    }
  }
}

TEST(SixDofAutopilot, ConstantHeightHoldsTheRangefinderHeightOverRisingGround) {
  // The ground steps up 20 m at north 300 m (15 s in), then rises 20 m more along a 5 % slope
  // from 800 to 1200 m (40 to 60 s in) and is flat beyond.
  auto ground = [](double n) { return n < 300 ? 0.0 : 20.0 + 20.0 * std::clamp((n - 800.0) / 400.0, 0.0, 1.0); };
  AutopilotFlight f;
  planning::FlightConstraints fc;
  fc.mode = planning::AltitudeMode::kConstantHeight;
  fc.height_agl_m = 40;
  ASSERT_EQ(f.autopilot.load_mission({{0, 0, -40}, {5000, 0, -40}}, fc), "");
  ASSERT_EQ(f.model.reset({{0, 0, -40}, 0.0, 20.0, 0.0}, Vec3::Zero()), "");
  double last_outside = 0.0, worst_after_step = 0.0, worst_on_slope = 0.0, min_agl = 1e9;
  for (int i = 0; i < 9000; ++i) {  // 90 s
    const AircraftState& s = f.model.state();
    SensorReadings r = perfect_readings(s);
    r.rangefinder_agl_m = s.altitude_m() - ground(s.position_ned_m.x());
    f.model.step(f.autopilot.update(r, kDt6), Vec3::Zero(), kDt6);
    const AircraftState& n = f.model.state();
    const double north = n.position_ned_m.x();
    const double agl = n.altitude_m() - ground(north);
    min_agl = std::min(min_agl, agl);
    if (north < 800 && std::abs(agl - 40) > 1.5) last_outside = n.time_s;
    if (north > 500 && north < 800) worst_after_step = std::max(worst_after_step, std::abs(agl - 40));
    if (north >= 800) worst_on_slope = std::max(worst_on_slope, std::abs(agl - 40));
  }
  // Measured: within 1.5 m again 7.8 s after the step (from 22.8 s); at most 0.99 m off from
  // north 500 to 800 m (the climb's 1.6 m overshoot still settling), at most 0.92 m off on and
  // after the 5 % slope (1 m/s of climb followed with a lag); never below 20.0 m.
  EXPECT_LT(last_outside, 26.0) << "within 1.5 m of the height only from " << last_outside << " s";
  EXPECT_LT(worst_after_step, 1.5);
  EXPECT_LT(worst_on_slope, 1.5);
  EXPECT_GT(min_agl, 19.0) << "the step leaves the aircraft 20 m above the new ground at worst";
  EXPECT_NEAR(f.model.state().altitude_m(), 80.0, 0.2);
}

}  // namespace
}  // namespace mavoid::tuning
