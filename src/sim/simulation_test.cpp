// The simulation loop end to end: planned paths flown through random cities, with and without
// wind, by both models; determinism by seed; collisions found and located.
#include <gtest/gtest.h>

#include "mavoid/planning/rrt.hpp"
#include "mavoid/sim/simulation.hpp"
#include "mavoid/world/city.hpp"
#include "mavoid/tuning/gains.hpp"

namespace mavoid::sim {
namespace {

using geometry::ned_from;

world::CityParams paper_city(std::uint64_t seed) {
  world::CityParams c;  // §VI.B: 30 m streets, 10 x 10 blocks
  c.seed = seed;
  return c;
}

// Plans corner to corner at 50 m through a city (the paper's case) and returns the mission.
std::optional<Mission> plan_mission(const world::World& w, std::uint64_t seed, double turn_radius_m = 50.0) {
  planning::PlannerParams p;
  p.flight.turn_radius_m = turn_radius_m;
  p.flight.altitude_m = 50.0;
  p.max_iterations = 20000;
  geometry::Rng rng(seed);
  const planning::PlanResult r = planning::plan_path(w, ned_from(0, 0, 50), ned_from(800, 800, 50), p, rng);
  if (r.status != planning::PlanStatus::kFound) return std::nullopt;
  return Mission{r.waypoints, p.flight};
}

SimParams guidance_params(std::uint64_t seed) {
  SimParams s;
  s.model = aircraft::ModelKind::kGuidance;
  s.seed = seed;
  return s;
}

// Sensors without noise: the autopilot's estimate is the truth, so what remains of the
// cross-track error is the autopilot's tracking alone.
SimParams perfect_sensors(SimParams s) {
  aircraft::SensorParams& p = s.sensors;
  p.gps_sigma_ne_m = p.gps_sigma_d_m = p.gps_velocity_sigma_mps = 0.0;
  p.gyro_sigma_radps = p.attitude_sigma_rad = p.pitot_sigma_pa = p.baro_sigma_pa = p.rangefinder_sigma_m = 0.0;
  return s;
}

void expect_clean_flight(const FlightResult& r, const std::string& what) {
  ASSERT_EQ(r.status, SimStatus::kOk) << what << ": " << r.message;
  // It flew the whole trajectory: ended at its end, after as long as the trajectory takes.
  ASSERT_FALSE(r.telemetry.empty()) << what;
  ASSERT_FALSE(r.planned_trajectory.empty()) << what;
  const planning::FlownPiece& last = r.planned_trajectory.back();
  const Vec2 end = last.is_arc ? last.arc.end() : last.segment.b;
  // (it stops on the half-plane through the end, off it sideways by no more than it strays)
  EXPECT_LT((r.telemetry.back().position_ned_m.head<2>() - end).norm(),
            r.summary.max_cross_track_m + r.summary.max_navigation_error_m + 1.0) << what;
  double length = 0.0;
  for (const auto& piece : r.planned_trajectory) length += piece.length_m();
  EXPECT_GT(r.summary.distance_flown_m, 0.97 * length) << what;
  EXPECT_GT(r.summary.flight_time_s, 0.97 * length / 30.0) << what;  // no faster than 30 m/s over the ground
  EXPECT_FALSE(r.summary.collided) << what << ": hit " << (r.summary.collision ? r.summary.collision->obstacle : "")
                                   << " at t = " << (r.summary.collision ? r.summary.collision->t_s : 0.0);
  EXPECT_TRUE(r.summary.completed) << what << ": " << r.summary.end_reason;
  EXPECT_GT(r.summary.min_clearance_m, 0.0) << what;
}

// §VI-VII: planned paths through random cities are flown without collision; the planner's
// 5 m clearance covers the tracking error.
TEST(Simulation, PlannedPathsThroughRandomCitiesAreFlownWithoutCollision) {
  int flown = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const world::World w = world::generate_city(paper_city(seed));
    const auto mission = plan_mission(w, seed);
    if (!mission) continue;
    ++flown;
    const FlightResult r = fly(w, *mission, guidance_params(seed));
    expect_clean_flight(r, "city " + std::to_string(seed));
    // The tracking error alone stays well inside the planner's 5 m clearance; with the GPS's
    // drift (Beard and McLain's Gauss-Markov model: about 2 m in 100 s) it may not.
    const FlightResult exact = fly(w, *mission, perfect_sensors(guidance_params(seed)));
    expect_clean_flight(exact, "city " + std::to_string(seed) + ", perfect sensors");
    EXPECT_LT(exact.summary.max_cross_track_m, 3.5) << "city " << seed;
    EXPECT_LT(exact.summary.max_navigation_error_m, 0.5);  // dead reckoning between 5 Hz fixes
    EXPECT_GT(r.summary.max_navigation_error_m, 0.0);
  }
  EXPECT_GE(flown, 10);
}

// The turn radius a plan needs in 30 % wind: downwind the groundspeed is 1.3 airspeeds (20 m/s
// and 6 m/s: 60 m at 50 deg of bank, against 50 m in still air).
double windy_turn_radius_m() {
  const flight::AutopilotParams ap;
  return std::ceil(flight::turn_radius_needed_m(ap.airspeed_mps, 0.3 * ap.airspeed_mps,
                                                 ap.roll_limit_rad - geometry::deg_to_rad(5.0)));
}

// §VII.A: wind of about 30 % of airspeed, with gusts.
TEST(Simulation, PlannedPathsAreFlownInThirtyPercentWindWithGusts) {
  int flown = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const world::World w = world::generate_city(paper_city(seed));
    const auto mission = plan_mission(w, seed, windy_turn_radius_m());
    if (!mission) continue;
    ++flown;
    SimParams p = guidance_params(seed);
    const double heading = 2.0 * geometry::kPi * static_cast<double>(seed) / 12.0;
    const double wind = 0.3 * p.autopilot.airspeed_mps;
    p.wind.steady_ned_mps = {wind * std::cos(heading), wind * std::sin(heading), 0.0};
    p.wind.gusts.enabled = true;
    const FlightResult r = fly(w, *mission, p);
    expect_clean_flight(r, "windy city " + std::to_string(seed));
  }
  EXPECT_GE(flown, 10);
}

// The 6-DOF Aerosonde through 20 random cities: calm with the paper's 50 m turn radius, and in
// 30 % wind with gusts on a plan whose turn radius covers the downwind groundspeed.
TEST(Simulation, SixDofFliesPlannedPathsThroughCitiesCalmAndInWind) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const world::World w = world::generate_city(paper_city(seed));
    SimParams p;
    p.seed = seed;
    const auto calm_mission = plan_mission(w, seed);
    ASSERT_TRUE(calm_mission.has_value());
    const FlightResult calm = fly(w, *calm_mission, p);
    expect_clean_flight(calm, "6-DOF city " + std::to_string(seed));
    const auto windy_mission = plan_mission(w, seed, windy_turn_radius_m());
    ASSERT_TRUE(windy_mission.has_value());
    const double heading = 2.0 * geometry::kPi * static_cast<double>(seed) / 20.0;
    const double wind = 0.3 * p.autopilot.airspeed_mps;
    p.wind.steady_ned_mps = {wind * std::cos(heading), wind * std::sin(heading), 0.0};
    p.wind.gusts.enabled = true;
    const FlightResult windy = fly(w, *windy_mission, p);
    expect_clean_flight(windy, "6-DOF windy city " + std::to_string(seed));
  }
}

// The Ultra Stick 25e, the small airframe (1.26 m, 1.8 kg), at 17 m/s through the same 20
// cities with noisy sensors: calm, and in 30 % wind (5.1 m/s) with gusts. Its downwind turns
// need 42 m at 50 deg of bank, inside the paper's 50 m.
TEST(Simulation, UltraStickFliesPlannedPathsThroughCitiesCalmAndInWind) {
  SimParams p;
  p.airframe = aircraft::ultrastick25e_airframe();
  p.autopilot.airspeed_mps = 17.0;
  const double wind = 0.3 * p.autopilot.airspeed_mps;
  const double radius = std::max(
      50.0, std::ceil(flight::turn_radius_needed_m(17.0, wind, p.autopilot.roll_limit_rad - geometry::deg_to_rad(5.0))));
  EXPECT_EQ(radius, 50.0);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const world::World w = world::generate_city(paper_city(seed));
    p.seed = seed;
    p.wind = {};
    const auto mission = plan_mission(w, seed, radius);
    ASSERT_TRUE(mission.has_value());
    const FlightResult calm = fly(w, *mission, p);
    expect_clean_flight(calm, "Ultra Stick city " + std::to_string(seed));
    const double heading = 2.0 * geometry::kPi * static_cast<double>(seed) / 20.0;
    p.wind.steady_ned_mps = {wind * std::cos(heading), wind * std::sin(heading), 0.0};
    p.wind.gusts.enabled = true;
    const FlightResult windy = fly(w, *mission, p);
    expect_clean_flight(windy, "Ultra Stick windy city " + std::to_string(seed));
  }
}

TEST(Simulation, TurnRadiusNeededCoversTheDownwindGroundspeed) {
  // 20 m/s + 6 m/s downwind at 50 deg: 26^2 / (9.81 tan 50 deg) = 57.8 m.
  EXPECT_NEAR(flight::turn_radius_needed_m(20.0, 6.0, geometry::deg_to_rad(50.0)), 57.8, 0.05);
  EXPECT_NEAR(flight::turn_radius_needed_m(20.0, -6.0, geometry::deg_to_rad(50.0)), 57.8, 0.05);
  EXPECT_EQ(windy_turn_radius_m(), 58.0);
  // What mavoid fly plans with: the roll limit (55 deg) less the 10 deg bank reserve.
  const flight::AutopilotParams ap;
  EXPECT_NEAR(tuning::holdable_turn_radius_m(ap, 6.0), 26.0 * 26.0 / 9.81, 0.05);
  EXPECT_NEAR(tuning::holdable_turn_radius_m(ap, 0.0), 20.0 * 20.0 / 9.81, 0.05);
  // The 6-DOF Aerosonde holds 58.6 deg at 20 m/s, above the limit: the limit binds. At 15 m/s it
  // holds 21.4 deg, so 11.4 deg with the reserve; and an airframe that holds no turn, none.
  const aircraft::Airframe aerosonde = aircraft::aerosonde_airframe();
  EXPECT_EQ(tuning::holdable_turn_radius_m(ap, 6.0, &aerosonde), tuning::holdable_turn_radius_m(ap, 6.0));
  flight::AutopilotParams slow = ap;
  slow.airspeed_mps = 15.0;
  const double bank = tuning::holdable_bank_rad(slow, &aerosonde) - slow.turn_bank_reserve_rad;
  EXPECT_NEAR(geometry::rad_to_deg(bank), 11.4, 0.2);
  EXPECT_NEAR(tuning::holdable_turn_radius_m(slow, 0.0, &aerosonde), 15.0 * 15.0 / (9.81 * std::tan(bank)), 1e-9);
  flight::AutopilotParams reserved = slow;
  reserved.turn_bank_reserve_rad = geometry::deg_to_rad(21.0);
  reserved.roll_limit_rad = geometry::deg_to_rad(40.0);
  EXPECT_TRUE(std::isinf(tuning::holdable_turn_radius_m(reserved, 0.0, &aerosonde)));
}

TEST(Simulation, TheSameSeedGivesTheSameFlightAndAnotherSeedAnother) {
  const world::World w = world::generate_city(paper_city(4));
  const auto mission = plan_mission(w, 4);
  ASSERT_TRUE(mission.has_value());
  SimParams p = guidance_params(11);
  p.wind.steady_ned_mps = {2, 2, 0};
  p.wind.gusts.enabled = true;
  const FlightResult a = fly(w, *mission, p);
  const FlightResult b = fly(w, *mission, p);
  ASSERT_EQ(a.telemetry.size(), b.telemetry.size());
  for (std::size_t i = 0; i < a.telemetry.size(); ++i)
    ASSERT_EQ(a.telemetry[i].position_ned_m, b.telemetry[i].position_ned_m) << i;
  p.seed = 12;
  const FlightResult c = fly(w, *mission, p);
  bool differs = false;
  for (std::size_t i = 0; i < std::min(a.telemetry.size(), c.telemetry.size()); ++i)
    differs = differs || a.telemetry[i].position_ned_m != c.telemetry[i].position_ned_m;
  EXPECT_TRUE(differs);
}

TEST(Simulation, ACollisionIsReportedWithWhereAndWhen) {
  // One 40 m tall building across a straight path at 30 m.
  world::Building b;
  b.footprint = geometry::make_rectangle({380, -20}, {420, 20});
  b.top_alt_m = 40;
  b.id = "the tower";
  world::WorldBounds bounds;
  bounds.horizontal.extend(Vec2{-200, -200});
  bounds.horizontal.extend(Vec2{1200, 200});
  const world::World w(bounds, world::Terrain::flat(), {b});
  Mission m;
  m.waypoints = {ned_from(0, 0, 30), ned_from(1000, 0, 30)};
  const FlightResult r = fly(w, m, guidance_params(1));
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  ASSERT_TRUE(r.summary.collided);
  ASSERT_TRUE(r.summary.collision.has_value());
  EXPECT_NE(r.summary.collision->obstacle.find("the tower"), std::string::npos);
  EXPECT_NEAR(r.summary.collision->position_ned_m.x(), 380.0, 1.0);  // at the south face
  EXPECT_NEAR(r.summary.collision->t_s, 380.0 / flight::AutopilotParams{}.airspeed_mps, 0.5);
  EXPECT_EQ(r.summary.end_reason, "collision");
  EXPECT_FALSE(r.summary.completed);
  bool event = false;
  for (const Event& e : r.events) event = event || e.kind == EventKind::kCollision;
  EXPECT_TRUE(event);
  // Flying on through it when asked: the flight completes but stays marked as collided.
  SimParams on = guidance_params(1);
  on.stop_on_collision = false;
  const FlightResult through = fly(w, m, on);
  EXPECT_TRUE(through.summary.collided);
  EXPECT_TRUE(through.summary.completed);
}

// The laser (§IV.A) on a flight at a tower: the aircraft's scheduler aims, the simulated laser
// fires at 3 Hz, the returns land in the aircraft's memory as points on the tower's face, seen
// from as far as the laser reaches.
TEST(Simulation, TheLaserSeesTheTowerAheadFromAsFarAsItReaches) {
  world::Building b;
  b.footprint = geometry::make_rectangle({600, -20}, {640, 20});
  b.top_alt_m = 80;
  b.id = "tower";
  world::WorldBounds bounds;
  bounds.horizontal.extend(Vec2{-200, -300});
  bounds.horizontal.extend(Vec2{1200, 300});
  const world::World w(bounds, world::Terrain::flat(), {b});
  Mission m;
  m.waypoints = {ned_from(0, 0, 40), ned_from(1000, 0, 40)};
  SimParams p = guidance_params(3);
  p.laser_enabled = true;
  p.reactive.avoid = false;  // look only
  const world::World map(bounds, world::Terrain::flat(), {});  // the tower is not on it
  Simulation sim(w, m, p, &map);
  ASSERT_EQ(sim.init(), "");
  double first_hit_range = 0.0;
  while (sim.step()) {
    const auto* points = sim.autopilot().points();
    ASSERT_NE(points, nullptr);
    if (first_hit_range == 0.0) {
      for (std::size_t i = 0; i < points->size(); ++i)
        if ((*points)[i].hit) first_hit_range = 600.0 - sim.truth().position_ned_m.x();
    }
  }
  const FlightResult r = sim.take_result();
  EXPECT_TRUE(r.summary.collided);  // this flight only looks
  EXPECT_GT(first_hit_range, 300.0);
  EXPECT_LE(first_hit_range, 400.0 + 1.0);
  int shots = 0, hits_on_face = 0;
  for (const Event& e : r.events) {
    if (e.kind != EventKind::kLaserShot) continue;
    ++shots;
    if (e.detail.find("hit") != std::string::npos && std::abs(e.position_ned_m.x() - 600.0) < 2.0) ++hits_on_face;
  }
  EXPECT_NEAR(shots, 3.0 * r.summary.flight_time_s, 2.0);
  EXPECT_GE(hits_on_face, 10);
}

TEST(Simulation, EventsNameEveryWaypointAndTelemetryIsPeriodic) {
  const world::World w = world::generate_city(paper_city(2));
  const auto mission = plan_mission(w, 2);
  ASSERT_TRUE(mission.has_value());
  const FlightResult r = fly(w, *mission, guidance_params(2));
  ASSERT_TRUE(r.summary.completed);
  std::vector<std::size_t> reached;
  for (const Event& e : r.events)
    if (e.kind == EventKind::kWaypointSwitch) reached.push_back(e.waypoint);
  // One switch per waypoint after the start (the last one ends the flight).
  EXPECT_EQ(reached.size(), mission->waypoints.size() - 1);
  EXPECT_EQ(r.summary.waypoints_reached, mission->waypoints.size() - 1);
  ASSERT_GT(r.telemetry.size(), 10u);
  for (std::size_t i = 1; i + 1 < r.telemetry.size(); ++i)
    EXPECT_NEAR(r.telemetry[i].t_s - r.telemetry[i - 1].t_s, 0.1, 1e-6);
  EXPECT_EQ(r.events.back().kind, EventKind::kFinished);
}

// The tracking verdict: a flight that ends without a collision is not "fine" when the aircraft
// could not hold the altitude, airspeed or path it was commanded.
TEST(Simulation, TheTrackingVerdictSaysWhenThePlanWasNotHeld) {
  const world::World w = world::generate_city(paper_city(1));
  Mission m;
  m.waypoints = {ned_from(0, 0, 50), ned_from(0, 800, 50)};  // east, along the first street
  for (const auto model : {aircraft::ModelKind::kGuidance, aircraft::ModelKind::kSixDof}) {
    SimParams p = guidance_params(1);
    p.model = model;
    const std::string what = to_string(model);
    const FlightResult calm = fly(w, m, p);
    ASSERT_EQ(calm.status, SimStatus::kOk) << calm.message;
    EXPECT_TRUE(calm.summary.tracking_held) << what << ": " << calm.summary.tracking_exceeded.size();
    EXPECT_EQ(calm.summary.altitude_bound_m, std::max(m.flight.clearance_m, kMinTrackingBoundM));
    EXPECT_LT(calm.summary.max_altitude_error_m, calm.summary.altitude_bound_m);
    EXPECT_LT(calm.summary.max_airspeed_error_mps, calm.summary.airspeed_bound_mps);

    // A tighter bound than the flight kept is named, with the value that broke it.
    SimParams tight = p;
    tight.tracking.cross_track_m = 1e-4;
    const FlightResult strict = fly(w, m, tight);
    EXPECT_FALSE(strict.summary.tracking_held) << what;
    ASSERT_FALSE(strict.summary.tracking_exceeded.empty());
    EXPECT_NE(strict.summary.tracking_exceeded[0].find("cross-track"), std::string::npos);
  }
  // A 30 m/s updraft carries the 6-DOF aircraft far above its altitude without a collision.
  SimParams updraft = guidance_params(1);
  updraft.model = aircraft::ModelKind::kSixDof;
  updraft.wind.steady_ned_mps = {0.0, 0.0, -30.0};
  const FlightResult r = fly(w, m, updraft);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  EXPECT_FALSE(r.summary.collided);
  EXPECT_FALSE(r.summary.tracking_held);
  EXPECT_GT(r.summary.max_altitude_error_m, 100.0);
  bool named = false;
  for (const std::string& e : r.summary.tracking_exceeded) named = named || e.find("altitude error") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(Simulation, AFlightThatWouldTakeTooManyStepsIsRefusedAtOnce) {
  const world::World w = world::generate_city(paper_city(1));
  Mission m;
  m.waypoints = {ned_from(0, 0, 50), ned_from(800, 0, 50)};
  SimParams p = guidance_params(1);
  p.dt_s = 1e-9;  // within sim.dt_s's range, but 10^11 steps for this flight
  FlightResult r = fly(w, m, p);
  EXPECT_EQ(r.status, SimStatus::kBadInput);
  EXPECT_NE(r.message.find("steps"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("sim.dt_s"), std::string::npos) << r.message;
  p.max_time_s = 9e5;  // a given budget too: 9e8 steps at 1 ms
  p.dt_s = 0.001;
  EXPECT_EQ(fly(w, m, p).status, SimStatus::kBadInput);
}

TEST(Simulation, MissionsThatCannotBeFlownAreRejected) {
  const world::World w = world::generate_city(paper_city(1));
  Mission u_turn;  // a 180 deg turn has no kappa-corner
  u_turn.waypoints = {ned_from(0, 0, 50), ned_from(500, 0, 50), ned_from(0, 0, 50)};
  FlightResult r = fly(w, u_turn, guidance_params(1));
  EXPECT_EQ(r.status, SimStatus::kBadInput);
  EXPECT_NE(r.message.find("waypoint 1"), std::string::npos) << r.message;
  Mission hairpin;  // a 179.9 deg turn whose corner is far longer than its legs
  hairpin.waypoints = {ned_from(0, 0, 50), ned_from(500, 0, 50), ned_from(0, 1, 50)};
  r = fly(w, hairpin, guidance_params(1));
  EXPECT_EQ(r.status, SimStatus::kBadInput);
  Mission headwind;
  headwind.waypoints = {ned_from(0, 0, 50), ned_from(800, 0, 50)};
  SimParams p = guidance_params(1);
  p.wind.steady_ned_mps = {-25.0, 0.0, 0.0};
  r = fly(w, headwind, p);
  EXPECT_EQ(r.status, SimStatus::kTrimFailed);
  EXPECT_NE(r.message.find("headwind"), std::string::npos) << r.message;
}

TEST(Simulation, AnAirframeWithoutRollControlIsRejected) {
  const world::World w = world::generate_city(paper_city(1));
  Mission m;
  m.waypoints = {ned_from(0, 0, 50), ned_from(800, 0, 50)};
  SimParams p;
  p.airframe.c_ell_delta_a = 0.0;
  p.airframe.c_n_delta_a = 0.0;
  const FlightResult r = fly(w, m, p);
  EXPECT_EQ(r.status, SimStatus::kBadInput);
  EXPECT_NE(r.message.find("a_phi2"), std::string::npos) << r.message;
}

// Gains are the flight computer's parameters: the ones the simulator would design, given, fly
// the same flight; designed for the nominal Aerosonde and flown on one a fifth heavier, they fly
// a flight of their own (not the heavier one's redesign), and still the whole mission.
TEST(Simulation, GivenGainsAreFlownAsGivenEvenOnAnotherAirframe) {
  const world::World w = world::generate_city(paper_city(3));
  const auto mission = plan_mission(w, 3);
  ASSERT_TRUE(mission.has_value());
  SimParams designed;
  designed.seed = 3;
  const tuning::GainsDesign nominal = tuning::design_gains_for(designed.autopilot, designed.airframe);
  ASSERT_TRUE(nominal.ok()) << nominal.error;
  SimParams given = designed;
  given.gains = nominal.gains;
  const FlightResult a = fly(w, *mission, designed);
  const FlightResult b = fly(w, *mission, given);
  ASSERT_EQ(a.telemetry.size(), b.telemetry.size());
  for (std::size_t i = 0; i < a.telemetry.size(); ++i)
    ASSERT_EQ(a.telemetry[i].position_ned_m, b.telemetry[i].position_ned_m) << "row " << i;

  SimParams heavy = designed;
  heavy.airframe.mass_kg *= 1.2;
  SimParams heavy_nominal_gains = heavy;
  heavy_nominal_gains.gains = nominal.gains;
  const FlightResult redesigned = fly(w, *mission, heavy);
  const FlightResult mismatched = fly(w, *mission, heavy_nominal_gains);
  expect_clean_flight(mismatched, "heavy Aerosonde on the nominal gains");
  ASSERT_FALSE(redesigned.telemetry.empty());
  bool differs = redesigned.telemetry.size() != mismatched.telemetry.size();
  for (std::size_t i = 0; !differs && i < redesigned.telemetry.size(); ++i)
    differs = redesigned.telemetry[i].position_ned_m != mismatched.telemetry[i].position_ned_m;
  EXPECT_TRUE(differs) << "the given gains were redesigned for the airframe flown";

  SimParams broken = given;
  broken.gains->kp_roll = std::nan("");
  EXPECT_NE(validate(broken).find("sim.gains.kp_roll"), std::string::npos) << validate(broken);
  const FlightResult refused = fly(w, *mission, broken);
  EXPECT_EQ(refused.status, SimStatus::kBadInput);
  broken.gains = nominal.gains;
  broken.gains->aileron_limit_rad = -0.1;
  EXPECT_NE(validate(broken).find("sim.gains.aileron_limit_rad"), std::string::npos) << validate(broken);
}

TEST(Simulation, BadParametersAreRejectedWithTheField) {
  const world::World w = world::generate_city(paper_city(1));
  Mission m;
  m.waypoints = {ned_from(0, 0, 50), ned_from(800, 0, 50)};
  SimParams p = guidance_params(1);
  p.dt_s = 0.5;
  FlightResult r = fly(w, m, p);
  EXPECT_EQ(r.status, SimStatus::kBadInput);
  EXPECT_NE(r.message.find("sim.dt_s"), std::string::npos);
  m.waypoints.pop_back();
  r = fly(w, m, guidance_params(1));
  EXPECT_EQ(r.status, SimStatus::kBadInput);
}

TEST(Simulation, ARunEndsByTimeoutWhenTheBudgetIsShort) {
  const world::World w = world::generate_city(paper_city(1));
  Mission m;
  m.waypoints = {ned_from(0, 0, 50), ned_from(800, 0, 50)};
  SimParams p = guidance_params(1);
  p.max_time_s = 5.0;
  const FlightResult r = fly(w, m, p);
  EXPECT_EQ(r.summary.end_reason, "timeout");
  EXPECT_NEAR(r.summary.flight_time_s, 5.0, 0.011);
}


// The map's bounds are the user's geofence: the summary says how far outside them the aircraft
// flew (the final orbit round a last waypoint near the edge leaves them), and nothing for a
// flight that stays inside; and the margin its replans had beyond them.
TEST(Simulation, TheSummarySaysHowFarOutsideTheMapsBoundsTheAircraftFlew) {
  world::WorldBounds bounds;
  bounds.horizontal.extend(geometry::Vec2{-200, -200});
  bounds.horizontal.extend(geometry::Vec2{1000, 200});
  const world::World field(bounds, world::Terrain::flat(), {});
  SimParams p = guidance_params(1);
  p.end_with_mission = false;
  p.max_time_s = 90.0;
  Mission edge;
  edge.waypoints = {ned_from(0, 0, 50), ned_from(990, 0, 50)};
  edge.flight.turn_radius_m = 40.0;
  const FlightResult out = fly(field, edge, p);
  EXPECT_EQ(out.status, SimStatus::kOk) << out.message;
  // The orbit round (990, 0) reaches north 990 + its radius, at most two turn radii with the
  // turn onto it.
  EXPECT_GT(out.summary.max_outside_bounds_m, 10.0);
  EXPECT_LT(out.summary.max_outside_bounds_m, 2.0 * 40.0 + 10.0);
  Mission inside = edge;
  inside.waypoints.back() = ned_from(600, 0, 50);
  const FlightResult in = fly(field, inside, p);
  EXPECT_EQ(in.summary.max_outside_bounds_m, 0.0);
  EXPECT_EQ(in.summary.bounds_margin_m, 0.0);  // no laser, no replans
  p.laser_enabled = true;
  p.reactive.replan.bounds_margin_m = 150.0;
  EXPECT_EQ(fly(field, inside, p).summary.bounds_margin_m, 150.0);
}

// §III.D constant height above ground over rolling terrain (a planned path), both models: the
// rangefinder's height is held within a few metres and the aircraft never touches the ground.
TEST(Simulation, ConstantHeightOverRollingTerrainIsHeld) {
  world::HeightGrid g;
  g.rows = g.cols = 121;
  g.spacing_north_m = g.spacing_east_m = 10.0;
  g.north_of_row0_m = 1100.0;
  g.east_of_col0_m = -100.0;
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      const double n = g.north_of_row0_m - static_cast<double>(r) * g.spacing_north_m;
      const double e = g.east_of_col0_m + static_cast<double>(c) * g.spacing_east_m;
      g.heights_m.push_back(30.0 + 20.0 * std::sin(n / 150.0) * std::cos(e / 200.0));
    }
  }
  const world::Terrain terrain = world::Terrain::from_grid(g);
  world::WorldBounds bounds;
  bounds.horizontal = g.extent();
  bounds.max_alt_m = 400.0;
  const world::World w(bounds, terrain, {});
  planning::PlannerParams p;
  p.flight.mode = planning::AltitudeMode::kConstantHeight;
  p.flight.height_agl_m = 40.0;
  p.flight.max_climb_rad = p.flight.max_descent_rad = 0.3;
  geometry::Rng rng(3);
  const auto start = ned_from(0, 0, 40.0 + terrain.height_at({0, 0}));
  const auto goal = ned_from(1000, 1000, 40.0 + terrain.height_at({1000, 1000}));
  const planning::PlanResult plan = planning::plan_path(w, start, goal, p, rng);
  ASSERT_EQ(plan.status, planning::PlanStatus::kFound) << plan.message;
  for (const auto model : {aircraft::ModelKind::kGuidance, aircraft::ModelKind::kSixDof}) {
    SimParams sp;
    sp.model = model;
    const FlightResult r = fly(w, Mission{plan.waypoints, plan.flight}, sp);
    expect_clean_flight(r, to_string(model));
    double worst = 0.0;
    for (std::size_t i = 50; i < r.telemetry.size(); ++i) {  // after the first 5 s
      const TelemetrySample& t = r.telemetry[i];
      worst = std::max(worst, std::abs(geometry::altitude_of(t.position_ned_m) - t.terrain_height_m - 40.0));
    }
    // The hold sees only the rangefinder, so it lags the ground: on this terrain (up to
    // 2.7 m/s of rise at 20 m/s) the worst was 4.4 m (guidance model, climb limit 3 m/s).
    EXPECT_LT(worst, 5.0) << to_string(model);
  }
}

// A climb far steeper than the aircraft can hold: the altitude falls behind its command, and
// the flight says so, as events (one when an episode has lasted long enough to count, one when
// it ends) and in the summary's envelope figures, which add up to the events.
TEST(Envelope, AClimbBeyondTheAircraftIsReportedAsEpisodes) {
  const world::World open(world::WorldBounds{geometry::Box2{{-500, -500}, {3000, 3000}}, 0.0, 3000.0},
                          world::Terrain::flat(0.0), {});
  Mission m;
  m.flight.mode = planning::AltitudeMode::kConstantClimb;
  m.flight.turn_radius_m = 80.0;
  m.waypoints = {ned_from(0, 0, 100), ned_from(800, 0, 560), ned_from(2000, 0, 560)};  // 30 deg up
  SimParams p;
  p.model = aircraft::ModelKind::kSixDof;
  const FlightResult r = fly(open, m, p);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  const FlightSummary& s = r.summary;
  EXPECT_GE(s.altitude_excursions, 1U);
  EXPECT_GT(s.altitude_excursion_time_s, 1.0);
  std::size_t altitude_events = 0, saturation_events = 0, stall_events = 0;
  double last_t = -1.0;
  for (const Event& e : r.events) {
    EXPECT_GE(e.t_s, last_t);  // events stay in time order
    last_t = e.t_s;
    altitude_events += e.kind == EventKind::kAltitudeError ? 1 : 0;
    saturation_events += e.kind == EventKind::kSaturation ? 1 : 0;
    stall_events += e.kind == EventKind::kStall ? 1 : 0;
  }
  EXPECT_EQ(altitude_events, 2 * s.altitude_excursions);
  EXPECT_EQ(saturation_events, 2 * s.saturations);
  EXPECT_EQ(stall_events, 2 * s.stalls);
  EXPECT_GT(s.max_alpha_rad, 0.0);

  // A level mission well inside the envelope has none of them.
  Mission level = m;
  level.flight.mode = planning::AltitudeMode::kConstantAltitude;
  level.waypoints = {ned_from(0, 0, 100), ned_from(800, 0, 100), ned_from(2000, 0, 100)};
  const FlightResult calm = fly(open, level, p);
  EXPECT_EQ(calm.summary.altitude_excursions + calm.summary.saturations + calm.summary.stalls, 0U);
  for (const Event& e : calm.events)
    if (e.kind == EventKind::kStall || e.kind == EventKind::kSaturation || e.kind == EventKind::kAltitudeError)
      ADD_FAILURE() << e.t_s << " " << to_string(e.kind) << ": " << e.detail;
}

}  // namespace
}  // namespace mavoid::sim
