// ReactiveGuidance on its own (paper §IV in the aircraft): what a return is taken for, when
// avoidance begins and ends, and that a decision allocates nothing. A global operator new that
// counts lets the last test see every heap allocation inside record() and decide().
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "mavoid/flight/reactive_guidance.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// The replacements below pair operator new with malloc and operator delete with free, which is
// correct; GCC cannot see that the two are replaced together and warns where it inlines them.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace mavoid::flight {
namespace {

using geometry::Vec2;
using geometry::Vec3;

// A box from north n0 to n1 and east e0 to e1, up to top_m.
world::Building box(double n0, double n1, double e0, double e1, double top_m) {
  world::Building b;
  b.footprint = geometry::make_rectangle({n0, e0}, {n1, e1});
  b.top_alt_m = top_m;
  return b;
}

world::World field(std::vector<world::Building> buildings) {
  world::WorldBounds bounds;
  bounds.horizontal.extend(Vec2{-500, -500});
  bounds.horizontal.extend(Vec2{1500, 500});
  return world::World(bounds, world::Terrain::flat(), std::move(buildings));
}

reactive::AircraftPose pose_at(double north_m, double east_m, double alt_m) {
  reactive::AircraftPose p;
  p.position_ned_m = {north_m, east_m, -alt_m};
  p.airspeed_mps = 20.0;
  p.course_rad = 0.0;
  p.groundspeed_mps = 20.0;
  return p;
}

// A return from the pose, straight at target (what the simulated laser would measure there).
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

PathManager north_mission() {
  PathManager m;
  EXPECT_EQ(m.load({Vec3{0, 0, -40}, Vec3{1000, 0, -40}}, 30.0, 1.0), "");
  return m;
}

// north_mission() as the replanner is asked to rejoin it.
ReplanRequest north_plan() {
  static const std::vector<Vec3> waypoints{Vec3{0, 0, -40}, Vec3{1000, 0, -40}};
  ReplanRequest plan;
  plan.mission = &waypoints;
  plan.flight.turn_radius_m = 30.0;
  plan.flight.altitude_m = 40.0;
  return plan;
}

ReactiveParams fig10() {
  ReactiveParams p;
  p.avoidance = {90.0, 35.0, 30.0};
  return p;
}

TEST(ReactiveGuidance, ReturnsFromTheMapAreKnownAndFromBelowAreFlownOver) {
  const world::World map = field({box(500, 540, 30, 70, 60)});
  ReactiveGuidance g(fig10(), 1, &map);
  const auto pose = pose_at(300, 0, 40);
  EXPECT_EQ(g.record(pose, return_at(pose, {500, 40, -40}, 1.0, 1), 40.0), ReturnKind::kKnown);
  EXPECT_EQ(g.record(pose, return_at(pose, {500, 0, -40}, 1.3, 2), 40.0), ReturnKind::kObstacle);
  EXPECT_EQ(g.record(pose, return_at(pose, {450, 0, -15}, 1.6, 3), 40.0), ReturnKind::kBelow);
  LaserReturn miss;
  miss.fresh = true;
  EXPECT_EQ(g.record(pose, miss, 40.0), ReturnKind::kMiss);
  std::size_t hits = 0;
  for (std::size_t i = 0; i < g.memory().size(); ++i) hits += g.memory()[i].hit ? 1 : 0;
  EXPECT_EQ(g.memory().size(), 4u);
  EXPECT_EQ(hits, 1u);  // only the unmapped obstacle is an obstacle point
}

TEST(ReactiveGuidance, TheMapsToleranceCoversTheNavigationsDriftNearAndIsTightFar) {
  // A street 30 m wide between two mapped blocks. The GPS drift moves every return the same few
  // metres whatever its range (Beard and McLain's Gauss-Markov error, about 2 m an axis after
  // 100 s); the attitude's error adds a little per metre.
  const world::World map = field({box(0, 1000, -60, -15, 80), box(0, 1000, 15, 60, 80)});
  ReactiveGuidance g(ReactiveParams{}, 1, &map);
  const auto pose = pose_at(0, 0, 40);
  std::uint32_t shot = 0;
  double t = 0.0;
  // The west wall, near, 4.5 m off: the map's.
  for (const double north : {40.0, 60.0, 100.0})
    EXPECT_EQ(g.record(pose, return_at(pose, {north, -10.5, -40}, t += 0.3, ++shot), 40.0), ReturnKind::kKnown) << north;
  // Far, 9 m from the nearer wall: a pop-up in the street, however far (at 300-390 m, 2 % of the
  // range took it for the wall).
  for (const double north : {150.0, 300.0, 390.0})
    EXPECT_EQ(g.record(pose, return_at(pose, {north, 6.0, -40}, t += 0.3, ++shot), 40.0), ReturnKind::kObstacle) << north;
}

TEST(ReactiveGuidance, AvoidsAPointOnThePathAndResumesOnceItIsBehind) {
  ReactiveGuidance g(fig10(), 1, nullptr);
  const PathManager mission = north_mission();
  double t = 0.0;
  std::uint32_t shot = 0;
  // Far off: no decision (beyond 1.25 triangle_length).
  auto pose = pose_at(300, 0, 40);
  g.record(pose, return_at(pose, {500, 0, -40}, t, ++shot), 40.0);
  EXPECT_FALSE(g.decide(pose, 0.0, 0.0, mission, 40.0, t));
  EXPECT_FALSE(g.avoiding());
  // Within reach: avoid, on a side whose end is triangle_width/2 beside the point.
  pose = pose_at(400, 0, 40);
  g.record(pose, return_at(pose, {500, 2, -40}, t += 0.3, ++shot), 40.0);
  ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, t));
  EXPECT_TRUE(g.avoiding());
  const ReactiveDecision& d = g.last_decision();
  EXPECT_EQ(d.kind, ReactiveDecision::Kind::kAvoid);
  ASSERT_TRUE(d.has_side);
  EXPECT_NEAR(std::abs(d.side.end.y() - 2.0), 17.5, 1e-6);  // the point's east is 2 m
  EXPECT_NEAR(d.side.end.x(), 500.0, 1.0);
  EXPECT_FALSE(g.avoidance_path().pieces().empty());
  // Beside the obstacle: still avoiding; well past it (by more than triangle_width/2): resume.
  const double east = d.side.end.y();
  pose = pose_at(505, east, 40);
  EXPECT_FALSE(g.decide(pose, 0.0, 0.0, mission, 40.0, t += 0.3));
  EXPECT_TRUE(g.avoiding());
  pose = pose_at(530, east, 40);
  ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, t += 0.3));
  EXPECT_EQ(g.last_decision().kind, ReactiveDecision::Kind::kResume);
  EXPECT_FALSE(g.avoiding());
}

TEST(ReactiveGuidance, APointBesideThePathIsNoThreat) {
  ReactiveGuidance g(fig10(), 1, nullptr);
  const PathManager mission = north_mission();
  const auto pose = pose_at(400, 0, 40);
  g.record(pose, return_at(pose, {480, 25, -40}, 0.0, 1), 40.0);  // 25 m off: beyond triangle_width/2
  EXPECT_FALSE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0));
  EXPECT_FALSE(g.avoiding());
}

TEST(ReactiveGuidance, ASideIntoAMappedBuildingIsNotChosen) {
  // A mapped building east of the path where the right side would run: the left side is flown.
  const world::World map = field({box(420, 520, 12, 60, 80)});
  ReactiveGuidance g(fig10(), 1, &map);
  const PathManager mission = north_mission();
  const auto pose = pose_at(410, 0, 40);
  g.record(pose, return_at(pose, {500, 4, -40}, 0.0, 1), 40.0);  // the pop-up, nearer the east
  ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0));
  ASSERT_TRUE(g.last_decision().has_side);
  EXPECT_EQ(g.last_decision().side.side, -1);
}

TEST(ReactiveGuidance, ANewPointOutboardMovesTheAircraftToAWiderSideOfTheSameSign) {
  ReactiveGuidance g(fig10(), 1, nullptr);
  const PathManager mission = north_mission();
  auto pose = pose_at(400, 0, 40);
  g.record(pose, return_at(pose, {500, 0, -40}, 0.0, 1), 40.0);
  ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0));
  const int sign = g.last_decision().side.side;
  const double first_end = g.last_decision().side.end.y();
  // The obstacle turns out wider on the side being flown: a point 10 m further out.
  pose = pose_at(420, sign * 5.0, 40);
  g.record(pose, return_at(pose, {505, sign * 10.0, -40}, 0.3, 2), 40.0);
  ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.3));
  EXPECT_EQ(g.last_decision().kind, ReactiveDecision::Kind::kSwitch);
  EXPECT_EQ(g.last_decision().side.side, sign);
  EXPECT_NEAR(g.last_decision().side.end.y(), sign * (10.0 + 17.5), 1e-6);
  EXPECT_GT(sign * g.last_decision().side.end.y(), sign * first_end);
  EXPECT_TRUE(g.avoiding());
  // Nothing new: the side is kept, no decision.
  EXPECT_FALSE(g.decide(pose_at(430, sign * 8.0, 40), 0.0, 0.0, mission, 40.0, 0.6));
}

TEST(ReactiveGuidance, TheMissionEndingWhileAvoidingEndsTheAvoidance) {
  ReactiveGuidance g(fig10(), 1, nullptr);
  PathManager mission;
  ASSERT_EQ(mission.load({Vec3{0, 0, -40}, Vec3{550, 0, -40}}, 30.0, 1.0), "");
  auto pose = pose_at(400, 0, 40);
  g.record(pose, return_at(pose, {500, 0, -40}, 0.0, 1), 40.0);
  ASSERT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0));
  ASSERT_TRUE(g.avoiding());
  mission.update({560, 20});  // past the last waypoint
  ASSERT_TRUE(mission.finished());
  ASSERT_TRUE(g.decide(pose_at(560, 20, 40), 0.0, 0.0, mission, 40.0, 8.0));
  EXPECT_EQ(g.last_decision().kind, ReactiveDecision::Kind::kResume);
  EXPECT_FALSE(g.avoiding());
}

TEST(ReactiveGuidance, AnObstacleJustAfterACornerIsOnThePathAhead) {
  // A long first leg, then a corner east: a point 30 m along the second leg is a threat to an
  // aircraft 80 m before the corner, although the first leg alone is longer than the reach.
  ReactiveGuidance g(fig10(), 1, nullptr);
  PathManager mission;
  ASSERT_EQ(mission.load({Vec3{0, 0, -40}, Vec3{1000, 0, -40}, Vec3{1000, 800, -40}}, 30.0, 1.0), "");
  const auto pose = pose_at(920, 0, 40);
  g.record(pose, return_at(pose, {1000, 30, -40}, 0.0, 1), 40.0);
  EXPECT_TRUE(g.decide(pose, 0.0, 0.0, mission, 40.0, 0.0));
  EXPECT_TRUE(g.avoiding());
}

TEST(PathManager, PointAheadWalksThePiecesFromTheAircraftsPlace) {
  // A leg north, a 90-degree corner (fillet, r 30 m), a leg east: points at a distance along the
  // pieces from where the aircraft is on the current one; none past the end.
  PathManager m;
  ASSERT_EQ(m.load({Vec3{0, 0, -40}, Vec3{500, 0, -40}, Vec3{500, 500, -40}}, 30.0, 1.0), "");
  Vec2 q;
  ASSERT_TRUE(m.point_ahead({100, 3}, 200.0, &q));
  EXPECT_NEAR(q.x(), 300.0, 1e-9);
  EXPECT_NEAR(q.y(), 0.0, 1e-9);
  // Round the corner: the leg ends 30 m before the waypoint, the arc is a quarter circle.
  const double arc = 0.5 * geometry::kPi * 30.0;
  ASSERT_TRUE(m.point_ahead({100, 0}, 370.0 + arc + 50.0, &q));
  EXPECT_NEAR(q.x(), 500.0, 1e-6);
  EXPECT_NEAR(q.y(), 80.0, 1e-6);
  EXPECT_FALSE(m.point_ahead({100, 0}, 2000.0, &q));
}

TEST(PathManager, DistanceAheadCountsTheHorizonFromTheAircraft) {
  PathManager m;
  ASSERT_EQ(m.load({Vec3{0, 0, -40}, Vec3{1000, 0, -40}, Vec3{1000, 800, -40}}, 30.0, 1.0), "");
  const Vec2 after_corner{1000, 60};
  // From the start the corner is beyond a 100 m horizon; from 950 m along it is within.
  EXPECT_GT(m.distance_ahead_m(after_corner, {0, 0}, 100.0), 50.0);
  EXPECT_LT(m.distance_ahead_m(after_corner, {950, 0}, 100.0), 1e-6);
  EXPECT_NEAR(m.progress_m({950, 3}), 950.0 - m.pieces().front().start_ne_m.x(), 1e-9);
  EXPECT_NEAR(m.tangent_at({500, 0}).x(), 1.0, 1e-12);
}

TEST(ReactiveGuidance, DecisionsAllocateNothing) {
  // A low block beside the wall (roof 20 m, flown over at 40 m): the hits are weighed for the
  // first-sight replan among buildings, which finds none.
  const world::World map = field({box(200, 240, 60, 100, 60), box(470, 530, 30, 60, 20)});
  ReactiveParams params = fig10();
  params.point_capacity = 128;
  ReactiveGuidance g(params, 1, &map);
  const PathManager mission = north_mission();
  geometry::Rng rng(3);
  // With the mission's waypoints for replanning: on open ground the triangles pass, nothing is
  // replanned, and the loop still allocates nothing.
  const ReplanRequest plan = north_plan();
  long during = 0;
  int decisions = 0;
  // A pass at an unmapped wall 20 m wide across the path at north 500, hit at random points,
  // with every decision (avoid, switch, resume) along the way; the first pass warms the map's
  // query scratch, the second is counted.
  for (int pass = 0; pass < 2; ++pass) {
    double east = 0.0;
    std::uint32_t shot = 0;
    for (double north = 250.0; north < 620.0; north += 20.0 / 3.0) {
      const auto pose = pose_at(north, east, 40);
      const Vec3 target{500.0, geometry::uniform(rng, -10.0, 10.0), -40.0};
      LaserReturn r = return_at(pose, target, north / 20.0, ++shot);
      if (target.x() < north) r.hit = false;  // behind: a miss
      const long before = g_allocations.load();
      g.record(pose, r, 40.0);
      decisions += g.decide(pose, 0.0, 0.0, mission, 40.0, north / 20.0, &plan) ? 1 : 0;
      g.advance(pose.position_ned_m.head<2>(), 6.0);
      if (pass == 1) during += g_allocations.load() - before;
      if (g.avoiding()) east = g.avoidance_path().current().path.origin_ne_m.y();
    }
  }
  EXPECT_GE(decisions, 4);  // avoid and resume, twice
  EXPECT_EQ(during, 0);
  EXPECT_EQ(g.replans_run(), 0u);
}

TEST(ReactiveGuidance, TheElevationProbeAndTheClimbOverAPopUpAllocateNothing) {
  // Up a 30 m street at 40 m towards an unmapped tower (roof 45 m) with no replan: the probe's
  // shots, its columns and the climb over held, all without allocating once warmed (the first
  // pass warms the map's query scratch; the second, with a new guidance, is counted).
  const world::World map = field({box(200, 900, -200, -15, 80), box(200, 900, 15, 200, 80)});
  const world::World truth = field({box(200, 900, -200, -15, 80), box(200, 900, 15, 200, 80), box(600, 620, -10, 10, 45)});
  ReactiveParams params = fig10();
  params.replan.enabled = false;
  params.climb_angle_rad = 0.1;
  params.map_clearance_m = 5.0;
  const PathManager mission = north_mission();
  const ReplanRequest plan = north_plan();
  long during = 0;
  bool climbed_over = false;
  std::size_t probes = 0;
  for (int pass = 0; pass < 2; ++pass) {
    ReactiveGuidance g(params, 1, &map);
    reactive::AircraftPose pose = pose_at(0, 0, 40);
    std::uint32_t shot = 0;
    for (double t = 0.0; pose.position_ned_m.x() < 700.0; t += 1.0 / 3.0) {
      const long before = g_allocations.load();
      const reactive::ScanAim aim = g.aim(pose, &mission);
      const long after_aim = g_allocations.load();
      probes += pass == 1 && aim.purpose == reactive::ScanAim::Purpose::kProbe ? 1 : 0;
      const Vec3 dir = geometry::beam_direction_ned(aim.gimbal, pose.roll_rad, pose.pitch_rad, pose.yaw_rad);
      const std::optional<double> range = truth.raycast(pose.position_ned_m, dir, 400.0);
      LaserReturn r;
      r.fresh = true;
      r.t_s = t;
      r.shot = ++shot;
      r.fired = aim.gimbal;
      r.hit = range.has_value();
      r.range_m = range.value_or(0.0);
      const long before_record = g_allocations.load();
      g.record(pose, r, 40.0);
      if (g.decide(pose, 0.0, 0.0, mission, 40.0, t, &plan) && g.last_decision().climb_over) climbed_over = climbed_over || pass == 1;
      g.advance(pose.position_ned_m.head<2>(), 6.0);
      if (pass == 1) during += (after_aim - before) + (g_allocations.load() - before_record);
      const double alt_m = -pose.position_ned_m.z();
      const double target_m = std::isfinite(g.climb_altitude_m()) ? g.climb_altitude_m() : 40.0;
      pose.position_ned_m.x() += 20.0 / 3.0;
      pose.position_ned_m.z() = -(alt_m + std::clamp(target_m - alt_m, -0.33, 0.67));
    }
  }
  EXPECT_TRUE(climbed_over);
  EXPECT_GT(probes, 1u);
  EXPECT_EQ(during, 0);
}

}  // namespace
}  // namespace mavoid::flight
