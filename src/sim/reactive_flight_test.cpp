// The reactive planner in the loop (paper §IV-V): pop-up buildings that the map does not hold,
// seen by the laser and flown round on a triangle side, then the mission resumed.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "mavoid/sim/simulation.hpp"

namespace mavoid::sim {
namespace {

using geometry::ned_from;

world::Building box(const Vec2& centre, double width_n, double width_e, double height_m, const std::string& id = "") {
  world::Building b;
  b.footprint = geometry::make_rectangle(centre - Vec2{width_n / 2, width_e / 2}, centre + Vec2{width_n / 2, width_e / 2});
  b.top_alt_m = height_m;
  b.id = id;
  return b;
}

PopupBox popup(const Vec2& centre, double width_n, double width_e, double height_m) {
  return {centre, width_n, width_e, height_m, ""};
}

world::World open_field(std::vector<world::Building> buildings = {}) {
  world::WorldBounds bounds;
  bounds.horizontal.extend(Vec2{-400, -600});
  bounds.horizontal.extend(Vec2{1400, 600});
  return world::World(bounds, world::Terrain::flat(), std::move(buildings));
}

// Fig. 10: a straight waypoint path through one 20 m wide building; r_t 30 m, triangle_length
// 90 m, triangle_width 35 m, laser at 3 Hz.
SimParams fig10_params(aircraft::ModelKind model, std::uint64_t seed) {
  SimParams p;
  p.model = model;
  p.seed = seed;
  p.autopilot.airspeed_mps = 20.0;  // not stated in the paper; the Aerosonde sinks below about 17 m/s
  p.laser_enabled = true;
  p.laser.rate_hz = 3.0;
  p.reactive.avoidance = {90.0, 35.0, 30.0};
  return p;
}

Mission straight_north(double altitude_m = 40.0) {
  Mission m;
  m.waypoints = {ned_from(0, 0, altitude_m), ned_from(1000, 0, altitude_m)};
  m.flight.turn_radius_m = 30.0;
  return m;
}

TEST(ReactiveFlight, Fig10ABuildingOnThePathIsAvoidedAndThePathResumed) {
  const world::World map = open_field();
  const world::World truth = with_popups(map, {popup({500, 0}, 20, 20, 60)});
  for (const auto model : {aircraft::ModelKind::kGuidance, aircraft::ModelKind::kSixDof}) {
    const FlightResult r = fly(truth, straight_north(), fig10_params(model, 1), &map);
    const std::string what = to_string(model);
    ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
    EXPECT_FALSE(r.summary.collided) << what << ": " << (r.summary.collision ? r.summary.collision->obstacle : "");
    EXPECT_TRUE(r.summary.completed) << what;
    EXPECT_GE(r.summary.avoidances, 1u) << what;
    EXPECT_GE(r.summary.resumes, 1u) << what;
    EXPECT_GT(r.summary.obstacle_returns, 3u) << what;
    // It went round: at the building's row it was beside it, by at least the side's offset less
    // the building's half width, and it ended back on the path.
    double offset_at_building = 0.0;
    for (const TelemetrySample& s : r.telemetry)
      if (std::abs(s.position_ned_m.x() - 500.0) < 10.0) offset_at_building = std::max(offset_at_building, std::abs(s.position_ned_m.y()));
    EXPECT_GT(offset_at_building, 17.5) << what;
    EXPECT_LT(offset_at_building, 80.0) << what;
    EXPECT_LT(std::abs(r.telemetry.back().position_ned_m.y()), 3.0) << what;
    EXPECT_GT(r.summary.min_clearance_m, 2.0) << what;
    // Avoiding and rejoining the path are not tracking errors: the plan was held.
    EXPECT_GT(r.summary.max_cross_track_m, 15.0) << what;
    EXPECT_TRUE(r.summary.tracking_held) << what << ": " << (r.summary.tracking_exceeded.empty() ? "" : r.summary.tracking_exceeded[0]);
    // The first avoidance began before the building, no later than 1.25 triangle_length from it.
    const auto first = std::find_if(r.events.begin(), r.events.end(), [](const Event& e) { return e.kind == EventKind::kAvoidance; });
    ASSERT_NE(first, r.events.end());
    EXPECT_LT(first->position_ned_m.x(), 490.0 - 90.0 * 0.8) << what;
    EXPECT_GT(first->position_ned_m.x(), 490.0 - 1.25 * 90.0 - 10.0) << what;
  }
}

// A rejoin after an avoidance is not counted against the plan, but only for as long as flying
// ten turn radii takes (at least 20 s): an aircraft that stays off the path after that is not
// "held". With a bound it never gets within, the errors after the budget must count.
TEST(ReactiveFlight, TheRejoinAfterAnAvoidanceIsExcusedForALimitedTimeOnly) {
  const world::World map = open_field();
  const world::World truth = with_popups(map, {popup({500, 0}, 20, 20, 60)});
  SimParams p = fig10_params(aircraft::ModelKind::kGuidance, 1);
  p.tracking.cross_track_m = 1e-9;
  // Perfect sensors: before the avoidance the aircraft is on the line, so only the errors after
  // the rejoin's budget can make the largest counted error.
  aircraft::SensorParams& n = p.sensors;
  n.gps_sigma_ne_m = n.gps_sigma_d_m = n.gps_velocity_sigma_mps = 0.0;
  n.gyro_sigma_radps = n.attitude_sigma_rad = n.pitot_sigma_pa = n.baro_sigma_pa = n.rangefinder_sigma_m = 0.0;
  const FlightResult r = fly(truth, straight_north(), p, &map);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  ASSERT_GE(r.summary.resumes, 1u);
  double resume_t = 0.0;  // the last moment spent avoiding
  for (const TelemetrySample& s : r.telemetry)
    if (s.avoiding) resume_t = s.t_s;
  ASSERT_GT(resume_t, 0.0);
  const double budget_s = std::max(20.0, 10.0 * 30.0 / 20.0);
  double after = 0.0;
  for (const TelemetrySample& s : r.telemetry)
    if (s.t_s > resume_t + budget_s + 0.5 && !s.avoiding) after = std::max(after, s.cross_track_m);
  ASSERT_GT(after, 0.0) << "the flight ended within the rejoin budget; the test proves nothing";
  double before = 0.0;
  for (const TelemetrySample& s : r.telemetry)
    if (!s.avoiding && s.t_s < resume_t - 10.0 && s.cross_track_m < 5.0) before = std::max(before, s.cross_track_m);
  EXPECT_GT(after, 2.0 * before) << "before " << before << ", after " << after;
  EXPECT_GE(r.summary.max_cross_track_tracking_m, after * 0.999);
  EXPECT_FALSE(r.summary.tracking_held);
}

TEST(ReactiveFlight, PopUpsOnThePathStandWhereTheFractionSays) {
  const std::vector<Vec3> w = {ned_from(0, 0, 40), ned_from(300, 0, 40), ned_from(300, 100, 60)};
  EXPECT_EQ(point_along(w, 0.0), Vec2(0, 0));
  EXPECT_EQ(point_along(w, 0.5), Vec2(200, 0));
  EXPECT_EQ(point_along(w, 0.875), Vec2(300, 50));
  EXPECT_EQ(point_along(w, 1.0), Vec2(300, 100));
  const world::World truth = with_popups(open_field(), {popup(point_along(w, 0.5), 20, 10, 30)});
  ASSERT_EQ(truth.buildings().size(), 1u);
  EXPECT_EQ(truth.buildings()[0].id, "popup 1");
  EXPECT_TRUE(truth.point_obstruction(ned_from(200, 4, 20), 0.0).has_value());
  EXPECT_FALSE(truth.point_obstruction(ned_from(200, 6, 20), 0.0).has_value());
  EXPECT_FALSE(truth.point_obstruction(ned_from(200, 0, 31), 0.0).has_value());
}

TEST(ReactiveFlight, WithoutTheReactivePlannerTheSameFlightHitsTheBuilding) {
  const world::World map = open_field();
  const world::World truth = with_popups(map, {popup({500, 0}, 20, 20, 60)});
  SimParams p = fig10_params(aircraft::ModelKind::kGuidance, 1);
  p.reactive.avoid = false;
  const FlightResult r = fly(truth, straight_north(), p, &map);
  ASSERT_TRUE(r.summary.collided);
  EXPECT_EQ(r.summary.collision->obstacle.rfind("building popup 1", 0), 0u) << r.summary.collision->obstacle;
  EXPECT_EQ(r.summary.avoidances, 0u);
  EXPECT_GT(r.summary.obstacle_returns, 3u);  // it saw it all the same
}

TEST(ReactiveFlight, MappedBuildingsBesideThePathAreKnownAndNotAvoided) {
  // Two mapped buildings 25 m either side of the path: the laser hits them, the aircraft knows
  // them from its map and flies straight on.
  const world::World map = open_field({box({500, 45}, 40, 40, 60, "east"), box({500, -45}, 40, 40, 60, "west")});
  SimParams p = fig10_params(aircraft::ModelKind::kGuidance, 2);
  // Eq. 7 as printed: its look-ahead wanders with the bank and meets them; along the path the
  // trajectory scan would not look their way at all.
  p.reactive.scan.follow_path = false;
  const FlightResult r = fly(map, straight_north(), p, &map);
  EXPECT_FALSE(r.summary.collided);
  EXPECT_EQ(r.summary.avoidances, 0u);
  EXPECT_EQ(r.summary.replans, 0u);
  EXPECT_EQ(r.summary.obstacle_returns, 0u);
  std::size_t known = 0;
  for (const LaserRecord& l : r.laser) known += l.seen_as == flight::ReturnKind::kKnown ? 1 : 0;
  EXPECT_GT(known, 0u);
}

TEST(ReactiveFlight, APopUpLowerThanTheFlightIsFlownOver) {
  const world::World map = open_field();
  const world::World truth = with_popups(map, {popup({500, 0}, 20, 20, 20)});  // 20 m roof, flight at 40 m
  const FlightResult r = fly(truth, straight_north(), fig10_params(aircraft::ModelKind::kGuidance, 3), &map);
  EXPECT_FALSE(r.summary.collided);
  EXPECT_EQ(r.summary.avoidances, 0u);
}

TEST(ReactiveFlight, WithNoSideClearOfTheMapTheAircraftClimbsOverALowBlockAndComesBackDownOnTheMission) {
  // A street from north 300 to 700 between a tall west block (80 m) and a lower east one (roof
  // 50 m for the guidance model, 45 m for the 6-DOF Aerosonde, whose climb is gentler; flight
  // at 40 m, 5 m clearance), a pop-up tower in its mouth (north 300-320); no replan (off);
  // 150 m triangles, so that the decision comes early enough for the climb. At 40 m no
  // triangle side clears the blocks; 10-15 m higher the east side clears the lower one, and the
  // climb fits in the way before it: the aircraft climbs, flies the side over the block (below
  // its roof it would hit it), and once back on the mission past the street descends to the
  // mission's altitude, without a stall (a step command stalled the Aerosonde when a climb
  // ended, and so did descending in the steep turn back to the mission).
  for (const auto model : {aircraft::ModelKind::kGuidance, aircraft::ModelKind::kSixDof}) {
    const double roof_m = model == aircraft::ModelKind::kGuidance ? 50.0 : 45.0;
    world::Building west = box({500, -107.5}, 400, 185, 80, "west block");
    world::Building east = box({500, 107.5}, 400, 185, roof_m, "east block");
    const world::World map = open_field({west, east});
    const world::World truth = with_popups(map, {popup({310, 0}, 20, 20, 100)});
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      SimParams p = fig10_params(model, seed);
      p.reactive.replan.enabled = false;
      p.reactive.avoidance.triangle_length_m = 150.0;
      p.guidance.max_climb_rate_mps = 6.0;  // the guidance model's default 3 m/s is a gentle airframe's
      Mission m = straight_north();
      m.flight.clearance_m = 5.0;
      const FlightResult r = fly(truth, m, p, &map);
      const std::string what = fmt::format("{} seed {}", to_string(model), seed);
      ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
      EXPECT_FALSE(r.summary.collided) << what << ": " << (r.summary.collision ? r.summary.collision->obstacle : "");
      EXPECT_TRUE(r.summary.completed) << what;
      EXPECT_GE(r.summary.climbs, 1u) << what;
      double highest_m = 0.0;
      for (const TelemetrySample& s : r.telemetry) highest_m = std::max(highest_m, -s.position_ned_m.z());
      EXPECT_GE(highest_m, roof_m + 5.0 - 1.0) << what;
      ASSERT_FALSE(r.telemetry.empty());
      EXPECT_NEAR(-r.telemetry.back().position_ned_m.z(), 40.0, 3.0) << what;
      for (const Event& e : r.events) EXPECT_NE(e.kind, EventKind::kStall) << what << " at " << e.t_s;
    }
  }
}

TEST(ReactiveFlight, APopUpInAStreetWithNoWayRoundIsClimbedOverWhenTheProbeFindsItsTopWithinReach) {
  // A 30 m street from north 200 to 900 between 80 m blocks, flight at 40 m with 5 m clearance,
  // no replan (off), and a pop-up tower across the path at north 600: no triangle side, no
  // replan, no free way. A tower whose roof is a few metres above the flight is probed from
  // far off and climbed over on the mission path, the roof kept by the clearance, and the
  // aircraft is back at the mission's altitude past it; one of 100 m is probed and not climbed.
  const world::Building west = box({550, -107.5}, 700, 185, 80, "west block");
  const world::Building east = box({550, 107.5}, 700, 185, 80, "east block");
  const world::World map = open_field({west, east});
  for (const auto model : {aircraft::ModelKind::kGuidance, aircraft::ModelKind::kSixDof}) {
    for (const double roof_m : {44.0, 48.0, 100.0}) {
      const world::World truth = with_popups(map, {popup({610, 0}, 20, 24, roof_m)});
      for (const std::uint64_t seed : {1u, 2u, 3u}) {
        SimParams p = fig10_params(model, seed);
        p.reactive.replan.enabled = false;
        Mission m = straight_north();
        m.waypoints.back() = ned_from(1300, 0, 40);
        m.flight.clearance_m = 5.0;
        const FlightResult r = fly(truth, m, p, &map);
        const std::string what = fmt::format("{} roof {} m seed {}", to_string(model), roof_m, seed);
        ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
        EXPECT_GT(r.summary.probe_shots, 0u) << what;
        if (roof_m > 90.0) {
          EXPECT_EQ(r.summary.climbs_over_popups, 0u) << what;
          continue;
        }
        EXPECT_FALSE(r.summary.collided) << what << ": " << (r.summary.collision ? r.summary.collision->obstacle : "");
        EXPECT_TRUE(r.summary.completed) << what;
        EXPECT_GE(r.summary.climbs_over_popups, 1u) << what;
        double over_roof_m = std::numeric_limits<double>::infinity();
        for (const TelemetrySample& s : r.telemetry)
          if (std::abs(s.position_ned_m.x() - 610.0) <= 10.0 && std::abs(s.position_ned_m.y()) <= 12.0)
            over_roof_m = std::min(over_roof_m, -s.position_ned_m.z() - roof_m);
        EXPECT_GE(over_roof_m, 5.0 - 1.5) << what;
        ASSERT_FALSE(r.telemetry.empty());
        EXPECT_NEAR(-r.telemetry.back().position_ned_m.z(), 40.0, 3.0) << what;
        for (const Event& e : r.events) EXPECT_NE(e.kind, EventKind::kStall) << what << " at " << e.t_s;
      }
    }
  }
}

// Many placements and seeds: the decision records say what was weighed, every decision that
// flew a side flew one not crossed, and the flights are deterministic.
TEST(ReactiveFlight, DecisionsAreRecordedAndReproducible) {
  const world::World map = open_field();
  const world::World truth = with_popups(map, {popup({500, 8}, 25, 30, 60), popup({640, -30}, 20, 20, 60)});
  const SimParams p = fig10_params(aircraft::ModelKind::kGuidance, 5);
  const FlightResult a = fly(truth, straight_north(), p, &map);
  const FlightResult b = fly(truth, straight_north(), p, &map);
  ASSERT_EQ(a.decisions.size(), b.decisions.size());
  ASSERT_FALSE(a.decisions.empty());
  ASSERT_EQ(a.telemetry.size(), b.telemetry.size());
  EXPECT_EQ(a.telemetry.back().position_ned_m, b.telemetry.back().position_ned_m);
  for (const DecisionRecord& d : a.decisions) {
    if (d.decision.kind == flight::ReactiveDecision::Kind::kResume) continue;
    EXPECT_FALSE(d.sides.empty());
    ASSERT_TRUE(d.decision.has_side);
    EXPECT_FALSE(d.decision.side.crossed);
    for (const auto& s : d.sides) ASSERT_LT(s.point, d.points.size());
  }
}

}  // namespace
}  // namespace mavoid::sim
