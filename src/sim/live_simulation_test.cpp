// A running simulation driven through its public interface only, as a ground station on a link
// would: a new mission uploaded to the flight computer between steps, a pop-up put into the
// true world between steps, the flight going on live past the mission's end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

Mission north_to(double north_m) {
  Mission m;
  m.waypoints = {ned_from(0, 0, 40), ned_from(north_m, 0, 40)};
  m.flight.turn_radius_m = 40.0;
  return m;
}

// A flight that ends with its mission, guidance model.
SimParams to_the_end() {
  SimParams p = live_params(aircraft::ModelKind::kGuidance);
  p.end_with_mission = true;
  p.max_time_s = 0.0;
  return p;
}

TEST(LiveSimulation, AMissionUploadedInFlightIsFlownAndAPopUpPutOnItIsAvoided) {
  const world::World field = open_field();
  for (const auto model : {aircraft::ModelKind::kGuidance, aircraft::ModelKind::kSixDof}) {
    const std::string what = to_string(model);
    const Mission first = north_to(1500);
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
    EXPECT_NE(sim.add_popup({at, -5, 20, 80, ""}), "") << "a bad box is refused";
    ASSERT_EQ(sim.add_popup({at, 20, 20, 80, ""}), "") << what;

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
    // Each laser event points at its kept record.
    for (const Event& e : r.events)
      if (e.kind == EventKind::kLaserShot) {
        ASSERT_LT(e.record, r.laser.size());
        EXPECT_EQ(e.position_ned_m, r.laser[e.record].end_ned_m);
      }
    // It went the new mission's way: past the second waypoint's east.
    double max_east = 0.0;
    for (const TelemetrySample& s : r.telemetry) max_east = std::max(max_east, s.position_ned_m.y());
    EXPECT_GT(max_east, 1300.0) << what;
    // The truth the flight was judged in holds the pop-up: the aircraft kept clear of it.
    EXPECT_GT(r.summary.min_clearance_m, 2.0) << what;
  }
}

// Circling on command is not a tracking error: the mission's pieces wait while the aircraft
// loiters, and the plan is held once it is back on them.
TEST(LiveSimulation, ALoiterOnCommandIsNotCountedAgainstTheTrackingOfThePlan) {
  const world::World field = open_field();
  Simulation sim(field, north_to(1500), to_the_end());
  ASSERT_EQ(sim.init(), "");
  for (int i = 0; i < 1000; ++i) ASSERT_TRUE(sim.step());
  ASSERT_EQ(sim.flight_computer().set_mode(flight::FlightMode::kLoiter), "");
  for (int i = 0; i < 3000; ++i) ASSERT_TRUE(sim.step());  // 30 s on the circle
  EXPECT_TRUE(sim.autopilot().status().circling);
  ASSERT_EQ(sim.flight_computer().set_mode(flight::FlightMode::kAuto), "");
  while (sim.step()) {
  }
  const FlightResult& r = sim.result();
  EXPECT_TRUE(r.summary.completed);
  EXPECT_TRUE(r.summary.tracking_held) << (r.summary.tracking_exceeded.empty() ? "" : r.summary.tracking_exceeded[0]);
}

// Whoever subscribes is told what FlightResult would keep, as it happens; with keep_records
// false the result keeps the summary alone and memory does not grow with the flight.
struct Recorder final : FlightObserver {
  std::size_t steps = 0;
  double last_truth_t_s = -1.0;
  bool readings_matched_truth = true;
  std::vector<TelemetrySample> telemetry;
  std::vector<Event> events;
  std::vector<LaserRecord> laser;
  std::vector<DecisionRecord> decisions;
  void on_step(const StepView& v) override {
    ++steps;
    if (!(v.truth.time_s > last_truth_t_s)) readings_matched_truth = false;
    last_truth_t_s = v.truth.time_s;
    // The readings of the step are those of its start, one step before the truth after it.
    if (std::abs(v.readings.time_s - (v.truth.time_s - 0.01)) > 1e-9) readings_matched_truth = false;
  }
  void on_telemetry(const TelemetrySample& row) override { telemetry.push_back(row); }
  void on_event(const Event& e) override { events.push_back(e); }
  void on_laser(const LaserRecord& l) override { laser.push_back(l); }
  void on_decision(const DecisionRecord& d) override { decisions.push_back(d); }
};

TEST(LiveSimulation, ObserversAreToldWhatTheResultKeepsAndCanBeAllThereIs) {
  const world::World map = open_field();
  const world::World truth = with_popups(map, {{Vec2{500, 0}, 20, 20, 80, "tower"}});
  const Mission m = north_to(1200);
  SimParams p = to_the_end();
  const FlightResult kept = fly(truth, m, p, &map);
  ASSERT_EQ(kept.status, SimStatus::kOk) << kept.message;
  ASSERT_GE(kept.summary.avoidances, 1u);

  p.keep_records = false;
  Recorder rec;
  Simulation sim(truth, m, p, &map);
  sim.subscribe(&rec);
  sim.subscribe(&rec);  // once is enough
  ASSERT_EQ(sim.init(), "");
  while (sim.step()) {
  }
  const FlightResult& told = sim.result();
  EXPECT_TRUE(told.telemetry.empty());
  EXPECT_TRUE(told.events.empty());
  EXPECT_TRUE(told.laser.empty());
  EXPECT_TRUE(told.decisions.empty());
  EXPECT_EQ(told.summary.avoidances, kept.summary.avoidances);
  EXPECT_EQ(told.summary.flight_time_s, kept.summary.flight_time_s);
  EXPECT_EQ(told.summary.min_clearance_m, kept.summary.min_clearance_m);

  EXPECT_TRUE(rec.readings_matched_truth);
  EXPECT_EQ(rec.steps, static_cast<std::size_t>(std::llround(kept.summary.flight_time_s / p.dt_s)));
  ASSERT_EQ(rec.telemetry.size(), kept.telemetry.size());
  for (std::size_t i = 0; i < rec.telemetry.size(); ++i)
    EXPECT_EQ(rec.telemetry[i].position_ned_m, kept.telemetry[i].position_ned_m) << i;
  ASSERT_EQ(rec.events.size(), kept.events.size());
  for (std::size_t i = 0; i < rec.events.size(); ++i) {
    EXPECT_EQ(rec.events[i].kind, kept.events[i].kind) << i;
    EXPECT_EQ(rec.events[i].detail, kept.events[i].detail) << i;
    EXPECT_EQ(rec.events[i].record, kNoRecord) << i;  // nothing kept to point at
  }
  ASSERT_EQ(rec.laser.size(), kept.laser.size());
  for (std::size_t i = 0; i < rec.laser.size(); ++i) {
    EXPECT_EQ(rec.laser[i].end_ned_m, kept.laser[i].end_ned_m) << i;
    EXPECT_EQ(rec.laser[i].seen_as, kept.laser[i].seen_as) << i;
  }
  ASSERT_EQ(rec.decisions.size(), kept.decisions.size());
  for (std::size_t i = 0; i < rec.decisions.size(); ++i)
    EXPECT_EQ(rec.decisions[i].decision.kind, kept.decisions[i].decision.kind) << i;

  // Unsubscribed, an observer hears nothing more.
  Recorder late;
  Simulation again(truth, m, p, &map);
  again.subscribe(&late);
  ASSERT_EQ(again.init(), "");
  for (int i = 0; i < 100; ++i) again.step();
  again.unsubscribe(&late);
  for (int i = 0; i < 100; ++i) again.step();
  EXPECT_EQ(late.steps, 100u);
}

}  // namespace
}  // namespace mavoid::sim
