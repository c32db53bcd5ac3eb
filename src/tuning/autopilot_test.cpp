// Behaviour of the guidance model, path follower, path manager and autopilot loops, flown in
// closed loop with perfect sensors (the sensor models have their own tests).
#include <gtest/gtest.h>

#include "test_readings.hpp"

#include <cmath>

#include "mavoid/geometry/random.hpp"
#include "mavoid/planning/kappa.hpp"
#include "mavoid/flight/autopilot.hpp"
#include "mavoid/tuning/gains.hpp"
#include "mavoid/aircraft/guidance_model.hpp"
#include "mavoid/aircraft/rigid_body.hpp"

namespace mavoid::tuning {
namespace {

// Closed-loop tests: the flight software flying the simulated aircraft's models.
using namespace aircraft;  // NOLINT(google-build-using-namespace)
using namespace flight;    // NOLINT(google-build-using-namespace)

using geometry::deg_to_rad;
using geometry::kPi;

using testing::perfect_readings;

constexpr double kDt = 0.01;

// ----------------------------------------------------------------- guidance model (eqs. 2-6)

TEST(GuidanceModel, RollAndAirspeedFollowFirstOrderResponses) {
  GuidanceParams gp;
  GuidanceModel m(gp);
  ASSERT_EQ(m.reset({{0, 0, -50}, 0.0, 13.0, 0.0}, Vec3::Zero()), "");
  ActuatorCommands c;
  c.roll_cmd_rad = deg_to_rad(20);
  c.airspeed_cmd_mps = 15.0;
  c.altitude_cmd_m = 50.0;
  const double tau_roll = 1.0 / gp.alpha_roll_per_s;
  const int n = static_cast<int>(std::round(tau_roll / kDt));
  for (int i = 0; i < n; ++i) m.step(c, Vec3::Zero(), kDt);
  // After one time constant: 1 - 1/e of the step.
  EXPECT_NEAR(m.state().roll_rad, deg_to_rad(20) * (1 - std::exp(-gp.alpha_roll_per_s * n * kDt)), 1e-9);
  const double dv_expected = 2.0 * (1 - std::exp(-gp.alpha_airspeed_per_s * n * kDt));
  EXPECT_NEAR(m.state().airspeed_mps - 13.0, dv_expected, 1e-9);
}

TEST(GuidanceModel, ConstantBankFliesTheCoordinatedTurnCircle) {
  GuidanceModel m({});
  ASSERT_EQ(m.reset({{0, 0, -50}, 0.0, 13.0, 0.0}, Vec3::Zero()), "");
  ActuatorCommands c;
  c.roll_cmd_rad = deg_to_rad(25);
  c.airspeed_cmd_mps = 13.0;
  c.altitude_cmd_m = 50.0;
  for (int i = 0; i < 300; ++i) m.step(c, Vec3::Zero(), kDt);  // settle the bank
  const double radius = 13.0 * 13.0 / (9.81 * std::tan(deg_to_rad(25)));
  // Centre of the turn: radius to the right of the velocity.
  const Vec2 v = m.state().velocity_ned_mps.head<2>().normalized();
  const Vec2 centre = m.state().position_ned_m.head<2>() + radius * geometry::right_normal(v);
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    m.step(c, Vec3::Zero(), kDt);
    worst = std::max(worst, std::abs((m.state().position_ned_m.head<2>() - centre).norm() - radius));
  }
  EXPECT_LT(worst, 0.02 * radius);
  EXPECT_NEAR(m.state().altitude_m(), 50.0, 0.1);
}

TEST(GuidanceModel, WindCarriesTheAircraftAndResetHoldsTheCourse) {
  GuidanceModel m({});
  const Vec3 wind{0.0, 4.0, 0.0};  // from the west
  ASSERT_EQ(m.reset({{0, 0, -50}, 0.0, 13.0, 0.0}, wind), "");
  EXPECT_NEAR(m.state().course_rad(), 0.0, 1e-9);
  EXPECT_LT(m.state().yaw_rad, 0.0);  // crabbed into the wind
  ActuatorCommands c;
  c.airspeed_cmd_mps = 13.0;
  c.altitude_cmd_m = 50.0;
  for (int i = 0; i < 1000; ++i) m.step(c, wind, kDt);
  EXPECT_NEAR(m.state().position_ned_m.y(), 0.0, 1e-6);
  EXPECT_NEAR(m.state().position_ned_m.x(), 10.0 * std::sqrt(169.0 - 16.0), 1e-3);
  EXPECT_NE(m.reset({{0, 0, -50}, 0.0, 13.0, 0.0}, Vec3{0, 14, 0}), "");  // crosswind > airspeed
}

TEST(GuidanceModel, AltitudeStepSettlesWithinClimbLimits) {
  GuidanceParams gp;
  GuidanceModel m(gp);
  ASSERT_EQ(m.reset({{0, 0, -50}, 0.0, 13.0, 0.0}, Vec3::Zero()), "");
  ActuatorCommands c;
  c.airspeed_cmd_mps = 13.0;
  c.altitude_cmd_m = 80.0;
  double max_climb = 0;
  for (int i = 0; i < 4000; ++i) {
    m.step(c, Vec3::Zero(), kDt);
    max_climb = std::max(max_climb, m.state().climb_rate_mps());
  }
  EXPECT_NEAR(m.state().altitude_m(), 80.0, 0.05);
  EXPECT_LE(max_climb, gp.max_climb_rate_mps + 1e-9);
}

TEST(GuidanceModel, RejectsBadParameters) {
  GuidanceParams gp;
  gp.alpha_roll_per_s = -1;
  EXPECT_NE(validate(gp).find("alpha_roll_per_s"), std::string::npos);
  gp = {};
  gp.max_airspeed_mps = gp.min_airspeed_mps;
  EXPECT_NE(validate(gp).find("max_airspeed_mps"), std::string::npos);
  EXPECT_EQ(validate(GuidanceParams{}), "");
}

// ------------------------------------------------------------------------ path follower

TEST(PathFollower, LineFieldPointsAlongTheLineOnItAndAcrossFarAway) {
  PathFollower f({});
  FollowPath line;
  line.origin_ne_m = {0, 0};
  line.direction_ne = {1, 0};
  EXPECT_NEAR(f.follow(line, {10, 0}, 0.0, 13).course_cmd_rad, 0.0, 1e-12);
  // Far to the right (east) of a northbound line: head back west at chi_inf.
  const FollowCommand far_right = f.follow(line, {0, 1e6}, 0.0, 13);
  EXPECT_NEAR(far_right.course_cmd_rad, -f.params().course_inf_rad, 1e-4);
  EXPECT_NEAR(far_right.cross_track_m, 1e6, 1e-6);
  EXPECT_NEAR(f.follow(line, {0, -1e6}, 0.0, 13).course_cmd_rad, f.params().course_inf_rad, 1e-4);
}

TEST(PathFollower, OrbitFieldIsTangentOnTheCircleAndRadialFarAway) {
  PathFollower f({});
  FollowPath orbit;
  orbit.kind = PathKind::kOrbit;
  orbit.center_ne_m = {0, 0};
  orbit.radius_m = 50;
  orbit.orbit_direction = 1;
  // North of the centre, clockwise: fly east.
  EXPECT_NEAR(f.follow(orbit, {50, 0}, kPi / 2, 13).course_cmd_rad, kPi / 2, 1e-12);
  // Far north: fly roughly south, towards the circle.
  const double c = f.follow(orbit, {1e6, 0}, kPi, 13).course_cmd_rad;
  EXPECT_NEAR(geometry::wrap_pi(c - kPi), 0.0, 1e-4);
  orbit.orbit_direction = -1;
  EXPECT_NEAR(geometry::wrap_pi(f.follow(orbit, {50, 0}, -kPi / 2, 13).course_cmd_rad + kPi / 2), 0.0, 1e-12);
}

// A closed loop of guidance model + autopilot flying one path piece.
struct Loop {
  GuidanceParams gp;
  // The paper's class of aircraft: 13 m/s, so a 50 m turn needs 19 deg of bank.
  AutopilotParams ap = [] {
    AutopilotParams p;
    p.airspeed_mps = 13.0;
    return p;
  }();
  GuidanceModel model{gp};
  Autopilot autopilot{ap, design_gains(ap, gp)};
  Loop() { autopilot.arm(true); }  // the aircraft starts in the air
  Vec3 wind{Vec3::Zero()};
  void run(double seconds, const std::function<void(const AircraftState&)>& each = {}) {
    const int n = static_cast<int>(std::round(seconds / kDt));
    for (int i = 0; i < n; ++i) {
      const ActuatorCommands c = autopilot.update(perfect_readings(model.state()), kDt);
      model.step(c, wind, kDt);
      if (each) each(model.state());
    }
  }
};

TEST(PathFollower, ConvergesOntoALineFromLargeErrorsInEveryDirection) {
  // Property over many seeds: start up to 300 m off a long straight leg, any course.
  geometry::Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    Loop loop;
    const double offset = geometry::uniform(rng, -300, 300);
    const double course = geometry::uniform(rng, -kPi, kPi);
    planning::FlightConstraints fc;
    fc.turn_radius_m = 50;
    const std::vector<Vec3> wps{{-500, 0, -60}, {20000, 0, -60}};
    ASSERT_EQ(loop.autopilot.load_mission(wps, fc), "");
    ASSERT_EQ(loop.model.reset({{0, offset, -60}, course, 13.0, 0.0}, Vec3::Zero()), "");
    loop.run(150);
    EXPECT_LT(std::abs(loop.model.state().position_ned_m.y()), 0.5) << "trial " << trial << " offset " << offset;
    EXPECT_NEAR(geometry::wrap_pi(loop.model.state().course_rad()), 0.0, 0.01);
    EXPECT_NEAR(loop.model.state().altitude_m(), 60.0, 0.2);
  }
}

TEST(PathFollower, ConvergesOntoAnOrbitFromInsideAndOutside) {
  for (const double start_distance : {0.0, 10.0, 49.0, 150.0, 600.0}) {
    for (const int direction : {1, -1}) {
      Loop loop;
      planning::FlightConstraints fc;
      fc.turn_radius_m = 60;
      // A mission ending at the origin: the autopilot then orbits it (radius 60 m, clockwise);
      // for the counter-clockwise case the mission's last piece is left out and the orbit is
      // driven directly through the follower below.
      if (direction == 1) {
        ASSERT_EQ(loop.autopilot.load_mission({{-1, 0, -50}, {0, 0, -50}}, fc), "");
        ASSERT_EQ(loop.model.reset({{start_distance, 0, -50}, 1.0, 13.0, 0.0}, Vec3::Zero()), "");
        loop.run(1.0);  // passes the last waypoint's half-plane at once
        loop.run(150);
        const double d = loop.model.state().position_ned_m.head<2>().norm();
        EXPECT_NEAR(d, 60.0, 1.0) << "from " << start_distance;
      } else {
        PathFollower follower({});
        FollowPath orbit;
        orbit.kind = PathKind::kOrbit;
        orbit.radius_m = 60;
        orbit.orbit_direction = -1;
        GuidanceModel m({});
        ASSERT_EQ(m.reset({{start_distance, 0, -50}, 1.0, 13.0, 0.0}, Vec3::Zero()), "");
        const AutopilotGains g = design_gains(AutopilotParams{}, GuidanceParams{});
        double integral = 0;
        for (int i = 0; i < 15000; ++i) {
          const auto& s = m.state();
          const FollowCommand fcmd = follower.follow(orbit, s.position_ned_m.head<2>(), s.course_rad(), s.groundspeed_mps());
          const double e = geometry::wrap_pi(fcmd.course_cmd_rad - s.course_rad());
          integral += e * kDt;
          ActuatorCommands c;
          c.roll_cmd_rad = fcmd.roll_ff_rad + g.kp_course * e + g.ki_course * integral;
          c.airspeed_cmd_mps = 13;
          c.altitude_cmd_m = 50;
          m.step(c, Vec3::Zero(), kDt);
        }
        EXPECT_NEAR(m.state().position_ned_m.head<2>().norm(), 60.0, 1.0) << "from " << start_distance;
        // Counter-clockwise: the course leads the radius vector by -90 deg.
        const Vec2 r = m.state().position_ned_m.head<2>();
        EXPECT_LT(geometry::cross2(r, m.state().velocity_ned_mps.head<2>()), 0.0);
      }
    }
  }
}

// ------------------------------------------------------------------------- path manager

TEST(PathManager, PiecesAreTheKappaTrajectoryThePlannerChecked) {
  const std::vector<Vec3> wps{{0, 0, -50}, {400, 0, -50}, {400, 400, -70}, {0, 500, -70}};
  for (const double kappa : {1.0, 0.5, 0.0}) {
    PathManager m;
    ASSERT_EQ(m.load(wps, 50.0, kappa), "");
    const auto planned = planning::flown_path(wps, 50.0, kappa);
    // Same pieces, in order (the manager splits only arcs beyond 0.9 pi, none here).
    ASSERT_EQ(m.pieces().size(), planned.size());
    for (std::size_t i = 0; i < planned.size(); ++i) {
      ASSERT_EQ(m.pieces()[i].is_arc, planned[i].is_arc);
      EXPECT_NEAR(m.pieces()[i].length_m, planned[i].length_m(), 1e-9);
      const Vec2 start = planned[i].is_arc ? planned[i].arc.start() : planned[i].segment.a;
      EXPECT_LT((m.pieces()[i].start_ne_m - start).norm(), 1e-9);
    }
    // Altitude commands are continuous from piece to piece.
    for (std::size_t i = 1; i < m.pieces().size(); ++i)
      EXPECT_NEAR(m.pieces()[i].start_alt_m, m.pieces()[i - 1].end_alt_m, 1e-9);
  }
}

TEST(PathManager, SwitchesAtHalfPlanesAndRejectsDegenerateMissions) {
  PathManager m;
  ASSERT_EQ(m.load({{0, 0, -50}, {300, 0, -50}, {300, 300, -50}}, 50.0, 1.0), "");
  ASSERT_EQ(m.pieces().size(), 3u);  // line, fillet arc, line
  EXPECT_EQ(m.update({100, 0}), 0);
  EXPECT_EQ(m.update({250.5, 0}), 1);  // past the fillet's entry at 300 - 50 m
  EXPECT_TRUE(m.current().is_arc);
  EXPECT_EQ(m.update({350, 50.5}), 1);
  EXPECT_FALSE(m.current().is_arc);
  EXPECT_EQ(m.update({300, 301}), 1);
  EXPECT_TRUE(m.finished());
  EXPECT_NE(m.load({{0, 0, -50}}, 50.0, 1.0), "");
  EXPECT_NE(m.load({{0, 0, -50}, {0, 0, -80}}, 50.0, 1.0), "");
}

// Flown corner vs the kappa-trajectory: the guidance model with the autopilot stays within
// 1 m of the planned pieces through 60-120 deg corners (the tolerance the planner's clearance
// margin must cover; docs/flight-simulation.md).
TEST(Autopilot, FlownCornerMatchesTheKappaTrajectory) {
  for (const double kappa : {1.0, 0.5}) {
    for (const double turn_deg : {60.0, 90.0, 120.0}) {
      Loop loop;
      planning::FlightConstraints fc;
      fc.turn_radius_m = 50;
      fc.kappa = kappa;
      const double t = deg_to_rad(turn_deg);
      const std::vector<Vec3> wps{{0, 0, -50}, {500, 0, -50}, {500 + 500 * std::cos(t), 500 * std::sin(t), -50}};
      ASSERT_EQ(loop.autopilot.load_mission(wps, fc), "");
      ASSERT_EQ(loop.model.reset({{0, 0, -50}, 0.0, 13.0, 0.0}, Vec3::Zero()), "");
      const auto planned = planning::flown_path(wps, 50.0, kappa);
      double worst = 0;
      loop.run(90, [&](const AircraftState& s) {
        if (loop.autopilot.status().finished) return;
        const Vec2 p = s.position_ned_m.head<2>();
        double d = 1e9;
        for (const auto& piece : planned)
          d = std::min(d, piece.is_arc ? geometry::distance(piece.arc, p) : geometry::distance(piece.segment, p));
        worst = std::max(worst, d);
      });
      EXPECT_TRUE(loop.autopilot.status().finished);
      EXPECT_LT(worst, 1.0) << "kappa " << kappa << " turn " << turn_deg;
    }
  }
}

TEST(Autopilot, ConstantClimbLegsAreFlownAlongTheirSlope) {
  Loop loop;
  planning::FlightConstraints fc;
  fc.mode = planning::AltitudeMode::kConstantClimb;
  const std::vector<Vec3> wps{{0, 0, -50}, {600, 0, -80}, {1200, 0, -80}};
  ASSERT_EQ(loop.autopilot.load_mission(wps, fc), "");
  ASSERT_EQ(loop.model.reset({{0, 0, -50}, 0.0, 13.0, 0.0}, Vec3::Zero()), "");
  double worst = 0;
  loop.run(85, [&](const AircraftState& s) {
    const double n = s.position_ned_m.x();
    const double planned = n < 600 ? 50 + 30 * n / 600 : 80;
    if (n > 100) worst = std::max(worst, std::abs(s.altitude_m() - planned));
  });
  EXPECT_LT(worst, 1.5);
}

TEST(Autopilot, ConstantHeightHoldsTheRangefinderHeight) {
  // The rangefinder reads height above a ground that rises 20 m at north 300 m.
  Loop loop;
  planning::FlightConstraints fc;
  fc.mode = planning::AltitudeMode::kConstantHeight;
  fc.height_agl_m = 40;
  ASSERT_EQ(loop.autopilot.load_mission({{0, 0, -40}, {3000, 0, -40}}, fc), "");
  ASSERT_EQ(loop.model.reset({{0, 0, -40}, 0.0, 13.0, 0.0}, Vec3::Zero()), "");
  auto ground = [](double n) { return n < 300 ? 0.0 : 20.0; };
  for (int i = 0; i < 6000; ++i) {
    SensorReadings r = perfect_readings(loop.model.state());
    r.rangefinder_agl_m = loop.model.state().altitude_m() - ground(loop.model.state().position_ned_m.x());
    loop.model.step(loop.autopilot.update(r, kDt), Vec3::Zero(), kDt);
  }
  EXPECT_NEAR(loop.model.state().altitude_m(), 60.0, 0.5);
  Autopilot bad{AutopilotParams{}, AutopilotGains{}};
  fc.height_agl_m = 0;
  EXPECT_NE(bad.load_mission({{0, 0, -40}, {3000, 0, -40}}, fc), "");
}

TEST(Autopilot, ValidatesItsParameters) {
  EXPECT_EQ(validate(AutopilotParams{}), "");
  AutopilotParams p;
  p.roll_limit_rad = 2.0;
  EXPECT_NE(validate(p).find("autopilot.roll_limit_rad"), std::string::npos);
  p = {};
  p.follower.course_inf_rad = kPi / 2;
  EXPECT_NE(validate(p).find("course_inf"), std::string::npos);
}

}  // namespace
}  // namespace mavoid::tuning
