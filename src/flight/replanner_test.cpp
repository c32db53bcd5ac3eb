// Replanning in flight (flight::Replanner, and ReactiveGuidance's use of it): a tower in a street
// whose walls leave no triangle side is planned round through the next street, the new mission
// keeps every laser point it used out of the reactive planner's threat band, and the budget holds.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>

#include "mavoid/geometry/random.hpp"
#include "mavoid/planning/kappa.hpp"
#include "mavoid/flight/reactive_guidance.hpp"
#include "mavoid/flight/replanner.hpp"

namespace mavoid::flight {
namespace {

using geometry::Vec2;
using geometry::Vec3;

world::Building box(double n0, double n1, double e0, double e1, double top_m, const char* id) {
  world::Building b;
  b.footprint = geometry::make_rectangle({n0, e0}, {n1, e1});
  b.top_alt_m = top_m;
  b.id = id;
  return b;
}

// Flat open ground from (-300, -500) to (1300, 500) with these buildings.
world::World ground_with(std::vector<world::Building> buildings) {
  world::WorldBounds bounds;
  bounds.horizontal.extend(Vec2{-300, -500});
  bounds.horizontal.extend(Vec2{1300, 500});
  return world::World(bounds, world::Terrain::flat(), std::move(buildings));
}

// A street 30 m wide running north between two blocks from north 200 to 800 (80 m tall, or the
// east one east_roof_m), open ground round them: the way round a tower in the street is outside
// a block.
world::World street(double east_roof_m = 80.0) {
  return ground_with({box(200, 800, -200, -15, 80, "west block"), box(200, 800, 15, 200, east_roof_m, "east block")});
}

planning::FlightConstraints flight() {
  planning::FlightConstraints f;
  f.mode = planning::AltitudeMode::kConstantAltitude;
  f.altitude_m = 40.0;
  f.turn_radius_m = 30.0;
  f.clearance_m = 5.0;
  return f;
}

const std::vector<Vec3>& north_waypoints() {
  static const std::vector<Vec3> w{Vec3{-200, 0, -40}, Vec3{1100, 0, -40}};
  return w;
}

ReplanParams params() {
  ReplanParams p;
  p.obstacle_half_width_m = 0.5 * 35.0 + 1.0 - 5.0;  // ReactiveGuidance's default with 35 m triangles
  p.obstacle_depth_m = 17.5;
  return p;
}

// Hits on the face of a tower across the street at north 500, seen from the street's mouth.
reactive::PointMemory tower_hits(const Vec3& from) {
  reactive::PointMemory m(16);
  for (const double east : {-6.0, 0.0, 6.0}) {
    reactive::ScanPoint p;
    p.origin_ned_m = from;
    p.position_ned_m = {500.0, east, -40.0};
    p.hit = true;
    m.add(p);
  }
  return m;
}

ReplanRequest request_at(const Vec3& position) {
  ReplanRequest r;
  r.position_ned_m = position;
  r.course_rad = 0.0;
  r.lead_m = 20.0;
  r.mission = &north_waypoints();
  r.next_waypoint = 1;
  r.flight = flight();
  return r;
}

double distance_to_path(const Vec2& q, const std::vector<Vec3>& w) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < w.size(); ++i)
    d = std::min(d, geometry::distance(geometry::Segment2{geometry::horizontal(w[i - 1]), geometry::horizontal(w[i])}, q));
  return d;
}

TEST(Replanner, APrismCoversTheHitAndTheUnseenDepthBehindIt) {
  const world::World map = street();
  const world::Building b = obstacle_prism({500, 0, -40}, {100, 0, -40}, 12.5, 17.5, map);
  EXPECT_TRUE(geometry::contains(b.footprint, {500, 0}));
  EXPECT_TRUE(geometry::contains(b.footprint, {517, 12}));   // behind, along the beam
  EXPECT_TRUE(geometry::contains(b.footprint, {488, -12}));  // in front
  EXPECT_FALSE(geometry::contains(b.footprint, {519, 0}));
  EXPECT_FALSE(geometry::contains(b.footprint, {500, 13}));
  EXPECT_LT(b.base_alt_m, 0.0);
  EXPECT_GT(b.top_alt_m, map.bounds().max_alt_m);
}

TEST(Replanner, PlansRoundATowerInAStreetOverManySeeds) {
  // Property over seeds: found; starts at the aircraft on its course; clear of the map and the
  // prisms by the mission's rules; every laser point it used beyond triangle_width/2 of it.
  const world::World map = street();
  const Vec3 aircraft{100, 0, -40};
  const reactive::PointMemory hits = tower_hits(aircraft);
  std::vector<world::Building> tower{box(500, 520, -10, 10, 100, "tower")};
  const world::World truth = map.with_buildings(tower);
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    Replanner replanner(params(), map, seed);
    const ReplanResult r = replanner.replan(request_at(aircraft), hits);
    ASSERT_TRUE(r.found()) << "seed " << seed << ": " << to_string(r.status) << " " << r.message;
    EXPECT_EQ(r.rejoin_waypoint, 1u);
    EXPECT_LE(r.iterations, params().max_iterations);
    EXPECT_EQ(r.obstacles.size(), 3u);
    EXPECT_TRUE(r.waypoints.front().isApprox(aircraft));
    // The first leg runs on along the course, far enough for the corner after it.
    EXPECT_NEAR(geometry::horizontal(r.waypoints[1] - r.waypoints[0]).normalized().x(), 1.0, 1e-9);
    planning::FlightConstraints f = flight();
    f.start_heading_rad = 0.0;
    const world::World planned_in = map.with_buildings(r.obstacles);
    const auto broken = planning::PathRules(planned_in, f).check(r.waypoints);
    EXPECT_FALSE(broken.has_value()) << "seed " << seed << ": " << (broken ? broken->message : "");
    EXPECT_FALSE(planning::PathRules(truth, f).check(r.waypoints).has_value()) << "seed " << seed;
    for (std::size_t i = 0; i < hits.size(); ++i)
      EXPECT_GT(distance_to_path(geometry::horizontal(hits[i].position_ned_m), r.waypoints), 17.5) << "seed " << seed;
    EXPECT_TRUE(r.waypoints.back().isApprox(north_waypoints().back()));
  }
}

TEST(Replanner, SaysWhenThereIsNoWayOut) {
  const world::World map = street();
  const Vec3 aircraft{100, 0, -40};
  // The goal itself among the points: nothing left to rejoin.
  reactive::PointMemory at_goal(4);
  reactive::ScanPoint p;
  p.origin_ned_m = aircraft;
  p.position_ned_m = {1100, 0, -40};
  p.hit = true;
  at_goal.add(p);
  Replanner replanner(params(), map, 1);
  EXPECT_EQ(replanner.replan(request_at(aircraft), at_goal).status, ReplanResult::Status::kNoRejoin);
  // The aircraft 8 m from a point: inside its prism, even with half the clearance.
  const ReplanResult close = replanner.replan(request_at({492, 0, -40}), tower_hits({480, 0, -40}));
  EXPECT_EQ(close.status, ReplanResult::Status::kStartBlocked);
  EXPECT_DOUBLE_EQ(close.clearance_m, 2.5);
  // A budget too small to find the way round: no path, within the budget.
  ReplanParams tiny = params();
  tiny.max_iterations = 5;
  tiny.max_iterations_per_plan = 5;
  tiny.deep_iterations = 0;
  Replanner hurried(tiny, map, 1);
  const ReplanResult r = hurried.replan(request_at(aircraft), tower_hits(aircraft));
  EXPECT_EQ(r.status, ReplanResult::Status::kNoPath);
  EXPECT_LE(r.iterations, 5u);
  EXPECT_FALSE(r.deep);
}

TEST(Replanner, ADeeperSecondPassRunsOnlyWhenTheFirstFindsNothingOverManySeeds) {
  const world::World map = street();
  const Vec3 aircraft{100, 0, -40};
  const reactive::PointMemory hits = tower_hits(aircraft);
  int rescued = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    // A first pass too shallow to find the way round: the second finds it, within its budget.
    ReplanParams shallow = params();
    shallow.max_iterations = 5;
    shallow.max_iterations_per_plan = 5;
    shallow.deep_iterations = 20000;
    shallow.deep_iterations_per_plan = 5000;
    Replanner escalating(shallow, map, seed);
    const ReplanResult r = escalating.replan(request_at(aircraft), hits);
    EXPECT_TRUE(r.deep) << "seed " << seed;
    EXPECT_LE(r.iterations, 20000u);
    // Not allowed (a second pass found nothing a moment ago): the first pass alone.
    Replanner held(shallow, map, seed);
    ReplanRequest no_deep = request_at(aircraft);
    no_deep.deep_allowed = false;
    const ReplanResult first_only = held.replan(no_deep, hits);
    EXPECT_FALSE(first_only.deep) << "seed " << seed;
    EXPECT_FALSE(first_only.found()) << "seed " << seed;
    EXPECT_LE(first_only.iterations, 2u * 5u) << "seed " << seed;  // both clearances tried at most
    if (r.found()) {
      ++rescued;
      EXPECT_GT(r.iterations, 5u);
      EXPECT_GE(distance_to_path(geometry::horizontal(hits[1].position_ned_m), r.waypoints), 17.5) << "seed " << seed;
    }
    // A first pass that finds a way keeps it: the same way as with no second pass at all.
    ReplanParams with_deep = params();
    ReplanParams without = params();
    without.deep_iterations = 0;
    Replanner a(with_deep, map, seed);
    Replanner b(without, map, seed);
    const ReplanResult ra = a.replan(request_at(aircraft), hits);
    const ReplanResult rb = b.replan(request_at(aircraft), hits);
    ASSERT_TRUE(rb.found()) << "seed " << seed;
    EXPECT_FALSE(ra.deep);
    EXPECT_EQ(ra.waypoints, rb.waypoints) << "seed " << seed;
    EXPECT_EQ(ra.iterations, rb.iterations);
  }
  EXPECT_GE(rescued, 9);
  // A deep budget no larger than the first pass's: no second pass.
  ReplanParams flat = params();
  flat.max_iterations = 5;
  flat.max_iterations_per_plan = 5;
  flat.deep_iterations = 5;
  Replanner level(flat, map, 1);
  const ReplanResult none = level.replan(request_at(aircraft), hits);
  EXPECT_FALSE(none.deep);
  EXPECT_LE(none.iterations, 5u);
  // A start inside the clearance is not deepened: no depth makes it flyable.
  ReplanParams p = params();
  Replanner r(p, map, 1);
  const ReplanResult close = r.replan(request_at({492, 0, -40}), tower_hits({480, 0, -40}));
  EXPECT_EQ(close.status, ReplanResult::Status::kStartBlocked);
  EXPECT_FALSE(close.deep);
}

TEST(Replanner, ValidatesTheDeepBudget) {
  ReplanParams p = params();
  EXPECT_TRUE(validate(p).empty());
  p.deep_iterations = 2'000'000;
  EXPECT_NE(validate(p).find("replan_deep_iterations"), std::string::npos);
  p.deep_iterations = 0;
  EXPECT_TRUE(validate(p).empty());
  p.deep_iterations = 30000;
  p.deep_iterations_per_plan = 30001;
  EXPECT_NE(validate(p).find("replan_deep_iterations_per_plan"), std::string::npos);
  // A first pass raised past the second's budget is no error: there is no second pass then.
  ReplanParams raised = params();
  raised.max_iterations = 50000;
  EXPECT_TRUE(validate(raised).empty()) << validate(raised);
}

TEST(Replanner, PlansRoundHitsKeptPastTheMemorysForgettingOnceEach) {
  // The memory has forgotten the tower (it lay behind the aircraft once): the kept hits alone
  // are planned round, as the memory's would be; kept hits within the spacing of one the
  // memory still holds add no second prism.
  const world::World map = street();
  const Vec3 aircraft{100, 0, -40};
  const reactive::PointMemory kept = tower_hits(aircraft);
  const reactive::PointMemory nothing(1);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Replanner replanner(params(), map, seed);
    // Blind to them, the way runs on up the street through the tower.
    const ReplanResult blind = replanner.replan(request_at(aircraft), nothing);
    ASSERT_TRUE(blind.found()) << "seed " << seed;
    EXPECT_LT(distance_to_path(geometry::horizontal(kept[1].position_ned_m), blind.waypoints), 17.5) << "seed " << seed;
    const ReplanResult r = replanner.replan(request_at(aircraft), nothing, &kept);
    ASSERT_TRUE(r.found()) << "seed " << seed << ": " << r.message;
    EXPECT_EQ(r.obstacles.size(), 3u);
    for (std::size_t i = 0; i < kept.size(); ++i)
      EXPECT_GT(distance_to_path(geometry::horizontal(kept[i].position_ned_m), r.waypoints), 17.5) << "seed " << seed;
  }
  Replanner replanner(params(), map, 1);
  EXPECT_EQ(replanner.replan(request_at(aircraft), kept, &kept).obstacles.size(), 3u);
  // One kept 4 m from a remembered hit is the same obstacle; one 6 m off is another.
  reactive::PointMemory near_and_far(4);
  for (const double east : {4.0, 6.0}) {
    reactive::ScanPoint q = kept[2];
    q.position_ned_m.y() = 6.0 + east;
    near_and_far.add(q);
  }
  EXPECT_EQ(replanner.replan(request_at(aircraft), kept, &near_and_far).obstacles.size(), 4u);
}

TEST(Replanner, MidCornerItPlansFromWhereTheCornerTakesTheAircraftNotStraightAhead) {
  // The mission comes in heading east and turns north into the street at (100, 0); a block
  // stands on the corner's outside. Halfway round the arc, straight ahead on the course runs
  // within the clearance of the block; the arc itself keeps 8 m from it.
  std::vector<world::Building> buildings = street().buildings();
  buildings.push_back(box(125, 190, 8, 200, 80, "corner block"));
  const world::World map = ground_with(buildings);
  const std::vector<Vec3> mission{Vec3{100, -400, -40}, Vec3{100, 0, -40}, Vec3{1100, 0, -40}};
  const planning::FlightConstraints f = flight();
  PathManager corner;
  ASSERT_EQ(corner.load(mission, f.turn_radius_m, f.kappa), "");
  // The fillet's centre is (130, -30); halfway round it the course is north-east.
  const double half = geometry::kPi / 4.0;
  const Vec3 aircraft{130.0 - f.turn_radius_m * std::cos(half), -30.0 + f.turn_radius_m * std::sin(half), -40.0};
  corner.update(geometry::horizontal(aircraft), 0.0);
  ASSERT_GE(corner.current().corner_piece, 0);
  ReplanRequest rq = request_at(aircraft);
  rq.course_rad = half;
  rq.mission = &mission;
  rq.next_waypoint = 2;
  const reactive::PointMemory nothing(1);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    rq.followed = &corner;
    Replanner along(params(), map, seed);
    const ReplanResult r = along.replan(rq, nothing);
    ASSERT_TRUE(r.found()) << "seed " << seed << ": " << r.message;
    EXPECT_DOUBLE_EQ(r.clearance_m, f.clearance_m);
    // Its second waypoint is on the arc ahead, reached by the chord (turned left of the course).
    const Vec2 start = geometry::horizontal(r.waypoints[1]);
    EXPECT_NEAR((start - Vec2{130, -30}).norm(), f.turn_radius_m, 1e-6) << "seed " << seed;
    const double chord = geometry::heading_of(start - geometry::horizontal(aircraft));
    EXPECT_LT(chord, half);
    EXPECT_GT(chord, half - 0.5);
    // Straight ahead there is no way at the mission's clearance.
    rq.followed = nullptr;
    Replanner straight(params(), map, seed);
    const ReplanResult s = straight.replan(rq, nothing);
    EXPECT_FALSE(s.found() && s.clearance_m == f.clearance_m) << "seed " << seed;
  }
}

// A street along the west edge of the map: the bounds end 20 m west of its middle, a block
// fills everything east of it up to the east bound. With the tower in the street the only ways
// north lie beyond the bounds.
world::World street_at_the_edge() {
  world::WorldBounds bounds;
  bounds.horizontal.extend(Vec2{-300, -20});
  bounds.horizontal.extend(Vec2{1300, 500});
  return world::World(bounds, world::Terrain::flat(), {box(200, 800, 15, 500, 80, "east block")});
}

TEST(Replanner, AWayOutBeyondTheBoundsIsPlannedOnlyWithinTheMarginGiven) {
  const world::World map = street_at_the_edge();
  const Vec3 aircraft{100, 0, -40};
  const reactive::PointMemory hits = tower_hits(aircraft);
  ReplanParams within = params();
  ASSERT_EQ(within.bounds_margin_m, 0.0);  // opt-in: the bounds are the user's geofence
  ReplanParams beyond = params();
  beyond.bounds_margin_m = 120.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Replanner fenced(within, map, seed);
    const ReplanResult none = fenced.replan(request_at(aircraft), hits);
    EXPECT_FALSE(none.found()) << "seed " << seed;
    Replanner free(beyond, map, seed);
    const ReplanResult r = free.replan(request_at(aircraft), hits);
    ASSERT_TRUE(r.found()) << "seed " << seed << ": " << to_string(r.status) << " " << r.message;
    // Beyond the bounds (round the block's west or east side), within the margin.
    const geometry::Box2 grown = map.bounds().horizontal.inflated(beyond.bounds_margin_m);
    bool outside = false;
    for (const Vec3& w : r.waypoints) {
      outside = outside || !map.bounds().horizontal.contains(geometry::horizontal(w));
      EXPECT_TRUE(grown.contains(geometry::horizontal(w))) << "seed " << seed;
    }
    EXPECT_TRUE(outside) << "seed " << seed;
    planning::FlightConstraints f = flight();
    f.start_heading_rad = 0.0;
    const world::World planned_in = map.with_buildings(r.obstacles, replan_bounds(beyond, map));
    const auto broken = planning::PathRules(planned_in, f).check(r.waypoints);
    EXPECT_FALSE(broken.has_value()) << "seed " << seed << ": " << (broken ? broken->message : "");
    for (std::size_t i = 0; i < hits.size(); ++i)
      EXPECT_GT(distance_to_path(geometry::horizontal(hits[i].position_ned_m), r.waypoints), 17.5) << "seed " << seed;
  }
}

TEST(Replanner, TheMarginNeverReachesBeyondTheTerrainsPosts) {
  world::HeightGrid grid;
  grid.north_of_row0_m = 1000.0;
  grid.east_of_col0_m = -1000.0;
  grid.spacing_north_m = grid.spacing_east_m = 100.0;
  grid.rows = grid.cols = 21;  // posts from -1000 to 1000 both ways
  grid.heights_m.assign(grid.rows * grid.cols, 0.0);
  world::WorldBounds bounds;
  bounds.horizontal.extend(Vec2{-900, -500});
  bounds.horizontal.extend(Vec2{900, 500});
  const world::World dem(bounds, world::Terrain::from_grid(grid), {});
  ReplanParams p;
  EXPECT_EQ(replan_bounds(p, dem).min, bounds.horizontal.min);
  EXPECT_EQ(replan_bounds(p, dem).max, bounds.horizontal.max);
  p.bounds_margin_m = 300.0;
  EXPECT_EQ(replan_bounds(p, dem).min, Vec2(-1000, -800));
  EXPECT_EQ(replan_bounds(p, dem).max, Vec2(1000, 800));
  // Flat ground has no edge.
  EXPECT_EQ(replan_bounds(p, street()).min, Vec2(-600, -800));
  p.bounds_margin_m = -1.0;
  EXPECT_NE(validate(p).find("replan_bounds_margin_m"), std::string::npos);
  p.bounds_margin_m = std::nan("");
  EXPECT_NE(validate(p).find("replan_bounds_margin_m"), std::string::npos);
}

TEST(Replanner, IsReproducibleFromItsSeed) {
  const world::World map = street();
  const Vec3 aircraft{100, 0, -40};
  Replanner a(params(), map, 7), b(params(), map, 7);
  const ReplanResult ra = a.replan(request_at(aircraft), tower_hits(aircraft));
  const ReplanResult rb = b.replan(request_at(aircraft), tower_hits(aircraft));
  ASSERT_TRUE(ra.found());
  ASSERT_EQ(ra.waypoints.size(), rb.waypoints.size());
  for (std::size_t i = 0; i < ra.waypoints.size(); ++i) EXPECT_TRUE(ra.waypoints[i].isApprox(rb.waypoints[i]));
}

TEST(Replanner, ParametersOutOfRangeAreNamed) {
  ReplanParams p;
  EXPECT_EQ(validate(p), "");
  p.max_iterations = 0;
  EXPECT_NE(validate(p).find("replan_iterations"), std::string::npos);
  p = {};
  p.obstacle_depth_m = 0.0;
  EXPECT_NE(validate(p).find("replan_obstacle_depth_m"), std::string::npos);
  p = {};
  p.retry_interval_s = -1.0;
  EXPECT_NE(validate(p).find("replan_retry_s"), std::string::npos);
  p = {};
  p.retry_failed_s = std::nan("");
  EXPECT_NE(validate(p).find("replan_retry_failed_s"), std::string::npos);
  p = {};
  p.deep_retry_failed_s = -0.5;
  EXPECT_NE(validate(p).find("replan_deep_retry_failed_s"), std::string::npos);
  p = {};
  p.kept_hits = 10001;
  EXPECT_NE(validate(p).find("replan_kept_hits"), std::string::npos);
  p = {};
  p.kept_hit_spacing_m = 0.0;
  EXPECT_NE(validate(p).find("replan_kept_hit_spacing_m"), std::string::npos);
}

reactive::AircraftPose pose_at(double north_m, double east_m) {
  reactive::AircraftPose p;
  p.position_ned_m = {north_m, east_m, -40.0};
  p.airspeed_mps = 20.0;
  p.course_rad = 0.0;
  p.groundspeed_mps = 20.0;
  return p;
}

LaserReturn return_at(const reactive::AircraftPose& pose, const Vec3& target, double t_s, std::uint32_t shot) {
  LaserReturn r;
  r.fresh = true;
  r.t_s = t_s;
  r.fired = geometry::gimbal_angles_to(target, pose.position_ned_m, pose.roll_rad, pose.pitch_rad, pose.yaw_rad);
  r.hit = true;
  r.range_m = (target - pose.position_ned_m).norm();
  r.shot = shot;
  return r;
}

LaserReturn miss_at(double t_s, std::uint32_t shot) {
  LaserReturn r;
  r.fresh = true;
  r.t_s = t_s;
  r.shot = shot;
  return r;
}

// The north mission as the aircraft flies it, and as the replanner is asked to rejoin it.
PathManager north_mission() {
  PathManager m;
  EXPECT_EQ(m.load(north_waypoints(), 30.0, 1.0), "");
  return m;
}

ReplanRequest north_plan() {
  ReplanRequest plan;
  plan.mission = &north_waypoints();
  plan.next_waypoint = 1;
  plan.flight = flight();
  return plan;
}

ReactiveParams guidance_params() {
  ReactiveParams p;
  p.avoidance = {90.0, 35.0, 30.0};
  p.map_clearance_m = 5.0;
  return p;
}

// No replan to be had: what the last resort (escape on) or the paper (off) does is left.
ReactiveParams last_resort_params(bool escape) {
  ReactiveParams p = guidance_params();
  p.replan.enabled = false;
  p.escape = escape;
  return p;
}

TEST(ReactiveGuidance, ATowerInAStreetIsReplannedRoundAtFirstSight) {
  // Seen 400 m away, far beyond the triangles' reach: neither side round it clears the walls,
  // so the aircraft replans at once, and the new mission is handed over once.
  const world::World map = street();
  ReactiveParams p = guidance_params();
  ReactiveGuidance g(p, 1, &map);
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  const auto pose = pose_at(100, 0);
  EXPECT_EQ(g.record(pose, return_at(pose, {500, 0, -40}, 0.0, 1), 40.0), ReturnKind::kObstacle);
  ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0, &plan));
  const ReactiveDecision& d = g.last_decision();
  EXPECT_EQ(d.kind, ReactiveDecision::Kind::kReplan);
  EXPECT_EQ(d.replan_cause, ReactiveDecision::ReplanCause::kStreet);
  EXPECT_EQ(d.replan_status, ReplanResult::Status::kFound);
  EXPECT_FALSE(g.avoiding());
  const std::vector<Vec3>* replanned = g.take_new_mission();
  ASSERT_NE(replanned, nullptr);
  EXPECT_GE(replanned->size(), 3u);
  EXPECT_EQ(g.take_new_mission(), nullptr);
  EXPECT_EQ(g.replans_run(), 1u);

  // The same tower on open ground: the triangles pass it, no replan.
  const world::World open(map.bounds(), world::Terrain::flat(), {});
  ReactiveGuidance h(p, 1, &open);
  h.record(pose, return_at(pose, {500, 0, -40}, 0.0, 1), 40.0);
  EXPECT_FALSE(h.decide(pose, 0.0, 0.0, mission, 40.0, 0.0, &plan));
  EXPECT_EQ(h.replans_run(), 0u);
  // And without the mission's waypoints the aircraft keeps the paper's triangles only.
  ReactiveGuidance k(p, 1, &map);
  k.record(pose, return_at(pose, {500, 0, -40}, 0.0, 1), 40.0);
  EXPECT_FALSE(k.decide(pose, 0.0, 0.0, mission, 40.0, 0.0));
  EXPECT_EQ(k.replans_run(), 0u);
}

TEST(ReactiveGuidance, HitsAreKeptForTheReplanPastTheMemorysForgettingSpacedAndBounded) {
  // Three hits on a tower, two of them 3 m apart: two are kept. Once the aircraft is past the
  // tower the scan forgets them (they lie behind it); the kept ones stay. The store holds at most
  // kept_hits, the oldest giving way; with kept_hits 0 nothing is kept.
  const world::World map = ground_with({});
  ReactiveParams p = guidance_params();
  p.replan.kept_hits = 2;
  ReactiveGuidance g(p, 1, &map);
  const auto pose = pose_at(100, 0);
  std::uint32_t shot = 1;
  for (const double east : {0.0, 3.0, 9.0})
    EXPECT_EQ(g.record(pose, return_at(pose, {500, east, -40}, 0.0, shot++), 40.0), ReturnKind::kObstacle);
  EXPECT_EQ(g.memory().size(), 3u);
  ASSERT_EQ(g.kept_hits().size(), 2u);
  EXPECT_NEAR(g.kept_hits()[0].position_ned_m.y(), 0.0, 0.5);
  EXPECT_NEAR(g.kept_hits()[1].position_ned_m.y(), 9.0, 0.5);
  const auto past = pose_at(600, 0);
  (void)g.aim(past, nullptr);
  std::size_t remembered_hits = 0;
  for (std::size_t i = 0; i < g.memory().size(); ++i) remembered_hits += g.memory()[i].hit ? 1 : 0;
  EXPECT_EQ(remembered_hits, 0u);
  EXPECT_EQ(g.kept_hits().size(), 2u);
  g.record(past, return_at(past, {700, 0, -40}, 1.0, shot++), 40.0);
  ASSERT_EQ(g.kept_hits().size(), 2u);
  EXPECT_NEAR(g.kept_hits()[1].position_ned_m.x(), 700.0, 0.5);

  // With no map (no replan in flight), the hits are kept all the same, and the prisms' sizes
  // resolved, for the flight computer's way to a new mission or home.
  ReactiveGuidance mapless(p, 1, nullptr);
  EXPECT_DOUBLE_EQ(mapless.params().replan.obstacle_half_width_m, 0.5 * 35.0 + 1.0 - 5.0);
  EXPECT_DOUBLE_EQ(mapless.params().replan.obstacle_depth_m, 17.5);
  mapless.record(pose, return_at(pose, {500, 0, -40}, 0.0, 1), 40.0);
  EXPECT_EQ(mapless.kept_hits().size(), 1u);

  p.replan.kept_hits = 0;
  ReactiveGuidance none(p, 1, &map);
  none.record(pose, return_at(pose, {500, 0, -40}, 0.0, 1), 40.0);
  EXPECT_EQ(none.memory().size(), 1u);
  EXPECT_EQ(none.kept_hits().size(), 0u);
}

TEST(ReactiveGuidance, AReplanPlansRoundTheHitsTheMemoryHasForgotten) {
  // Three hits on a tower in the street at north 500, forgotten once the aircraft is 100 m past
  // it; a new obstacle ahead at 750 is replanned round at first sight, with the tower's kept
  // hits among the prisms (the new hit's own once).
  const world::World map = street();
  ReactiveParams p = guidance_params();
  ReactiveGuidance g(p, 1, &map);
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  const auto seen_from = pose_at(400, 0);
  std::uint32_t shot = 1;
  for (const double east : {-6.0, 0.0, 6.0})
    ASSERT_EQ(g.record(seen_from, return_at(seen_from, {500, east, -40}, 0.0, shot++), 40.0), ReturnKind::kObstacle);
  const auto past = pose_at(600, 0);
  (void)g.aim(past, &mission);
  for (std::size_t i = 0; i < g.memory().size(); ++i) EXPECT_FALSE(g.memory()[i].hit);
  ASSERT_EQ(g.record(past, return_at(past, {750, 0, -40}, 5.0, shot++), 40.0), ReturnKind::kObstacle);
  EXPECT_EQ(g.kept_hits().size(), 4u);
  (void)g.decide(past, 0.0, 0.0, mission, 40.0, 5.0, &plan);
  EXPECT_EQ(g.replans_run(), 1u);
  EXPECT_EQ(g.last_replan().obstacles.size(), 4u);
}

TEST(ReactiveGuidance, ATowerBesideATallBlockIsReplannedAtFirstSightThoughOneTriangleSideClearsTheMap) {
  // A block west of the mission, 20 m off it, open ground east: the east triangle side clears
  // the map, yet the tower stands among buildings, so the aircraft replans at first sight.
  // Beside a roof it flies over (at most 35 m: the mission at 40 m with 5 m of clearance), or
  // on open ground, the triangles are left to pass it.
  ReactiveParams p = guidance_params();
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  const auto pose = pose_at(100, 0);
  for (const double roof_m : {80.0, 36.0, 34.0, 30.0}) {
    const world::World map = ground_with({box(400, 700, -200, -20, roof_m, "west block")});
    ReactiveGuidance g(p, 1, &map);
    EXPECT_EQ(g.record(pose, return_at(pose, {500, 0, -40}, 0.0, 1), 40.0), ReturnKind::kObstacle);
    const bool decided = g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0, &plan);
    if (roof_m > 35.0) {
      ASSERT_TRUE(decided) << "roof " << roof_m;
      EXPECT_EQ(g.last_decision().kind, ReactiveDecision::Kind::kReplan);
      EXPECT_EQ(g.last_decision().replan_cause, ReactiveDecision::ReplanCause::kStreet);
      EXPECT_NE(g.take_new_mission(), nullptr);
    } else {
      EXPECT_FALSE(decided) << "roof " << roof_m;
      EXPECT_EQ(g.replans_run(), 0u) << "roof " << roof_m;
    }
  }
}

TEST(ReactiveGuidance, AWayBackToTheMissionThroughABuildingIsReplanned) {
  // Open ground but for a wall west of the mission, north of a point on it: the triangles pass
  // the point; beside it and past it, turning straight back to the mission would cross the
  // wall, so the aircraft replans its way back; without the wall it resumes as the paper does.
  ReactiveParams p = guidance_params();
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  for (const bool wall : {true, false}) {
    std::vector<world::Building> buildings;
    if (wall) buildings.push_back(box(570, 700, -25, -10, 80, "wall"));
    const world::World map = ground_with(buildings);
    ReactiveGuidance g(p, 1, &map);
    const auto seen_from = pose_at(420, 0);
    g.record(seen_from, return_at(seen_from, {500, 0, -40}, 0.0, 1), 40.0);
    ASSERT_TRUE(g.decide(seen_from, 0.0, 0.0, mission, 40.0, 0.0, &plan));
    ASSERT_EQ(g.last_decision().kind, ReactiveDecision::Kind::kAvoid) << "wall " << wall;
    // Past the point on the west, 40 m off the mission path.
    const auto past = pose_at(560, -40);
    g.record(past, miss_at(3.0, 2), 40.0);
    ASSERT_TRUE(g.decide(past, 0.0, 0.0, mission, 40.0, 3.0, &plan));
    const ReactiveDecision& d = g.last_decision();
    if (wall) {
      EXPECT_EQ(d.kind, ReactiveDecision::Kind::kReplan);
      EXPECT_EQ(d.replan_cause, ReactiveDecision::ReplanCause::kRejoin);
      const std::vector<Vec3>* back = g.take_new_mission();
      ASSERT_NE(back, nullptr);
      EXPECT_FALSE(planning::PathRules(map, flight()).check(*back).has_value());
    } else {
      EXPECT_EQ(d.kind, ReactiveDecision::Kind::kResume);
      EXPECT_EQ(g.replans_run(), 0u);
    }
  }
}

TEST(ReactiveGuidance, ATurnBackToTheMissionThatSwingsIntoABuildingIsReplanned) {
  // Past the point as above, but flying west: the straight line back to the mission runs
  // clear, the right turn back (30 m radius) swings 30 m further west, beside a block.
  // The aircraft replans its way back; with the block 40 m further off it resumes.
  ReactiveParams p = guidance_params();
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  for (const double block_east_m : {-72.0, -115.0}) {
    const world::World map = ground_with({box(570, 620, block_east_m - 25.0, block_east_m, 80, "block")});
    ReactiveGuidance g(p, 1, &map);
    const auto seen_from = pose_at(420, 0);
    g.record(seen_from, return_at(seen_from, {500, 0, -40}, 0.0, 1), 40.0);
    ASSERT_TRUE(g.decide(seen_from, 0.0, 0.0, mission, 40.0, 0.0, &plan));
    ASSERT_EQ(g.last_decision().kind, ReactiveDecision::Kind::kAvoid) << block_east_m;
    auto past = pose_at(560, -40);
    past.course_rad = -0.5 * geometry::kPi;
    g.record(past, miss_at(3.0, 2), 40.0);
    ASSERT_TRUE(g.decide(past, past.course_rad, 0.0, mission, 40.0, 3.0, &plan));
    const ReactiveDecision& d = g.last_decision();
    if (block_east_m > -100.0) {
      EXPECT_EQ(d.kind, ReactiveDecision::Kind::kReplan);
      EXPECT_EQ(d.replan_cause, ReactiveDecision::ReplanCause::kRejoin);
    } else {
      EXPECT_EQ(d.kind, ReactiveDecision::Kind::kResume);
    }
  }
}

TEST(ReactiveGuidance, WithNoReplanTheWayBackThroughABuildingIsNotTakenWhileThePathFlownRunsFree) {
  // As above, with the wall, but no replan to be had (off): past the point the aircraft does not
  // resume straight into the wall; it keeps to the path flown while that runs free ahead, else
  // turns onto a free way, and asks again at the next return. Without the last resort (escape
  // off) it resumes as the paper does.
  const world::World map = ground_with({box(570, 700, -25, -10, 80, "wall")});
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  for (const bool escape : {true, false}) {
    const ReactiveParams p = last_resort_params(escape);
    ReactiveGuidance g(p, 1, &map);
    const auto seen_from = pose_at(420, 0);
    g.record(seen_from, return_at(seen_from, {500, 0, -40}, 0.0, 1), 40.0);
    ASSERT_TRUE(g.decide(seen_from, 0.0, 0.0, mission, 40.0, 0.0, &plan));
    ASSERT_EQ(g.last_decision().kind, ReactiveDecision::Kind::kAvoid);
    const auto past = pose_at(560, -40);
    g.record(past, miss_at(3.0, 2), 40.0);
    const bool decided = g.decide(past, 0.0, 0.0, mission, 40.0, 3.0, &plan);
    if (escape) {
      // On the side's path (free ahead) or onto a free way (the side's continuation meets the wall).
      EXPECT_TRUE(g.avoiding());
      if (decided) {
        EXPECT_EQ(g.last_decision().kind, ReactiveDecision::Kind::kEscape);
      }
    } else {
      ASSERT_TRUE(decided);
      EXPECT_EQ(g.last_decision().kind, ReactiveDecision::Kind::kResume);
    }
  }
}

TEST(ReactiveGuidance, WithNoSideClearOfTheMapAndNoReplanItOrbitsOverClearGroundInsteadOfHittingAWall) {
  // The aircraft 50 m short of the street's mouth, a point in the street 100 m ahead: both
  // triangle sides run into the blocks, and no replan is to be had (off here). The paper's
  // planner flies the least bad side into a wall; the last resort orbits over the open ground
  // it is still on, and holds the orbit while nothing changes.
  const world::World map = street();
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  for (const bool escape : {true, false}) {
    const ReactiveParams p = last_resort_params(escape);
    ReactiveGuidance g(p, 1, &map);
    const auto pose = pose_at(150, 0);
    g.record(pose, return_at(pose, {250, 0, -40}, 0.0, 1), 40.0);
    ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0, &plan));
    const ReactiveDecision& d = g.last_decision();
    if (!escape) {
      EXPECT_TRUE(d.has_side);
      EXPECT_FALSE(d.side_map_clear);
      continue;
    }
    ASSERT_EQ(d.kind, ReactiveDecision::Kind::kEscape);
    EXPECT_TRUE(d.escape_orbit);
    EXPECT_TRUE(g.avoiding());
    EXPECT_TRUE(g.escaping());
    // Round the whole orbit the path keeps the clearance from the blocks and triangle_width/2
    // from the point.
    const PathManager& way = g.avoidance_path();
    const Vec2 start = geometry::horizontal(pose.position_ned_m);
    Vec2 q;
    for (double s = 0.0; s <= 2.0 * geometry::kPi * 30.0; s += 2.0) {
      ASSERT_TRUE(way.point_ahead(start, s, &q));
      EXPECT_GE(map.clearance_m({q.x(), q.y(), -40.0}, 10.0), 5.0) << "s " << s;
      EXPECT_GE((q - Vec2{250, 0}).norm(), 17.5) << "s " << s;
    }
    g.record(pose, miss_at(0.4, 2), 40.0);
    EXPECT_FALSE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.4, &plan));
    EXPECT_TRUE(g.escaping());
  }
}

TEST(ReactiveGuidance, OnAFreeWayThatRunsOutItTurnsOntoALongerOneEvenShorterThanATurnRadius) {
  // Orbiting right as above, the aircraft finds points 25 m ahead on the right and a ring of
  // them 45 m round it: no free way runs a turn radius, but one turning left, away from the
  // points, runs further than the orbit, and is taken rather than flying on into them.
  const world::World map = street();
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  const ReactiveParams p = last_resort_params(true);
  ReactiveGuidance g(p, 1, &map);
  const auto pose = pose_at(150, 0);
  g.record(pose, return_at(pose, {250, 0, -40}, 0.0, 1), 40.0);
  ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0, &plan));
  ASSERT_EQ(g.last_decision().kind, ReactiveDecision::Kind::kEscape);
  std::uint32_t shot = 2;
  for (const double east : {16.0, 19.0, 22.0}) g.record(pose, return_at(pose, {175, east, -40}, 0.5, shot++), 40.0);
  for (int k = 0; k < 36; ++k) {
    const double bearing = geometry::deg_to_rad(10.0 * k);
    g.record(pose, return_at(pose, {150 + 45 * std::cos(bearing), 45 * std::sin(bearing), -40}, 0.5, shot++), 40.0);
  }
  g.record(pose, miss_at(0.7, shot++), 40.0);
  ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.7, &plan));
  const ReactiveDecision& d = g.last_decision();
  ASSERT_EQ(d.kind, ReactiveDecision::Kind::kEscape);
  EXPECT_FALSE(d.escape_orbit);
  EXPECT_LT(d.escape_free_m, p.avoidance.turn_radius_m);
  EXPECT_GT(d.escape_free_m, 5.0);
  EXPECT_LT(d.escape_turn_rad, 0.0) << "left, away from the points on the right-hand orbit";
}

TEST(ReactiveGuidance, DeepInAStreetWithNoWayOutTheMissionIsKeptWhileItPassesClearOfThePoints) {
  // In the street, 30 m short of a point the laser found: no triangle side keeps clear of the
  // blocks, no replan (off here), and no free way runs a turn radius. A point 11 m beside the
  // mission path (inside the triangles' 17.5 m, outside the 5 m clearance and 2 m more) is
  // passed on the mission, which the map leaves clear; one 3 m beside it is not, and the least
  // bad side is flown as before. (The pop-up campaign's `--case 5:0.4:40` flew such a side
  // into the tower.)
  const world::World map = street();
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  for (const double east : {11.0, -11.0, 3.0}) {
    ReactiveParams p = guidance_params();
    p.replan.enabled = false;
    ReactiveGuidance g(p, 1, &map);
    const auto pose = pose_at(450, 0);
    g.record(pose, return_at(pose, {480, east, -40}, 0.0, 1), 40.0);
    const bool decided = g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0, &plan);
    if (std::abs(east) > 7.0) {
      EXPECT_FALSE(decided) << "east " << east << ": " << to_string(g.last_decision().kind);
      EXPECT_FALSE(g.avoiding()) << "east " << east;
    } else {
      ASSERT_TRUE(decided);
      EXPECT_TRUE(g.avoiding());
      EXPECT_TRUE(g.last_decision().has_side);
      EXPECT_FALSE(g.last_decision().side_map_clear);
    }
  }
}

TEST(ReactiveGuidance, WithNoSideClearOfTheMapItClimbsOverALowBlockWithinReachAndGivesTheClimbUpPastIt) {
  // A point 30 m into a street whose east block is low (roof 44 m, flight at 40 m): at 40 m both
  // triangle sides run into a block and no replan is to be had (off here). At 50 m the east
  // side clears the low block by the 5 m clearance, and a 10 m climb fits in the 70 m flown
  // before the block at 23 deg less the 2 s pitch-up: the aircraft climbs onto it. With the roof
  // at 75 m (40 m to climb), or no climb angle known, it does not.
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  for (const double roof_m : {44.0, 75.0}) {
    for (const double climb_angle_rad : {0.4, -1.0}) {
      const world::World map = street(roof_m);
      ReactiveParams p = last_resort_params(true);
      p.climb_angle_rad = climb_angle_rad;
      ReactiveGuidance g(p, 1, &map);
      const auto pose = pose_at(130, 0);
      g.record(pose, return_at(pose, {230, 0, -40}, 0.0, 1), 40.0);
      ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0, &plan));
      const ReactiveDecision& d = g.last_decision();
      if (roof_m > 60.0 || climb_angle_rad < 0.0) {
        EXPECT_NE(d.kind, ReactiveDecision::Kind::kClimb) << roof_m << " " << climb_angle_rad;
        EXPECT_TRUE(std::isnan(g.climb_altitude_m()));
        continue;
      }
      ASSERT_EQ(d.kind, ReactiveDecision::Kind::kClimb);
      EXPECT_GE(d.climb_altitude_m, roof_m + 5.0);
      EXPECT_LE(d.climb_altitude_m, roof_m + 5.0 + p.climb_step_m);
      EXPECT_EQ(g.climb_altitude_m(), d.climb_altitude_m);
      ASSERT_TRUE(d.has_side);
      EXPECT_EQ(d.side.side, 1);  // east, over the low block
      EXPECT_TRUE(g.avoiding());
      // The side flown keeps the clearance from the blocks at the climb's altitude, not at 40 m.
      const world::AltitudeSpan climbed = world::AltitudeSpan::linear_from(d.climb_altitude_m, d.climb_altitude_m);
      const world::AltitudeSpan level = world::AltitudeSpan::linear_from(40.0, 40.0);
      const geometry::Segment2 side{d.side.apex, d.side.end};
      EXPECT_FALSE(map.segment_obstruction(side, climbed, 5.0, false).has_value());
      EXPECT_TRUE(map.segment_obstruction(side, level, 5.0, false).has_value());
      const double climbed_to_m = d.climb_altitude_m;  // d is the last decision, which the next ones replace
      // Past the point on the side, 20 m off the mission over the low block: the obstacle is
      // behind and the avoidance resumed, but the climb is held until the aircraft is back on
      // the mission.
      const auto over_block = pose_at(300, 20);
      g.record(over_block, miss_at(10.0, 4), 40.0);
      g.decide(over_block, 0.0, 0.0, mission, 40.0, 10.0, &plan);
      g.record(over_block, miss_at(10.3, 5), 40.0);
      g.decide(over_block, 0.0, 0.0, mission, 40.0, 10.3, &plan);
      EXPECT_EQ(g.climb_altitude_m(), climbed_to_m);
      // Past the street, back over open ground on the mission: given up.
      const auto beyond = pose_at(900, 0);
      g.record(beyond, miss_at(40.0, 2), 40.0);
      g.decide(beyond, 0.0, 0.0, mission, 40.0, 40.0, &plan);
      EXPECT_FALSE(g.avoiding());
      g.record(beyond, miss_at(40.3, 3), 40.0);
      g.decide(beyond, 0.0, 0.0, mission, 40.0, 40.3, &plan);
      EXPECT_TRUE(std::isnan(g.climb_altitude_m()));
    }
  }
}

// The elevation probe and the climb over a pop-up (ReactiveGuidance, "the last resort"): the
// aircraft flies north up the 30 m street at 40 m, replanning off, towards a tower of a random
// width, place and height that the map does not have. The laser (3 Hz) is simulated against the
// truth, the street with the tower; the aircraft's altitude follows the climb it is given at the
// climb angle, as the autopilot's ramp does. Returns: the least height above the tower's roof
// flown over its footprint (or -inf when the climb over was never taken), and the climb's altitude.
struct OverFlight {
  bool climbed_over = false;
  double climb_altitude_m = std::numeric_limits<double>::quiet_NaN();
  double least_over_roof_m = std::numeric_limits<double>::infinity();  // over its footprint, from the climb on
  double probed_top_m = std::numeric_limits<double>::quiet_NaN();
  std::size_t probe_shots = 0;
  double climb_given_up_north_m = std::numeric_limits<double>::quiet_NaN();  // after the climb over
};

OverFlight fly_up_the_street_to_a_tower(double tower_north_m, double half_width_m, double top_m, std::uint64_t seed,
                                        double dropout_probability) {
  const world::World map = street();
  const world::World truth = ground_with({box(200, 800, -200, -15, 80, "west block"), box(200, 800, 15, 200, 80, "east block"),
                                          box(tower_north_m, tower_north_m + 2.0 * half_width_m, -half_width_m, half_width_m,
                                              top_m, "tower")});
  ReactiveParams p = last_resort_params(true);
  p.climb_angle_rad = 0.1;
  ReactiveGuidance g(p, seed, &map);
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  geometry::Rng rng(seed);
  OverFlight out;
  reactive::AircraftPose pose = pose_at(-100, 0);
  const double dt_s = 1.0 / 3.0;
  std::uint32_t shot = 0;
  for (double t = 0.0; pose.position_ned_m.x() < tower_north_m + 2.0 * half_width_m + 80.0; t += dt_s) {
    const reactive::ScanAim aim = g.aim(pose, &mission);
    out.probe_shots += aim.purpose == reactive::ScanAim::Purpose::kProbe ? 1 : 0;
    LaserReturn r;
    r.fresh = true;
    r.t_s = t;
    r.shot = ++shot;
    r.fired = aim.gimbal;
    const Vec3 dir = geometry::beam_direction_ned(aim.gimbal, pose.roll_rad, pose.pitch_rad, pose.yaw_rad);
    const std::optional<double> range = truth.raycast(pose.position_ned_m, dir, p.scan.laser.range_m);
    r.hit = range.has_value() && geometry::uniform01(rng) >= dropout_probability;
    r.range_m = range.value_or(0.0);
    g.record(pose, r, 40.0);
    if (g.decide(pose, 0.0, 0.0, mission, 40.0, t, &plan) && g.last_decision().kind == ReactiveDecision::Kind::kClimb &&
        g.last_decision().climb_over) {
      out.climbed_over = true;
      out.climb_altitude_m = g.last_decision().climb_altitude_m;
      out.probed_top_m = g.last_decision().probed_top_m;
    }
    if (out.climbed_over && std::isnan(out.climb_given_up_north_m) && std::isnan(g.climb_altitude_m()))
      out.climb_given_up_north_m = pose.position_ned_m.x();
    // Along the mission at 20 m/s, climbing towards the climb held (or back down to 40 m).
    const double target_m = std::isfinite(g.climb_altitude_m()) ? g.climb_altitude_m() : 40.0;
    const double alt_m = -pose.position_ned_m.z();
    const double step_m = 20.0 * dt_s * std::tan(p.climb_angle_rad);
    pose.position_ned_m.x() += 20.0 * dt_s;
    pose.position_ned_m.z() = -(alt_m + std::clamp(target_m - alt_m, -0.5 * step_m, step_m));
    const double north = pose.position_ned_m.x();
    if (out.climbed_over && north >= tower_north_m && north <= tower_north_m + 2.0 * half_width_m)
      out.least_over_roof_m = std::min(out.least_over_roof_m, -pose.position_ned_m.z() - top_m);
  }
  return out;
}

TEST(ReactiveGuidance, TheClimbOverAPopUpIsTakenOnlyAboveItsProbedTopAndClearsItsRoof) {
  // 60 towers: 2-20 m wide either side of the path, 300-700 m up the street, their roofs 1-60 m
  // above the flight, the climb counted on 0.1 rad. Never a climb that flies lower than the
  // roof's clearance over it; a climb over every roof low enough to be reached from where the
  // laser first meets it; none over those out of reach. With 8 % dropouts too, four times the
  // default laser's (a dropout reads as a clear beam: one clear probe is not enough, and
  // three dropouts in a row, 0.05 % of columns here, would fool it; TwoClearProbesAreNotEnough...
  // tests the rule itself).
  geometry::Rng draw(2026);
  int climbed = 0, low_enough = 0;
  for (int k = 0; k < 60; ++k) {
    const double north_m = 300.0 + 400.0 * geometry::uniform01(draw);
    const double half_width_m = 1.0 + 9.0 * geometry::uniform01(draw);
    const double top_m = 41.0 + 59.0 * geometry::uniform01(draw);
    for (const double dropout : {0.0, 0.08}) {
      const OverFlight f = fly_up_the_street_to_a_tower(north_m, half_width_m, top_m, 100 + k, dropout);
      const std::string what = fmt::format("tower at {:.0f} m, half width {:.1f} m, roof {:.1f} m, dropouts {}", north_m,
                                           half_width_m, top_m, dropout);
      EXPECT_GT(f.probe_shots, 0u) << what;
      if (f.climbed_over) {
        ++climbed;
        EXPECT_GE(f.probed_top_m, top_m) << what;
        EXPECT_GE(f.climb_altitude_m, top_m + 5.0) << what;
        EXPECT_GE(f.least_over_roof_m, 5.0 - 1.0) << what << ": the climb came too late";
        // Held over the whole roof, given up within the probe's depth (35 m) past its near face.
        EXPECT_GE(f.climb_given_up_north_m, north_m + 2.0 * half_width_m) << what;
        EXPECT_LE(f.climb_given_up_north_m, north_m + 35.0 + 10.0) << what;
      }
      // First met 360-400 m off (the trajectory scan's sweep takes 2 s); the probes done within
      // 4 s (80 m) of it and the climb begun 2 s later: a roof 5 m below what that reaches is
      // climbed over; one that even a climb from first sight could not clear is not.
      const double seen_m = 360.0;
      const double reach_m = 40.0 + (seen_m - 20.0 * (2.0 + 2.0 + 4.0)) * std::tan(0.1);
      if (dropout == 0.0 && top_m + 5.0 <= reach_m - 5.0) {
        ++low_enough;
        EXPECT_TRUE(f.climbed_over) << what << ": reach " << reach_m;
      }
      if (top_m + 5.0 > 40.0 + 400.0 * std::tan(0.1)) {
        EXPECT_FALSE(f.climbed_over) << what;
      }
    }
  }
  EXPECT_GT(low_enough, 10);
  EXPECT_GT(climbed, low_enough);
}

TEST(ReactiveGuidance, NoProbeAndNoClimbOverWhenAWayRoundIsFoundOrTheClimbOverIsOff) {
  // The probe spends shots only once the first-sight replan or the last resort found no way:
  // with the replan on, the tower is replanned round at first sight and never probed; with
  // climb_over_popups off, the last resort never probes.
  const world::World map = street();
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  for (const bool replan : {true, false}) {
    ReactiveParams p = guidance_params();
    p.replan.enabled = replan;
    p.climb_angle_rad = 0.2;
    p.climb_over_popups = replan;
    ReactiveGuidance g(p, 1, &map);
    const auto pose = pose_at(50, 0);
    g.record(pose, return_at(pose, {400, 0, -40}, 0.0, 1), 40.0);
    const bool decided = g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0, &plan);
    EXPECT_EQ(decided, replan);
    EXPECT_FALSE(g.probing());
    for (int k = 0; k < 6; ++k) EXPECT_NE(g.aim(pose, &mission).purpose, reactive::ScanAim::Purpose::kProbe) << replan;
  }
}

TEST(ReactiveGuidance, TwoClearProbesAreNotEnoughThreeAreAndAProbeThatMeetsTheTowerEndsTheProbing) {
  // A point on the path 350 m up the street, no replan: the probe aims over it, its depth
  // (triangle_width) behind it, map_clearance_m below the highest climb in reach. A dropout
  // reads as a clear beam, so the climb over waits for three, and takes the top to be under the
  // highest of them; a probe that meets
  // the tower under its beam says the top is out of reach, and the shots go back to the scans.
  const world::World map = street();
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  for (const bool second_clear : {true, false}) {
    ReactiveParams p = last_resort_params(true);
    p.climb_angle_rad = 0.1;
    ReactiveGuidance g(p, 1, &map);
    auto pose = pose_at(50, 0);
    g.record(pose, return_at(pose, {400, 0, -40}, 0.0, 1), 40.0);
    EXPECT_FALSE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0, &plan));
    ASSERT_TRUE(g.probing());
    std::uint32_t shot = 1;
    double t = 0.0;
    double beam_first_m = 0.0;
    auto probe_once = [&](bool clear) {
      reactive::ScanAim aim = g.aim(pose, &mission);
      if (aim.purpose != reactive::ScanAim::Purpose::kProbe) {  // the scans' turn: nothing found
        LaserReturn miss = miss_at(t += 0.33, ++shot);
        miss.fired = aim.gimbal;
        g.record(pose, miss, 40.0);
        g.decide(pose, 0.0, 0.0, mission, 40.0, t, &plan);
        aim = g.aim(pose, &mission);
      }
      EXPECT_EQ(aim.purpose, reactive::ScanAim::Purpose::kProbe);
      // Over the point and 35 m beyond it, 5 m under the reach: 40 m plus 0.1 rad over what is
      // left of the way to the point once 4 s are flown (the pitch-up and the probes).
      const double reach_m = 40.0 + (400.0 - pose.position_ned_m.x() - 80.0) * std::tan(0.1);
      EXPECT_NEAR(-aim.target_ned_m.z(), reach_m - 5.0, 1e-6);
      EXPECT_NEAR(aim.target_ned_m.x(), 435.0, 1e-6);
      if (beam_first_m == 0.0) beam_first_m = reach_m - 5.0;
      LaserReturn r = clear ? miss_at(t += 0.33, ++shot) : return_at(pose, {400, 0, -50}, t += 0.33, ++shot);
      r.fired = aim.gimbal;
      if (!clear) r.range_m = 350.0 / std::cos(aim.gimbal.elevation_rad);
      g.record(pose, r, 40.0);
      return g.decide(pose, 0.0, 0.0, mission, 40.0, t, &plan);
    };
    EXPECT_FALSE(probe_once(true)) << "one clear beam (perhaps a dropout) is not enough";
    pose = pose_at(63, 0);  // two shots on: each beam is lower than the one before
    EXPECT_FALSE(probe_once(true)) << "nor two";
    EXPECT_TRUE(std::isnan(g.climb_altitude_m()));
    pose = pose_at(76, 0);
    const bool decided = probe_once(second_clear);
    if (second_clear) {
      ASSERT_TRUE(decided);
      const ReactiveDecision& d = g.last_decision();
      ASSERT_EQ(d.kind, ReactiveDecision::Kind::kClimb);
      EXPECT_TRUE(d.climb_over);
      // Under the three beams, any of which may be a dropout's: the highest's.
      EXPECT_NEAR(d.probed_top_m, beam_first_m, 1e-6);
      EXPECT_NEAR(d.climb_altitude_m, d.probed_top_m + 5.0, 1e-9);
      EXPECT_EQ(g.climb_altitude_m(), d.climb_altitude_m);
      EXPECT_FALSE(g.avoiding()) << "the mission is flown on, over the tower";
    } else {
      EXPECT_FALSE(decided);
      EXPECT_TRUE(std::isnan(g.climb_altitude_m()));
      for (int k = 0; k < 4; ++k) EXPECT_NE(g.aim(pose, &mission).purpose, reactive::ScanAim::Purpose::kProbe);
    }
  }
}

}  // namespace
}  // namespace mavoid::flight
