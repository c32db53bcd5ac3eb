// A running simulation driven through its public interface only, as a ground station on a link
// would: a new mission uploaded to the flight computer between steps, a pop-up put into the
// true world between steps, the flight going on live past the mission's end.
#include <gtest/gtest.h>

#include <algorithm>

#include "mavoid/sim/simulation.hpp"

namespace mavoid::sim {
namespace {

using geometry::ned_from;

world::World open_field() {
  world::WorldBounds bounds;
  bounds.horizontal.extend(Vec2{-600, -600});
  bounds.horizontal.extend(Vec2{2000, 2000});
  return world::World(bounds, world::Terrain::flat(), {});
}

SimParams live_params(aircraft::ModelKind model) {
  SimParams p;
  p.model = model;
  p.seed = 3;
  p.autopilot.airspeed_mps = 20.0;
  p.laser_enabled = true;
  p.reactive.avoidance = {90.0, 35.0, 30.0};
  p.end_with_mission = false;
  p.max_time_s = 150.0;
  return p;
}

TEST(LiveSimulation, AMissionUploadedInFlightIsFlownAndAPopUpPutOnItIsAvoided) {
  const world::World field = open_field();
  for (const auto model : {aircraft::ModelKind::kGuidance, aircraft::ModelKind::kSixDof}) {
    const std::string what = to_string(model);
    Mission first;
    first.waypoints = {ned_from(0, 0, 40), ned_from(1500, 0, 40)};
    first.flight.turn_radius_m = 40.0;
    Simulation sim(field, first, live_params(model));
    ASSERT_EQ(sim.init(), "") << what;
    for (int i = 0; i < 1000; ++i) ASSERT_TRUE(sim.step()) << what;  // 10 s north

    // Upload: east, then north-east; the aircraft takes it up from where it is.
    const std::vector<Vec3> second{ned_from(0, 0, 40), ned_from(400, 700, 40), ned_from(1200, 1400, 40)};
    ASSERT_EQ(sim.flight_computer().load_mission(second, first.flight), "") << what;
    EXPECT_EQ(sim.autopilot().status().mission_item, 1u);
    // A tower on the new mission's first leg, 60 % of the way along from the aircraft.
    const Vec2 from = sim.autopilot().mission_waypoints().front().head<2>();
    const Vec2 at = from + 0.6 * (second[1].head<2>() - from);
    ASSERT_EQ(sim.add_popup({at, 20, 20, 80, ""}), "") << what;
    EXPECT_NE(sim.add_popup({at, -5, 20, 80, ""}), "") << "a bad box is refused";

    bool reached_end = false;
    double circling_s = 0.0;
    while (sim.step()) {
      const flight::AutopilotStatus& st = sim.autopilot().status();
      if (st.finished) reached_end = true;
      if (reached_end && st.circling) circling_s += 0.01;
    }
    const FlightResult& r = sim.result();
    EXPECT_FALSE(r.summary.collided) << what << ": " << (r.summary.collision ? r.summary.collision->obstacle : "");
    EXPECT_EQ(r.summary.end_reason, "timeout") << what << ": live, it ends only at max_time_s";
    EXPECT_TRUE(reached_end) << what;
    EXPECT_GT(circling_s, 5.0) << what << ": circles past the last waypoint";
    EXPECT_GE(r.summary.avoidances, 1u) << what;
    EXPECT_GT(r.summary.obstacle_returns, 2u) << what;
    // The laser's returns taken for obstacles came from the pop-up put in flight.
    std::size_t on_popup = 0;
    for (const LaserRecord& l : r.laser)
      if (l.hit && l.seen_as == flight::ReturnKind::kObstacle && (l.end_ned_m.head<2>() - at).norm() < 16.0) ++on_popup;
    EXPECT_GT(on_popup, 2u) << what;
    // It went the new mission's way: past the second waypoint's east.
    double max_east = 0.0;
    for (const TelemetrySample& s : r.telemetry) max_east = std::max(max_east, s.position_ned_m.y());
    EXPECT_GT(max_east, 1300.0) << what;
    // The truth the flight was judged in holds the pop-up: the aircraft kept clear of it.
    EXPECT_GT(r.summary.min_clearance_m, 2.0) << what;
  }
}

}  // namespace
}  // namespace mavoid::sim
