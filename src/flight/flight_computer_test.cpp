// The flight computer driven with no simulator at all: a stream of sensor readings recorded
// beforehand (an aircraft flying north, level, at 20 m/s; the readings do not answer the
// commands), commands out, and the ground station's commands between steps.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "mavoid/flight/autopilot.hpp"
#include "mavoid/geometry/polygon.hpp"

namespace mavoid::flight {
namespace {

constexpr double kDt = 0.01;
constexpr double kSpeed = 20.0;
constexpr double kAlt = 50.0;

// What a real flight computer loads: gains as parameters (here written by hand, not designed
// from a model: the flight software knows none).
AutopilotGains hand_gains() {
  AutopilotGains g;
  g.kp_roll = 1.0;
  g.kd_roll = 0.1;
  g.kp_course = 1.5;
  g.ki_course = 0.05;
  g.kp_pitch = 1.0;
  g.kd_pitch = 0.1;
  g.kp_altitude = 0.02;
  g.ki_altitude = 0.002;
  g.kp_throttle = 0.1;
  g.ki_throttle = 0.01;
  g.trim.throttle = 0.5;
  g.aileron_limit_rad = 0.5;
  g.elevator_limit_rad = 0.4;
  g.elevator_min_rad = -0.4;
  g.elevator_max_rad = 0.4;
  return g;
}

// The recorded stream: one reading per 10 ms step, GPS at 5 Hz.
std::vector<vehicle::SensorReadings> recorded_flight_north(double seconds, double north0_m = 0.0) {
  std::vector<vehicle::SensorReadings> log;
  const int n = static_cast<int>(std::round(seconds / kDt));
  double fix_t = 0.0;
  Vec3 fix_p{north0_m, 0.0, -kAlt};
  for (int i = 0; i < n; ++i) {
    vehicle::SensorReadings r;
    r.time_s = i * kDt;
    const Vec3 p{north0_m + kSpeed * r.time_s, 0.0, -kAlt};
    const bool fresh = i % 20 == 0;
    if (fresh) {
      fix_t = r.time_s;
      fix_p = p;
    }
    r.gps = {fresh, fix_t, fix_p, {kSpeed, 0.0, 0.0}};
    r.airspeed_mps = kSpeed;
    r.baro_altitude_m = kAlt;
    r.rangefinder_agl_m = kAlt;
    r.rangefinder_valid = true;
    log.push_back(r);
  }
  return log;
}

planning::FlightConstraints constraints() {
  planning::FlightConstraints f;
  f.mode = planning::AltitudeMode::kConstantAltitude;
  f.altitude_m = kAlt;
  f.turn_radius_m = 60.0;
  f.clearance_m = 10.0;
  return f;
}

world::Building block(double n0, double n1, double e0, double e1) {
  world::Building b;
  b.footprint = geometry::make_rectangle({n0, e0}, {n1, e1});
  b.top_alt_m = 100.0;
  return b;
}

world::World map_with(std::vector<world::Building> buildings) {
  world::WorldBounds bounds;
  bounds.horizontal.extend(Vec2{-1000, -1000});
  bounds.horizontal.extend(Vec2{4000, 4000});
  return world::World(bounds, world::Terrain::flat(), std::move(buildings));
}

// Feeds readings [from, to) of the log; returns the last commands.
vehicle::ActuatorCommands play(Autopilot& ap, const std::vector<vehicle::SensorReadings>& log, std::size_t from,
                               std::size_t to) {
  vehicle::ActuatorCommands c;
  for (std::size_t i = from; i < to; ++i) c = ap.update(log[i], kDt);
  return c;
}

const std::vector<Vec3> kNorthThenEast{{0, 0, -kAlt}, {3000, 0, -kAlt}, {3000, 3000, -kAlt}};

TEST(FlightComputer, BootsDisarmedWithNoThrottleAndRunsItsMotorOnceArmed) {
  Autopilot ap(AutopilotParams{}, hand_gains());
  const auto log = recorded_flight_north(2.0);
  ASSERT_EQ(ap.load_mission(kNorthThenEast, constraints()), "");
  EXPECT_FALSE(ap.status().armed);
  EXPECT_EQ(play(ap, log, 0, 100).surfaces.throttle, 0.0);
  EXPECT_EQ(ap.arm(true), "");
  EXPECT_NEAR(play(ap, log, 100, 200).surfaces.throttle, 0.5, 0.05);
  // In the air a flight computer does not stop its motor.
  EXPECT_NE(ap.arm(false), "");
  EXPECT_TRUE(ap.status().armed);
}

TEST(FlightComputer, FliesTheMissionAndTakesAReplacementInFlightFromWhereItIs) {
  Autopilot ap(AutopilotParams{}, hand_gains());
  ASSERT_EQ(ap.arm(true), "");
  const auto log = recorded_flight_north(30.0);
  ASSERT_EQ(ap.load_mission(kNorthThenEast, constraints()), "");
  play(ap, log, 0, 500);  // 5 s north, 100 m along the first leg
  EXPECT_EQ(ap.status().mode, FlightMode::kAuto);
  EXPECT_EQ(ap.status().mission_item, 1u);
  EXPECT_EQ(ap.status().mission_items, 3u);
  EXPECT_NEAR(ap.status().course_cmd_rad, 0.0, 0.05);
  const std::uint32_t version = ap.status().mission_version;

  // A refused mission changes nothing: too short, or under constraints out of range.
  EXPECT_NE(ap.load_mission({{0, 0, -kAlt}}, constraints()), "");
  planning::FlightConstraints bad = constraints();
  bad.kappa = 1.5;
  EXPECT_NE(ap.load_mission(kNorthThenEast, bad), "");
  EXPECT_EQ(ap.status().mission_version, version);
  EXPECT_EQ(ap.status().mission_items, 3u);

  // A new mission to the west: flown from the aircraft's position, turning left onto it.
  const std::vector<Vec3> west{{0, 0, -kAlt}, {100, -2000, -kAlt}, {-500, -2500, -kAlt}, {-2000, -2500, -kAlt}};
  ASSERT_EQ(ap.load_mission(west, constraints()), "");
  EXPECT_EQ(ap.status().mission_version, version + 1);
  EXPECT_EQ(ap.status().mission_items, 4u);
  EXPECT_EQ(ap.status().mission_item, 1u) << "the new mission's, at once";
  EXPECT_NEAR(ap.mission_waypoints().front().x(), 100.0, 1.0);  // where the aircraft was
  EXPECT_EQ(ap.mission_waypoints()[1], west[1]);
  const vehicle::ActuatorCommands c = play(ap, log, 500, 520);
  EXPECT_LT(c.roll_cmd_rad, -0.1) << "turns left towards the new mission";
  EXPECT_EQ(ap.status().mission_item, 1u);
  // The loops kept their states: no jump to a fresh start (the throttle stays near trim).
  EXPECT_NEAR(c.surfaces.throttle, 0.5, 0.1);
}

TEST(FlightComputer, LoiterCirclesThroughWhereItWasAndAutoGoesBackToTheSameItem) {
  Autopilot ap(AutopilotParams{}, hand_gains());
  ASSERT_EQ(ap.arm(true), "");
  const auto log = recorded_flight_north(30.0);
  ASSERT_EQ(ap.load_mission(kNorthThenEast, constraints()), "");
  // Before the position is known there is nowhere to circle.
  EXPECT_NE(ap.set_mode(FlightMode::kLoiter), "");
  play(ap, log, 0, 300);
  const std::uint32_t switches = ap.status().switches;
  ASSERT_EQ(ap.set_mode(FlightMode::kLoiter), "");
  const vehicle::ActuatorCommands c = play(ap, log, 300, 400);
  EXPECT_EQ(ap.status().mode, FlightMode::kLoiter);
  EXPECT_TRUE(ap.status().circling);
  EXPECT_EQ(ap.status().path_kind, PathKind::kOrbit);
  EXPECT_GT(c.roll_cmd_rad, 0.1) << "a right-hand circle with no map to say otherwise";
  EXPECT_NEAR(ap.status().altitude_cmd_m, kAlt, 1.0);
  // The readings go on north, past where the mission's pieces end: they wait, unflown.
  play(ap, log, 400, 2900);
  EXPECT_EQ(ap.status().switches, switches);
  EXPECT_EQ(ap.status().mission_item, 1u);
  ASSERT_EQ(ap.set_mode(FlightMode::kAuto), "");
  play(ap, log, 2900, 2950);
  EXPECT_EQ(ap.status().mode, FlightMode::kAuto);
  EXPECT_FALSE(ap.status().circling);
  EXPECT_EQ(ap.status().mission_item, 1u);
  EXPECT_EQ(ap.mission_waypoints().back(), kNorthThenEast.back());
}

TEST(FlightComputer, LeavingTheMissionAndComingBackKeepsTheItemItLeft) {
  Autopilot ap(AutopilotParams{}, hand_gains());
  ASSERT_EQ(ap.arm(true), "");
  const auto log = recorded_flight_north(30.0);
  ASSERT_EQ(ap.load_mission(kNorthThenEast, constraints()), "");
  play(ap, log, 0, 300);
  ASSERT_EQ(ap.set_current_item(2), "");
  play(ap, log, 300, 400);
  ASSERT_EQ(ap.status().mission_item, 2u);
  for (const FlightMode away : {FlightMode::kLoiter, FlightMode::kReturn}) {
    ASSERT_EQ(ap.set_mode(away), "") << to_string(away);
    play(ap, log, 400, 500);
    EXPECT_EQ(ap.status().mission_item, 2u) << to_string(away);
    ASSERT_EQ(ap.set_mode(FlightMode::kAuto), "");
    EXPECT_EQ(ap.status().mission_item, 2u) << to_string(away);
    EXPECT_EQ(ap.mission_waypoints().back(), kNorthThenEast[2]);
  }
  // Auto asked while paused resumes.
  ASSERT_EQ(ap.pause(), "");
  ASSERT_EQ(ap.set_mode(FlightMode::kAuto), "");
  EXPECT_FALSE(ap.status().paused);
}

TEST(FlightComputer, ATurnOntoAClearLegThatCrossesABlockIsPlannedRoundIt) {
  // The leg east from the aircraft (north 100) is clear, but the turn onto it from its course
  // north cuts through a block inside the corner.
  const world::World map = map_with({block(60, 85, 15, 35)});
  Autopilot ap(AutopilotParams{}, hand_gains());
  ap.set_map(&map);
  ASSERT_EQ(ap.arm(true), "");
  const auto log = recorded_flight_north(20.0);
  const std::vector<Vec3> mission{{0, 0, -kAlt}, {3000, 0, -kAlt}, {100, 2000, -kAlt}};
  ASSERT_EQ(ap.load_mission(mission, constraints()), "");
  play(ap, log, 0, 500);
  ASSERT_EQ(ap.set_current_item(2), "");
  EXPECT_GT(ap.mission_waypoints().size(), 2u) << "not the straight turn";
  for (const ManagedPiece& piece : ap.trajectory()) {
    const auto span = world::AltitudeSpan::linear_from(piece.start_alt_m, piece.end_alt_m);
    EXPECT_FALSE(piece.is_arc ? map.arc_obstruction(piece.arc, span, constraints().clearance_m)
                              : map.segment_obstruction(piece.segment, span, constraints().clearance_m));
  }
  EXPECT_EQ(ap.status().mission_item, 2u);
}

// The way to a new mission item is flown straight only when it keeps clear of what the laser
// found; else it is planned round it, the hits the memory has forgotten too (the way to an item
// behind the aircraft turns back past a tower it saw on the way out).
class TakeUpRoundHits : public ::testing::Test {
 protected:
  const world::World map = map_with({});
  const std::vector<Vec3> mission{{0, 0, -kAlt},     {3000, 0, -kAlt},    {2800, 1500, -kAlt},
                                  {-500, 30, -kAlt}, {-900, 1500, -kAlt}, {600, 2500, -kAlt},
                                  {-300, 3500, -kAlt}};
  const std::vector<vehicle::SensorReadings> log = recorded_flight_north(40.0);

  // Flies north for `steps`, the laser returning from `tower` every third of a second over
  // steps [shots_from, shots_to) (none when null), then asks for `item`.
  std::unique_ptr<Autopilot> flight(std::size_t kept_hits, const Vec3* tower, std::size_t shots_from,
                                    std::size_t shots_to, std::size_t steps, std::size_t item) const {
    auto ap = std::make_unique<Autopilot>(AutopilotParams{}, hand_gains());
    EXPECT_EQ(ap->arm(true), "");
    EXPECT_EQ(ap->load_mission(mission, constraints()), "");
    ReactiveParams rp;
    rp.avoid = false;  // scan and remember only: the readings do not answer the commands
    rp.replan.kept_hits = kept_hits;
    ap->enable_reactive(rp, 1, &map);
    for (std::size_t i = 0; i < steps; ++i) {
      vehicle::SensorReadings r = log[i];
      if (tower && i >= shots_from && i < shots_to && i % 33 == 0) {
        const NavigationEstimate& e = ap->estimate();
        r.laser.fresh = true;
        r.laser.t_s = r.time_s;
        r.laser.fired = geometry::gimbal_angles_to(*tower, e.position_ned_m, e.roll_rad, e.pitch_rad, e.yaw_rad);
        r.laser.hit = true;
        r.laser.range_m = (*tower - e.position_ned_m).norm();
        r.laser.shot = static_cast<std::uint32_t>(i);
      }
      ap->update(r, kDt);
      // The laser is aimed before each shot (where the memory forgets what lies behind).
      if (i % 33 == 0) (void)ap->laser_aim();
    }
    EXPECT_EQ(ap->set_current_item(item), "");
    return ap;
  }
  // The point `at_m` along the first straight leg longer than that (none: the origin).
  static Vec3 along_first_leg(const Autopilot& ap, double at_m) {
    for (const ManagedPiece& piece : ap.trajectory())
      if (!piece.is_arc && piece.segment.length() > at_m) {
        const Vec2 q = piece.segment.a + at_m * (piece.segment.b - piece.segment.a).normalized();
        return {q.x(), q.y(), -kAlt};
      }
    return {0, 0, -kAlt};
  }
  // The waypoints of the way to `item` flown straight: the aircraft, then the items on.
  [[nodiscard]] std::size_t straight_size(std::size_t item) const { return mission.size() - item + 1; }
  static double least_distance(const Autopilot& ap, const Vec3& tower) {
    double d = 1e9;
    const Vec2 t = geometry::horizontal(tower);
    for (const ManagedPiece& piece : ap.trajectory())
      d = std::min(d, piece.is_arc ? geometry::distance(piece.arc, t) : geometry::distance(piece.segment, t));
    return d;
  }
};

TEST_F(TakeUpRoundHits, TheWayBackToAnItemBehindIsPlannedRoundATowerTheMemoryForgot) {
  constexpr std::size_t kTurnBack = 3000;  // 30 s: north 600, 300 m past the tower
  // The way back with nothing seen (a turn the path manager cannot take from the course: a
  // replan): where it crosses north 300 on its way south, the tower stands.
  const auto blind = flight(128, nullptr, 0, 0, kTurnBack, 3);
  Vec3 tower{300, 0, -kAlt};
  bool crossed = false;
  for (const ManagedPiece& piece : blind->trajectory()) {
    const geometry::Segment2& leg = piece.segment;
    if (piece.is_arc || !(leg.a.x() > 300.0 && leg.b.x() <= 300.0)) continue;
    const Vec2 q = leg.at((leg.a.x() - 300.0) / (leg.a.x() - leg.b.x()));
    tower = {q.x(), q.y(), -kAlt};
    crossed = true;
    break;
  }
  ASSERT_TRUE(crossed);
  // Seen from 60 to 160 m north.
  const auto seen = flight(128, &tower, 300, 800, kTurnBack, 3);
  ASSERT_NE(seen->points(), nullptr);
  for (std::size_t i = 0; i < seen->points()->size(); ++i)
    if ((*seen->points())[i].hit) ADD_FAILURE() << "the memory still holds a hit: the test needs it forgotten";
  // Round the tower's prism (13.5 m half width with the default triangles).
  EXPECT_GT(least_distance(*seen, tower), 13.5);
  const auto forgetful = flight(0, &tower, 300, 800, kTurnBack, 3);
  EXPECT_LT(least_distance(*forgetful, tower), 1.0) << "no kept hits: straight through the tower";
}

TEST_F(TakeUpRoundHits, AWayThatTheManagerWouldFlyStraightIsPlannedRoundAHitAhead) {
  constexpr std::size_t kTurn = 1500;  // 15 s: north 300, heading north
  // Straight from here: the turn right onto the way to item 5, 150 m along its first leg.
  const auto blind = flight(128, nullptr, 0, 0, kTurn, 5);
  ASSERT_EQ(blind->mission_waypoints().size(), straight_size(5)) << "flown straight";
  const Vec3 tower = along_first_leg(*blind, 150.0);
  ASSERT_GT(tower.x(), 250.0);
  const auto seen = flight(128, &tower, 900, 1400, kTurn, 5);
  EXPECT_GT(seen->mission_waypoints().size(), straight_size(5)) << "planned round";
  EXPECT_GT(least_distance(*seen, tower), 13.5);
  // The memory holds the hits here: the kept store is not what keeps the way off them.
  const auto forgetful = flight(0, &tower, 900, 1400, kTurn, 5);
  EXPECT_GT(least_distance(*forgetful, tower), 13.5);
}

TEST_F(TakeUpRoundHits, AWayThatTheManagerWouldFlyStraightIsPlannedRoundAHitOnlyTheKeptStoreHolds) {
  constexpr std::size_t kTurn = 3000;  // 30 s: north 600, heading north
  // Straight from here: the turn right onto the way to item 6, 300 m along its first leg,
  // behind the aircraft (south of it) by then.
  const auto blind = flight(128, nullptr, 0, 0, kTurn, 6);
  ASSERT_EQ(blind->mission_waypoints().size(), straight_size(6)) << "flown straight";
  const Vec3 tower = along_first_leg(*blind, 300.0);
  ASSERT_LT(tower.x(), 560.0);
  // Seen from 300 to 450 m north, forgotten once behind.
  const auto seen = flight(128, &tower, 1500, 2250, kTurn, 6);
  ASSERT_NE(seen->points(), nullptr);
  for (std::size_t i = 0; i < seen->points()->size(); ++i)
    if ((*seen->points())[i].hit) ADD_FAILURE() << "the memory still holds a hit: the test needs it forgotten";
  EXPECT_GT(seen->mission_waypoints().size(), straight_size(6)) << "planned round";
  EXPECT_GT(least_distance(*seen, tower), 13.5);
  const auto forgetful = flight(0, &tower, 1500, 2250, kTurn, 6);
  EXPECT_LT(least_distance(*forgetful, tower), 1.0) << "no kept hits: straight through the tower";
}

TEST(FlightComputer, PauseCirclesAndResumeGoesOnFromTheSameItem) {
  Autopilot ap(AutopilotParams{}, hand_gains());
  ASSERT_EQ(ap.arm(true), "");
  const auto log = recorded_flight_north(20.0);
  ASSERT_EQ(ap.load_mission(kNorthThenEast, constraints()), "");
  EXPECT_NE(ap.resume(), "") << "not paused";
  play(ap, log, 0, 200);
  ASSERT_EQ(ap.pause(), "");
  play(ap, log, 200, 300);
  EXPECT_TRUE(ap.status().paused);
  EXPECT_TRUE(ap.status().circling);
  EXPECT_EQ(ap.status().mode, FlightMode::kAuto);
  ASSERT_EQ(ap.resume(), "");
  play(ap, log, 300, 310);
  EXPECT_FALSE(ap.status().paused);
  EXPECT_FALSE(ap.status().circling);
  EXPECT_EQ(ap.status().mission_item, 1u);
  // Pause is the auto mode's; in loiter it is refused.
  ASSERT_EQ(ap.set_mode(FlightMode::kLoiter), "");
  EXPECT_NE(ap.pause(), "");
}

TEST(FlightComputer, SetCurrentItemFliesFromHereToThatItemAndRefusesOneOutOfRange) {
  Autopilot ap(AutopilotParams{}, hand_gains());
  ASSERT_EQ(ap.arm(true), "");
  const auto log = recorded_flight_north(20.0);
  ASSERT_EQ(ap.load_mission(kNorthThenEast, constraints()), "");
  play(ap, log, 0, 200);
  const std::string refused = ap.set_current_item(3);
  EXPECT_NE(refused.find("[1, 2]"), std::string::npos) << refused;
  EXPECT_NE(ap.set_current_item(0), "");
  ASSERT_EQ(ap.set_current_item(2), "");
  play(ap, log, 200, 210);
  EXPECT_EQ(ap.status().mission_item, 2u);
  EXPECT_EQ(ap.mission_waypoints().size(), 2u);
  EXPECT_EQ(ap.mission_waypoints().back(), kNorthThenEast[2]);
}

TEST(FlightComputer, LoiterTurnsToTheSideWhoseCircleIsClearOfTheMap) {
  // A block east of the aircraft, where its right-hand circle would go.
  const world::World map = map_with({block(0, 400, 60, 300)});
  Autopilot ap(AutopilotParams{}, hand_gains());
  ap.set_map(&map);
  ASSERT_EQ(ap.arm(true), "");
  const auto log = recorded_flight_north(20.0);
  ASSERT_EQ(ap.load_mission({{0, 0, -kAlt}, {-3000, -3000, -kAlt}}, constraints()), "");
  play(ap, log, 0, 500);  // at north 100
  ASSERT_EQ(ap.set_mode(FlightMode::kLoiter), "");
  const vehicle::ActuatorCommands c = play(ap, log, 500, 550);
  EXPECT_TRUE(ap.status().circle_clear);
  EXPECT_LT(c.roll_cmd_rad, -0.1) << "left: the right-hand circle meets the block";
}

TEST(FlightComputer, LoiterAndPauseAreRefusedInAStreetNoCircleFits) {
  // A street 30 m wide between blocks on both sides, narrower than any circle at the turn
  // radius: neither circle keeps clear, so neither loiter nor pause is flown into a wall.
  const world::World map = map_with({block(-500, 1500, 15, 300), block(-500, 1500, -300, -15)});
  Autopilot ap(AutopilotParams{}, hand_gains());
  ap.set_map(&map);
  ASSERT_EQ(ap.arm(true), "");
  const auto log = recorded_flight_north(20.0);
  ASSERT_EQ(ap.load_mission({{0, 0, -kAlt}, {3000, 0, -kAlt}}, constraints()), "");
  play(ap, log, 0, 500);
  const std::string refused = ap.set_mode(FlightMode::kLoiter);
  EXPECT_NE(refused.find("no circle"), std::string::npos) << refused;
  EXPECT_EQ(ap.status().mode, FlightMode::kAuto);
  EXPECT_FALSE(ap.status().circling);
  EXPECT_NE(ap.pause(), "");
  EXPECT_FALSE(ap.status().paused);
  // Out of the street, over open ground, both are taken.
  ap.set_map(nullptr);
  EXPECT_EQ(ap.pause(), "");
  EXPECT_EQ(ap.set_mode(FlightMode::kLoiter), "");
}

TEST(FlightComputer, ReturnFliesHomeStraightWhenItCanElseTurnsOrGoesRoundTheMap) {
  const auto log = recorded_flight_north(30.0, 200.0);
  {
    // Home ahead, nothing in the way: straight there.
    Autopilot ap(AutopilotParams{}, hand_gains());
    ASSERT_EQ(ap.arm(true), "");
    ASSERT_EQ(ap.load_mission({{200, 0, -kAlt}, {3000, 3000, -kAlt}}, constraints()), "");
    ASSERT_EQ(ap.set_home({2000, 0, -kAlt}), "");
    play(ap, log, 0, 500);
    ASSERT_EQ(ap.set_mode(FlightMode::kReturn), "");
    ASSERT_EQ(ap.mission_waypoints().size(), 2u);
    EXPECT_EQ(ap.mission_waypoints().back(), Vec3(2000, 0, -kAlt));
  }
  {
    // Home behind the aircraft: no straight line from its course; a way planned over open ground.
    Autopilot ap(AutopilotParams{}, hand_gains());
    ASSERT_EQ(ap.arm(true), "");
    ASSERT_EQ(ap.load_mission(kNorthThenEast, constraints()), "");
    play(ap, log, 0, 500);
    ASSERT_EQ(ap.set_mode(FlightMode::kReturn), "");
    EXPECT_EQ(ap.status().mode, FlightMode::kReturn);
    EXPECT_GT(ap.mission_waypoints().size(), 2u);
    EXPECT_EQ(ap.mission_waypoints().back(), kNorthThenEast.front()) << "home: the first mission's start";
    play(ap, log, 500, 520);
    EXPECT_EQ(ap.status().mission_item, 1u) << "the item to go back to";
    // Auto again: the mission's item it left.
    play(ap, log, 520, 600);
    ASSERT_EQ(ap.set_mode(FlightMode::kAuto), "");
    EXPECT_EQ(ap.mission_waypoints().back(), kNorthThenEast.back());
  }
  {
    // A block between the aircraft (north 300) and home (north 0).
    const world::World map = map_with({block(120, 180, -150, 150)});
    Autopilot ap(AutopilotParams{}, hand_gains());
    ap.set_map(&map);
    ASSERT_EQ(ap.arm(true), "");
    ASSERT_EQ(ap.set_home({0, 0, -kAlt}), "");
    ASSERT_EQ(ap.load_mission({{200, 0, -kAlt}, {3000, 0, -kAlt}}, constraints()), "");
    play(ap, log, 0, 500);
    ASSERT_EQ(ap.set_mode(FlightMode::kReturn), "");
    const std::vector<Vec3>& way = ap.mission_waypoints();
    ASSERT_GT(way.size(), 2u) << "planned round the block";
    EXPECT_EQ(way.back(), Vec3(0, 0, -kAlt));
    for (std::size_t i = 1; i < way.size(); ++i)
      EXPECT_TRUE(map.segment_free(way[i - 1], way[i], constraints().clearance_m)) << i;
  }
  Autopilot no_home(AutopilotParams{}, hand_gains());
  EXPECT_NE(no_home.set_home({NAN, 0, 0}), "");
}

}  // namespace
}  // namespace mavoid::flight
