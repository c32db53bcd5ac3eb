// A mission made ready before take-off (mission.hpp) and the summary of one flown
// (flight_summary.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mavoid/fixtures/text.hpp"
#include "mavoid/fixtures/hand_made.hpp"
#include "mavoid/ground/flight_summary.hpp"
#include "mavoid/ground/mission.hpp"
#include "mavoid/tuning/gains.hpp"

namespace {

using namespace mavoid;
using fixtures::contains;
using geometry::ned_from;
using geometry::Vec2;
using geometry::Vec3;


world::World open_ground() {
  world::WorldBounds b;
  b.horizontal.extend(Vec2(-3000, -3000));
  b.horizontal.extend(Vec2(3000, 3000));
  b.min_alt_m = 0.0;
  b.max_alt_m = 500.0;
  return world::World(b, world::Terrain::flat(), {});
}

world::World one_tower() {
  const world::World g = open_ground();
  return world::World(g.bounds(), g.terrain(), {{geometry::make_rectangle({400, -20}, {440, 20}), 0.0, 120.0, "tower"}});
}

// The guidance model at 20 m/s in calm air; the trial needing less than the clearance asked.
sim::SimParams guidance_aircraft() {
  sim::SimParams p;
  p.model = aircraft::ModelKind::kGuidance;
  return p;
}
sim::TrackingTrial easy_trial() {
  sim::TrackingTrial t;
  t.flights = 4;
  t.max_cross_track_m = 0.5;
  t.max_altitude_error_m = 0.4;
  t.needed_clearance_m = 1.0;
  return t;
}

TEST(PlanEndpoints, TheScenariosElseTheCitysCornersElseAnError) {
  io::Scenario sc;
  world::CityParams city;
  const ground::Endpoints corners = ground::plan_endpoints(sc, city);
  ASSERT_TRUE(corners.error.empty());
  EXPECT_EQ(corners.start, world::city_default_start(city));
  EXPECT_EQ(corners.goal, world::city_default_goal(city));

  sc.start = ned_from(1, 2, 30);
  sc.goal = ned_from(400, 500, 60);
  const ground::Endpoints given = ground::plan_endpoints(sc, std::nullopt);
  ASSERT_TRUE(given.error.empty());
  EXPECT_EQ(given.start, *sc.start);
  EXPECT_EQ(given.goal, *sc.goal);

  io::Scenario no_goal;
  no_goal.start = ned_from(0, 0, 50);
  EXPECT_TRUE(contains(ground::plan_endpoints(no_goal, std::nullopt).error, "--goal"));
  EXPECT_TRUE(contains(ground::plan_endpoints(io::Scenario{}, std::nullopt).error, "--start"));
}

TEST(GivenMission, ZeroTargetsAreTheFirstWaypointsAsThePlannerTakesThem) {
  const world::World hills = fixtures::grid_world();
  const std::vector<Vec3> wps{ned_from(0, 0, 90), ned_from(150, 0, 95)};
  planning::FlightConstraints f;
  f.mode = planning::AltitudeMode::kConstantAltitude;
  EXPECT_EQ(ground::given_mission(wps, f, hills.terrain()).flight.altitude_m, 90.0);
  f.altitude_m = 70.0;
  EXPECT_EQ(ground::given_mission(wps, f, hills.terrain()).flight.altitude_m, 70.0);

  planning::FlightConstraints h;
  h.mode = planning::AltitudeMode::kConstantHeight;
  const sim::Mission m = ground::given_mission(wps, h, hills.terrain());
  EXPECT_DOUBLE_EQ(m.flight.height_agl_m, 90.0 - hills.terrain().height_at(Vec2(0, 0)));
  EXPECT_EQ(m.waypoints, wps);

  planning::FlightConstraints climb;
  climb.mode = planning::AltitudeMode::kConstantClimb;
  const sim::Mission c = ground::given_mission(wps, climb, hills.terrain());
  EXPECT_EQ(c.flight.altitude_m, 0.0);
  EXPECT_EQ(c.flight.height_agl_m, 0.0);

  // The same reading as the planner's.
  for (const planning::AltitudeMode mode : planning::kAltitudeModes) {
    planning::FlightConstraints p;
    p.mode = mode;
    const planning::FlightConstraints resolved = planning::with_start_targets(p, 90.0, 90.0 - hills.terrain().height_at(Vec2(0, 0)));
    const sim::Mission g = ground::given_mission(wps, p, hills.terrain());
    EXPECT_EQ(g.flight.altitude_m, resolved.altitude_m);
    EXPECT_EQ(g.flight.height_agl_m, resolved.height_agl_m);
  }
}

TEST(GivenPath, WhatNoWorldMakesFlyableIsRefusedAndAnObstacleIsANote) {
  planning::FlightConstraints f;
  f.altitude_m = 50.0;
  sim::Mission hairpin{{ned_from(0, 0, 50), ned_from(800, 0, 50), ned_from(0, 30, 50)}, f};
  const ground::GivenPathCheck sharp = ground::check_given_path(open_ground(), hairpin);
  EXPECT_FALSE(sharp.cannot_fly.empty());

  sim::Mission through{{ned_from(0, 0, 50), ned_from(900, 0, 50)}, f};
  const ground::GivenPathCheck blocked = ground::check_given_path(one_tower(), through);
  EXPECT_TRUE(blocked.cannot_fly.empty());
  EXPECT_FALSE(blocked.breaks_rules.empty());

  const ground::GivenPathCheck clear = ground::check_given_path(open_ground(), through);
  EXPECT_TRUE(clear.cannot_fly.empty());
  EXPECT_TRUE(clear.breaks_rules.empty());
}

TEST(PlanBeyondAircraft, EachLimitThePlanPassesIsOneSentenceWithItsNumbers) {
  const sim::SimParams aircraft = guidance_aircraft();
  const world::World w = open_ground();
  const double holdable_m = tuning::holdable_turn_radius_m(aircraft.autopilot, 0.0, nullptr);
  ASSERT_TRUE(std::isfinite(holdable_m));

  planning::FlightConstraints ok;
  ok.turn_radius_m = std::ceil(holdable_m) + 10.0;
  ok.clearance_m = 5.0;
  const sim::Mission level{{ned_from(0, 0, 50), ned_from(900, 0, 50)}, ok};
  EXPECT_TRUE(ground::plan_beyond_aircraft(aircraft, level, w, easy_trial()).empty());

  planning::FlightConstraints tight = ok;
  tight.turn_radius_m = 0.5 * holdable_m;
  const std::vector<std::string> turn = ground::plan_beyond_aircraft(aircraft, {level.waypoints, tight}, w, easy_trial());
  ASSERT_EQ(turn.size(), 1u);
  EXPECT_TRUE(contains(turn[0], "tighter than")) << turn[0];

  // 3 m/s at 20 m/s holds about 8.6 deg; a 20 deg climb does not.
  planning::FlightConstraints climbing = ok;
  climbing.mode = planning::AltitudeMode::kConstantClimb;
  const sim::Mission steep{{ned_from(0, 0, 50), ned_from(300, 0, 50 + 300 * std::tan(geometry::deg_to_rad(20.0)))}, climbing};
  const std::vector<std::string> slope = ground::plan_beyond_aircraft(aircraft, steep, w, easy_trial());
  ASSERT_FALSE(slope.empty());
  EXPECT_TRUE(contains(slope.back(), "leg 1 climbs at 20.0 deg")) << slope.back();

  sim::TrackingTrial wide = easy_trial();
  wide.needed_clearance_m = 9.5;
  const std::vector<std::string> clearance = ground::plan_beyond_aircraft(aircraft, level, w, wide);
  ASSERT_EQ(clearance.size(), 1u);
  EXPECT_TRUE(contains(clearance[0], "clearance 5.0 m is less than the 9.5 m")) << clearance[0];
}

TEST(PopupsOnPath, EachTowerStandsAtItsFractionOfThePathsLength) {
  const std::vector<Vec3> l_path{ned_from(0, 0, 50), ned_from(300, 0, 50), ned_from(300, 300, 50)};
  std::vector<io::Scenario::PopupOnPath> towers(3);
  towers[0].fraction = 0.0;
  towers[1].fraction = 0.5;
  towers[2].fraction = 0.75;
  towers[2].width_n_m = 15.0;
  towers[2].width_e_m = 25.0;
  towers[2].height_m = 90.0;
  const std::vector<sim::PopupBox> boxes = ground::popups_on_path(l_path, towers);
  ASSERT_EQ(boxes.size(), 3u);
  EXPECT_NEAR((boxes[0].center_ne_m - Vec2(0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((boxes[1].center_ne_m - Vec2(300, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((boxes[2].center_ne_m - Vec2(300, 150)).norm(), 0.0, 1e-9);
  EXPECT_EQ(boxes[2].width_n_m, 15.0);
  EXPECT_EQ(boxes[2].width_e_m, 25.0);
  EXPECT_EQ(boxes[2].height_m, 90.0);
  EXPECT_TRUE(ground::popups_on_path(l_path, {}).empty());
}

TEST(FlightSummary, HowTheMissionWasMadeReadyBesideTheFlightsOwnSummary) {
  const sim::FlightResult flown = fixtures::hand_flight(false);
  io::FlightInfo info;
  info.scenario = "hand";
  sim::SimParams aircraft = guidance_aircraft();
  ground::FlightSetup setup;
  setup.wall_time_s = 0.25;
  setup.flight.turn_radius_m = 60.0;
  setup.flight.clearance_m = 7.5;
  setup.turn_radius_asked_m = 50.0;
  setup.trial = easy_trial();
  setup.popups = {sim::PopupBox{Vec2(100, 200), 20, 30, 80, ""}, sim::PopupBox{Vec2(0, 0), 10, 10, 10, "mast"}};
  const nlohmann::json s = ground::flight_summary_json(flown, info, aircraft, setup);
  EXPECT_EQ(s["scenario"], "hand");  // the flight's own summary is kept
  EXPECT_EQ(s["completed"], true);
  EXPECT_EQ(s["wall_time_s"], 0.25);
  EXPECT_EQ(s["turn_radius_m"], 60.0);
  EXPECT_EQ(s["turn_radius_asked_m"], 50.0);
  EXPECT_TRUE(s["clearance_asked_m"].is_null());
  EXPECT_EQ(s["clearance_m"], 7.5);
  EXPECT_EQ(s["tracking_trial"]["flights"], 4);
  EXPECT_EQ(s["tracking_trial"]["needed_clearance_m"], 1.0);
  EXPECT_EQ(s["airframe"], "none (guidance model)");
  ASSERT_EQ(s["popups"].size(), 2u);
  EXPECT_EQ(s["popups"][0]["id"], "popup 1");
  EXPECT_EQ(s["popups"][1]["id"], "mast");
  EXPECT_EQ(s["popups"][0]["size_m"][1], 30.0);
  EXPECT_TRUE(s["laser"].is_null());
  EXPECT_TRUE(s["reactive"].is_null());

  aircraft.laser_enabled = true;
  aircraft.reactive.avoidance.turn_radius_m = 0.0;  // the mission's
  const nlohmann::json with_laser = ground::flight_summary_json(flown, info, aircraft, setup);
  EXPECT_EQ(with_laser["laser"]["range_m"], aircraft.laser.reach.range_m);
  EXPECT_EQ(with_laser["reactive"]["turn_radius_m"], 60.0);
  aircraft.reactive.avoidance.turn_radius_m = 45.0;
  EXPECT_EQ(ground::flight_summary_json(flown, info, aircraft, setup)["reactive"]["turn_radius_m"], 45.0);
}

}  // namespace
